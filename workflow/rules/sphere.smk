# The spherical pendulum (docs/sphere.md): one validation table per item (planar limit, conservation,
# stick caps, cones, symmetry, the regularised solver, work-precision, one-sided Lipschitz sampling,
# eps(delta) at a stop) under results/sphere/validation/, trajectories on the sphere, Ważewski's winding
# subdivision per case (results/sphere/wazewski/, summary table wazewski.csv), rest or a proved cone per
# amplitude (never_fall.csv), three figures, numbers.json and the notebook notebooks/sphere.ipynb. Plugs in
# through the registries of common.smk only.

config.setdefault("sphere", {})
validate(config["sphere"], "sphere.schema.yaml")

from nofall.families import sphere as sphere_lib
from nofall.families import sphere_survivors as sphere_surv
from nofall.families import sphere_sweeps as sphere_sweeps_lib

# Cross-key checks (unique names, a cone exists, the cap above the horizontal, ranges), before any job.
sphere_lib.check_section(config["sphere"], config["pendulum"]["g"])
sphere_surv.check_section(config["sphere"])
sphere_sweeps_lib.check_section(config["sphere"])

SPHERE = f"{RESULTS}/sphere"
SPHERE_VALIDATION = f"{SPHERE}/validation"
SPHERE_WAZEWSKI = f"{SPHERE}/wazewski"
SPHERE_CASES = sphere_surv.case_names(config["sphere"])
SPHERE_SWEEPS = f"{SPHERE}/sweeps"
SPHERE_SWEEP_CHUNKS = range(sphere_sweeps_lib.n_chunks(config["sphere"]))
SPHERE_FIGURES = ("trajectories", "work_precision", "exit_map", "sweeps")


rule sphere_validation:
    "One validation item of the spherical solver: its table under results/sphere/validation/."
    input:
        lib=library_sources("../scripts/sphere_validation.py"),
    output:
        table=f"{SPHERE_VALIDATION}/{{item}}.csv",
        meta=f"{SPHERE_VALIDATION}/{{item}}.json",
    log:
        log_path("sphere_validation_{item}"),
    benchmark:
        benchmark_path("sphere_validation_{item}")
    wildcard_constraints:
        item="|".join(sphere_lib.ITEMS),
    conda:
        NOFALL_ENV
    params:
        pendulum=config["pendulum"],
        section=lambda wc: canonical(sphere_lib.item_section(config["sphere"], wc.item)),
    script:
        "../scripts/sphere_validation.py"


rule sphere_trajectories:
    "Samples of the figure's runs on the sphere: the steady cone and a random rest start."
    input:
        lib=library_sources("../scripts/sphere_trajectories.py"),
    output:
        table=f"{SPHERE}/trajectories.csv",
        meta=f"{SPHERE}/trajectories.json",
    log:
        log_path("sphere_trajectories"),
    benchmark:
        benchmark_path("sphere_trajectories")
    conda:
        NOFALL_ENV
    params:
        pendulum=config["pendulum"],
        section=canonical({k: config["sphere"][k] for k in ("seed", "figure_t1", "cones")}),
    script:
        "../scripts/sphere_trajectories.py"


rule sphere_figures:
    "Figures of the sphere family: trajectories on the sphere in 3-D, work-precision (PDF and PNG)."
    input:
        lib=library_sources("../scripts/sphere_figures.py"),
        trajectories=rules.sphere_trajectories.output.table,
        work_precision=f"{SPHERE_VALIDATION}/work_precision.csv",
    output:
        trajectories_pdf=f"{SPHERE}/figures/trajectories.pdf",
        trajectories_png=report(
            f"{SPHERE}/figures/trajectories.png",
            caption="../report/sphere_trajectories.rst",
            category="Sphere",
            subcategory="Figures",
        ),
        work_precision_pdf=f"{SPHERE}/figures/work_precision.pdf",
        work_precision_png=report(
            f"{SPHERE}/figures/work_precision.png",
            caption="../report/sphere_work_precision.rst",
            category="Sphere",
            subcategory="Figures",
        ),
    log:
        log_path("sphere_figures"),
    benchmark:
        benchmark_path("sphere_figures")
    localrule: True
    conda:
        NOFALL_ENV
    script:
        "../scripts/sphere_figures.py"


