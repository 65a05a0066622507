# Animations: a periodic orbit of section periodic on its moving pivot, beside the
# phase-strip trace -> results/animations/orbit_<case>.gif / .mp4; a Ważewski survivor beside a
# start that falls -> survivor_pair.*; the exit maps filling in as the horizon grows -> exit_map.*; the
# spherical pendulum in 3-D: its steady cone -> sphere_cone.*, the located start of a sphere Ważewski
# case -> sphere_survivor.*. Drawn from the families' tables, so an animation change reruns no search.
# Not a result family (no numbers, no paper section): it is listed in ARTIFACT_KEYS (paper.smk) and
# included after paper.smk, before archive.smk (archived).

from nofall.families import animations as _animations_lib

config.setdefault("animations", {})
validate(config["animations"], "animations.schema.yaml")

ANIMATIONS_DIR = f"{RESULTS}/animations"
_periodic_cases = {c["name"]: c for c in config["periodic"]["cases"]}
# The Ważewski animations (a survivor beside a fall; the exit maps filling in) read the wazewski tables.
_wazewski_cases = {c["name"]: c for c in config["wazewski"]["cases"]}
# The sphere animations read the sphere family's trajectories and Ważewski summaries (sphere.smk).
_sphere_cases = sphere_surv.case_names(config["sphere"])
_animations_lib.check_section(config["animations"], _periodic_cases, _wazewski_cases, _sphere_cases)

ANIMATION_TARGETS = [
    f"{ANIMATIONS_DIR}/orbit_{c}.{ext}"
    for c in config["animations"]["cases"]
    for ext in config["animations"]["formats"]
]

ANIMATION_TARGETS += [
    f"{ANIMATIONS_DIR}/{n}.{ext}"
    for n in ("survivor_pair", "exit_map", "sphere_cone", "sphere_survivor")
    for ext in config["animations"]["formats"]
]

#: (description, files) of every animation, for the summary page.
ANIMATION_ENTRIES = [
    *(
        (
            f"periodic orbit of case {c} on its moving pivot, with its phase-strip trace",
            [f"{ANIMATIONS_DIR}/orbit_{c}.{ext}" for ext in config["animations"]["formats"]],
        )
        for c in config["animations"]["cases"]
    ),
    (
        f"Ważewski survivor of case {config['animations']['survivor_pair']['case']} (to the shooting's horizon) "
        "beside a start just off it that falls",
        [f"{ANIMATIONS_DIR}/survivor_pair.{ext}" for ext in config["animations"]["formats"]],
    ),
    (
        "the Ważewski exit maps filling in as the horizon grows",
        [f"{ANIMATIONS_DIR}/exit_map.{ext}" for ext in config["animations"]["formats"]],
    ),
    (
        "the spherical pendulum's steady cone under circular forcing, in 3-D on its moving pivot",
        [f"{ANIMATIONS_DIR}/sphere_cone.{ext}" for ext in config["animations"]["formats"]],
    ),
    (
        f"the located start of the sphere's Ważewski case {config['animations']['sphere_survivor']['case']} "
        "(to the subdivision's horizon), in 3-D on its moving pivot",
        [f"{ANIMATIONS_DIR}/sphere_survivor.{ext}" for ext in config["animations"]["formats"]],
    ),
]


wildcard_constraints:
    anim_case="|".join(sorted(_periodic_cases)) or "(?!)",
    anim_format="gif|mp4",


rule animations_orbit:
    "Animation of one periodic orbit: the rod on its moving pivot beside the phase-strip trace (GIF or MP4)."
    input:
        lib=library_sources("../scripts/animations_orbit.py"),
        orbits=f"{PERIODIC}/orbits.csv",
        trajectories=f"{PERIODIC}/orbit_trajectories.csv",
    output:
        animation=report(
            f"{ANIMATIONS_DIR}/orbit_{{anim_case}}.{{anim_format}}",
            caption="../report/animations_orbit.rst",
            category="Animations",
        ),
    log:
        log_path("animations_orbit_{anim_case}_{anim_format}"),
    benchmark:
        benchmark_path("animations_orbit_{anim_case}_{anim_format}")
    conda:
        NOFALL_ENV
    params:
        case=lambda wc: _periodic_cases[wc.anim_case],
        section=config["animations"],
        l=config["pendulum"]["l"],
    script:
        "../scripts/animations_orbit.py"