rule sphere_wazewski:
    "Ważewski's winding subdivision of one case: its summary, its cells and its exit map."
    input:
        lib=library_sources("../scripts/sphere_wazewski.py"),
    output:
        summary=f"{SPHERE_WAZEWSKI}/{{case}}_summary.csv",
        summary_meta=f"{SPHERE_WAZEWSKI}/{{case}}_summary.json",
        cells=f"{SPHERE_WAZEWSKI}/{{case}}_cells.csv",
        cells_meta=f"{SPHERE_WAZEWSKI}/{{case}}_cells.json",
        exit_map=f"{SPHERE_WAZEWSKI}/{{case}}_map.csv",
        exit_map_meta=f"{SPHERE_WAZEWSKI}/{{case}}_map.json",
    log:
        log_path("sphere_wazewski_{case}"),
    benchmark:
        benchmark_path("sphere_wazewski_{case}")
    wildcard_constraints:
        case="|".join(SPHERE_CASES),
    conda:
        NOFALL_ENV
    threads: 2
    params:
        pendulum=config["pendulum"],
        seed=config["sphere"]["seed"],
        section=lambda wc: canonical(sphere_surv.case_section(config["sphere"], wc.case)),
    script:
        "../scripts/sphere_wazewski.py"


rule sphere_wazewski_table:
    "The Ważewski cases' summaries, one row per case."
    input:
        summaries=expand(f"{SPHERE_WAZEWSKI}/{{case}}_summary.csv", case=SPHERE_CASES),
        lib=library_sources("../scripts/sphere_wazewski_table.py"),
    output:
        table=report(
            f"{SPHERE}/wazewski.csv",
            caption="../report/sphere_wazewski.rst",
            category="Sphere",
            subcategory="Tables",
        ),
        meta=f"{SPHERE}/wazewski.json",
    log:
        log_path("sphere_wazewski_table"),
    benchmark:
        benchmark_path("sphere_wazewski_table")
    localrule: True
    conda:
        NOFALL_ENV
    script:
        "../scripts/sphere_wazewski_table.py"


rule sphere_never_fall:
    "Rest or a proved cone under circular forcing at each configured amplitude, with the cones' multipliers."
    input:
        lib=library_sources("../scripts/sphere_never_fall.py"),
    output:
        table=report(
            f"{SPHERE}/never_fall.csv",
            caption="../report/sphere_never_fall.rst",
            category="Sphere",
            subcategory="Tables",
        ),
        meta=f"{SPHERE}/never_fall.json",
    log:
        log_path("sphere_never_fall"),
    benchmark:
        benchmark_path("sphere_never_fall")
    conda:
        NOFALL_ENV
    params:
        pendulum=config["pendulum"],
        seed=config["sphere"]["seed"],
        section=canonical({"never_fall": config["sphere"]["never_fall"]}),
    script:
        "../scripts/sphere_never_fall.py"


rule sphere_wazewski_figure:
    "The exit-azimuth fields over the disk of rest starts, with the cells and the located starts (PDF and PNG)."
    input:
        lib=library_sources("../scripts/sphere_wazewski_figure.py"),
        maps=expand(f"{SPHERE_WAZEWSKI}/{{case}}_map.csv", case=SPHERE_CASES),
        cells=expand(f"{SPHERE_WAZEWSKI}/{{case}}_cells.csv", case=SPHERE_CASES),
        summaries=expand(f"{SPHERE_WAZEWSKI}/{{case}}_summary.csv", case=SPHERE_CASES),
    output:
        pdf=f"{SPHERE}/figures/exit_map.pdf",
        png=report(
            f"{SPHERE}/figures/exit_map.png",
            caption="../report/sphere_exit_map.rst",
            category="Sphere",
            subcategory="Figures",
        ),
    log:
        log_path("sphere_wazewski_figure"),
    benchmark:
        benchmark_path("sphere_wazewski_figure")
    localrule: True
    conda:
        NOFALL_ENV
    script:
        "../scripts/sphere_wazewski_figure.py"


rule sphere_sweep_chunk:
    "One (forcing, mu) row of the sphere's sweep: the winding subdivision per A/g and its horizon check."
    input:
        lib=library_sources("../scripts/sphere_sweep_chunk.py"),
    output:
        table=f"{SPHERE_SWEEPS}/chunk{{i}}.csv",
        meta=f"{SPHERE_SWEEPS}/chunk{{i}}.json",
        horizon=f"{SPHERE_SWEEPS}/chunk{{i}}_horizon.csv",
        horizon_meta=f"{SPHERE_SWEEPS}/chunk{{i}}_horizon.json",
    log:
        log_path("sphere_sweep_chunk_{i}"),
    benchmark:
        benchmark_path("sphere_sweep_chunk_{i}")
    wildcard_constraints:
        i=r"\d+",
    conda:
        NOFALL_ENV
    params:
        pendulum=config["pendulum"],
        seed=config["sphere"]["seed"],
        section=canonical(sphere_sweeps_lib.chunk_section(config["sphere"])),
    script:
        "../scripts/sphere_sweep_chunk.py"


rule sphere_sweep_merge:
    "The sphere's sweep as one table and its horizon check as another (chunks in grid order)."
    input:
        chunks=expand(f"{SPHERE_SWEEPS}/chunk{{i}}.csv", i=SPHERE_SWEEP_CHUNKS),
        horizons=expand(f"{SPHERE_SWEEPS}/chunk{{i}}_horizon.csv", i=SPHERE_SWEEP_CHUNKS),
        lib=library_sources("../scripts/sphere_sweep_merge.py"),
    output:
        table=report(
            f"{SPHERE}/sweeps.csv",
            caption="../report/sphere_sweeps.rst",
            category="Sphere",
            subcategory="Tables",
        ),
        meta=f"{SPHERE}/sweeps.json",
        horizon=f"{SPHERE}/sweeps_horizon.csv",
        horizon_meta=f"{SPHERE}/sweeps_horizon.json",
    log:
        log_path("sphere_sweep_merge"),
    benchmark:
        benchmark_path("sphere_sweep_merge")
    localrule: True
    conda:
        NOFALL_ENV
    script:
        "../scripts/sphere_sweep_merge.py"


rule sphere_sweep_figure:
    "The sphere's class diagrams over (mu, A/g) for linear and circular forcing (PDF and PNG)."
    input:
        lib=library_sources("../scripts/sphere_sweep_figure.py"),
        table=rules.sphere_sweep_merge.output.table,
    output:
        pdf=f"{SPHERE}/figures/sweeps.pdf",
        png=report(
            f"{SPHERE}/figures/sweeps.png",
            caption="../report/sphere_sweeps_figure.rst",
            category="Sphere",
            subcategory="Figures",
        ),
    log:
        log_path("sphere_sweep_figure"),
    benchmark:
        benchmark_path("sphere_sweep_figure")
    localrule: True
    conda:
        NOFALL_ENV
    script:
        "../scripts/sphere_sweep_figure.py"


rule sphere_numbers:
    "Headline numbers of the sphere family (numbers.json for the paper)."
    input:
        **{item: f"{SPHERE_VALIDATION}/{item}.csv" for item in sphere_lib.ITEMS},
        wazewski=rules.sphere_wazewski_table.output.table,
        never_fall=rules.sphere_never_fall.output.table,
        sweeps=rules.sphere_sweep_merge.output.table,
        sweeps_horizon=rules.sphere_sweep_merge.output.horizon,
        lib=library_sources("../scripts/sphere_numbers.py"),
    output:
        numbers=report(
            f"{SPHERE}/numbers.json",
            caption="../report/sphere_numbers.rst",
            category="Sphere",
            subcategory="Tables",
        ),
    log:
        log_path("sphere_numbers"),
    benchmark:
        benchmark_path("sphere_numbers")
    localrule: True
    conda:
        NOFALL_ENV
    params:
        pendulum=config["pendulum"],
        section=canonical(config["sphere"]),
    script:
        "../scripts/sphere_numbers.py"


#: Every output of the family (figures as PDF and PNG, the tables, the headline numbers).
TARGETS["sphere"] = [
    *(f"{SPHERE_VALIDATION}/{item}.csv" for item in sphere_lib.ITEMS),
    *without_sidecars(
        rules.sphere_trajectories.output,
        rules.sphere_figures.output,
        rules.sphere_wazewski_table.output,
        rules.sphere_never_fall.output,
        rules.sphere_wazewski_figure.output,
        rules.sphere_sweep_merge.output,
        rules.sphere_sweep_figure.output,
        rules.sphere_numbers.output,
    ),
]
NUMBERS["sphere"] = str(rules.sphere_numbers.output.numbers)
PAPER_FIGURES["sphere"] = [f"{SPHERE}/figures/{f}.pdf" for f in SPHERE_FIGURES]
# The notebook: every validation table, the Ważewski summaries, the cells and exit map of the first
# Ważewski case, the rest/cone table, and the run's config for its live computations.
NOTEBOOK_INPUTS["sphere"] = {
    "numbers": NUMBERS["sphere"],
    "config": NOTEBOOK_CONFIG,
    **{item: f"{SPHERE_VALIDATION}/{item}.csv" for item in sphere_lib.ITEMS},
    "wazewski": str(rules.sphere_wazewski_table.output.table),
    "cells": f"{SPHERE_WAZEWSKI}/{SPHERE_CASES[0]}_cells.csv",
    "exit_map": f"{SPHERE_WAZEWSKI}/{SPHERE_CASES[0]}_map.csv",
    "never_fall": str(rules.sphere_never_fall.output.table),
}