rule animations_survivor_pair:
    "Animation of a Wazewski survivor and a start beside it that falls, on one moving pivot, with phase-strip traces."
    input:
        lib=library_sources("../scripts/animations_survivor_pair.py"),
        survivors=f"{WAZEWSKI}/survivors.csv",
        trajectories=f"{WAZEWSKI}/trajectories.csv",
    output:
        animation=report(
            f"{ANIMATIONS_DIR}/survivor_pair.{{anim_format}}",
            caption="../report/animations_survivor_pair.rst",
            category="Animations",
        ),
    log:
        log_path("animations_survivor_pair_{anim_format}"),
    benchmark:
        benchmark_path("animations_survivor_pair_{anim_format}")
    conda:
        NOFALL_ENV
    params:
        case=_wazewski_cases[config["animations"]["survivor_pair"]["case"]],
        section=config["animations"]["survivor_pair"],
        wazewski=config["wazewski"],
        pendulum=config["pendulum"],
        l=config["pendulum"]["l"],
    script:
        "../scripts/animations_survivor_pair.py"


rule animations_exit_map:
    "Animation of the Wazewski exit maps filling in as the horizon grows (from the one run per start of exit_maps.csv)."
    input:
        lib=library_sources("../scripts/animations_exit_map.py"),
        exit_maps=f"{WAZEWSKI}/exit_maps.csv",
    output:
        animation=report(
            f"{ANIMATIONS_DIR}/exit_map.{{anim_format}}",
            caption="../report/animations_exit_map.rst",
            category="Animations",
        ),
    log:
        log_path("animations_exit_map_{anim_format}"),
    benchmark:
        benchmark_path("animations_exit_map_{anim_format}")
    conda:
        NOFALL_ENV
    params:
        section=config["animations"]["exit_map"],
        wazewski=config["wazewski"],
        labels={c["name"]: c.get("label") or c["name"] for c in config["wazewski"]["cases"]},
    script:
        "../scripts/animations_exit_map.py"


rule animations_sphere_cone:
    "Animation of the sphere family's steady cone under circular forcing: the rod on its moving pivot in 3-D."
    input:
        lib=library_sources("../scripts/animations_sphere_cone.py"),
        trajectories=f"{SPHERE}/trajectories.csv",
    output:
        animation=report(
            f"{ANIMATIONS_DIR}/sphere_cone.{{anim_format}}",
            caption="../report/animations_sphere_cone.rst",
            category="Animations",
        ),
    log:
        log_path("animations_sphere_cone_{anim_format}"),
    benchmark:
        benchmark_path("animations_sphere_cone_{anim_format}")
    conda:
        NOFALL_ENV
    params:
        section=config["animations"]["sphere_cone"],
        cones=config["sphere"]["cones"],
        l=config["pendulum"]["l"],
    script:
        "../scripts/animations_sphere_cone.py"


rule animations_sphere_survivor:
    "Animation of the located start of a sphere Ważewski case, run again to its horizon: the rod on its moving pivot in 3-D."
    input:
        lib=library_sources("../scripts/animations_sphere_survivor.py"),
        summary=f"{SPHERE_WAZEWSKI}/{config['animations']['sphere_survivor']['case']}_summary.csv",
    output:
        animation=report(
            f"{ANIMATIONS_DIR}/sphere_survivor.{{anim_format}}",
            caption="../report/animations_sphere_survivor.rst",
            category="Animations",
        ),
    log:
        log_path("animations_sphere_survivor_{anim_format}"),
    benchmark:
        benchmark_path("animations_sphere_survivor_{anim_format}")
    conda:
        NOFALL_ENV
    params:
        section=config["animations"]["sphere_survivor"],
        case_section=canonical(
            sphere_surv.case_section(config["sphere"], config["animations"]["sphere_survivor"]["case"])
        ),
        pendulum=config["pendulum"],
    script:
        "../scripts/animations_sphere_survivor.py"


TARGETS["animations"] = list(ANIMATION_TARGETS)
