# Integrator validation (docs/solvers.md §4): every solver against closed forms, work-precision and
# observed orders, energy, the paper's a-priori bound; tables, figures and headline numbers under
# results/validation/. Wall-clock times go only to *_timing.csv tables and results/benchmarks/.


wildcard_constraints:
    wp_case="|".join(WP_CASES),


rule validation_orbits:
    input:
        lib=library_sources("../scripts/validation_orbits.py"),
    output:
        table=report(
            validation_path("orbit_errors.csv"),
            caption="../report/orbit_errors_table.rst",
            category="Validation",
            subcategory="Tables",
        ),
        meta=validation_path("orbit_errors.json"),
    log:
        log_path("validation_orbits"),
    benchmark:
        benchmark_path("validation_orbits")
    params:
        pendulum=config["pendulum"],
        section=config["validation"]["orbit"],
        seed=config["validation"]["seed"],
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_orbits.py"


rule validation_work_precision:
    input:
        lib=library_sources("../scripts/validation_work_precision.py"),
    output:
        table=validation_path("work_precision_{wp_case}.csv"),
        meta=validation_path("work_precision_{wp_case}.json"),
        timing=validation_path("work_precision_{wp_case}_timing.csv"),
        timing_meta=validation_path("work_precision_{wp_case}_timing.json"),
    log:
        log_path("validation_work_precision_{wp_case}"),
    benchmark:
        benchmark_path("validation_work_precision_{wp_case}")
    params:
        pendulum=config["pendulum"],
        section=config["validation"]["work_precision"],
        seed=config["validation"]["seed"],
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_work_precision.py"


rule validation_orders:
    input:
        lib=library_sources("../scripts/validation_orders.py"),
        tables=expand(rules.validation_work_precision.output.table, wp_case=WP_CASES),
    output:
        table=report(
            validation_path("orders.csv"),
            caption="../report/orders_table.rst",
            category="Validation",
            subcategory="Tables",
        ),
        meta=validation_path("orders.json"),
    log:
        log_path("validation_orders"),
    benchmark:
        benchmark_path("validation_orders")
    params:
        section=config["validation"]["work_precision"],
        seed=config["validation"]["seed"],
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_orders.py"


rule validation_energy:
    input:
        lib=library_sources("../scripts/validation_energy.py"),
    output:
        table=report(
            validation_path("energy.csv"),
            caption="../report/energy_table.rst",
            category="Validation",
            subcategory="Tables",
        ),
        meta=validation_path("energy.json"),
    log:
        log_path("validation_energy"),
    benchmark:
        benchmark_path("validation_energy")
    params:
        pendulum=config["pendulum"],
        section=config["validation"]["energy"],
        seed=config["validation"]["seed"],
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_energy.py"


rule validation_apriori:
    input:
        lib=library_sources("../scripts/validation_apriori.py"),
    output:
        table=report(
            validation_path("apriori.csv"),
            caption="../report/apriori_table.rst",
            category="Validation",
            subcategory="Tables",
        ),
        meta=validation_path("apriori.json"),
        samples=validation_path("apriori_samples.csv"),
        samples_meta=validation_path("apriori_samples.json"),
    log:
        log_path("validation_apriori"),
    benchmark:
        benchmark_path("validation_apriori")
    params:
        pendulum=config["pendulum"],
        section=config["validation"]["apriori"],
        seed=config["validation"]["seed"],
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_apriori.py"


rule validation_figure_orbit_errors:
    input:
        lib=library_sources("../scripts/validation_figure_orbit_errors.py"),
        table=rules.validation_orbits.output.table,
    output:
        pdf=report(
            figure_path("orbit_errors", "pdf"),
            caption="../report/orbit_errors.rst",
            category="Validation",
            subcategory="Figures",
        ),
        png=figure_path("orbit_errors", "png"),
    log:
        log_path("validation_figure_orbit_errors"),
    benchmark:
        benchmark_path("validation_figure_orbit_errors")
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_figure_orbit_errors.py"


rule validation_figure_work_precision:
    input:
        lib=library_sources("../scripts/validation_figure_work_precision.py"),
        tables=expand(rules.validation_work_precision.output.table, wp_case=WP_CASES),
        timing=expand(rules.validation_work_precision.output.timing, wp_case=WP_CASES),
    output:
        pdf=report(
            figure_path("work_precision", "pdf"),
            caption="../report/work_precision.rst",
            category="Validation",
            subcategory="Figures",
        ),
        png=figure_path("work_precision", "png"),
    log:
        log_path("validation_figure_work_precision"),
    benchmark:
        benchmark_path("validation_figure_work_precision")
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_figure_work_precision.py"


rule validation_figure_energy:
    input:
        lib=library_sources("../scripts/validation_figure_energy.py"),
        table=rules.validation_energy.output.table,
    output:
        pdf=report(
            figure_path("energy", "pdf"),
            caption="../report/energy.rst",
            category="Validation",
            subcategory="Figures",
        ),
        png=figure_path("energy", "png"),
    log:
        log_path("validation_figure_energy"),
    benchmark:
        benchmark_path("validation_figure_energy")
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_figure_energy.py"


rule validation_figure_apriori:
    input:
        lib=library_sources("../scripts/validation_figure_apriori.py"),
        table=rules.validation_apriori.output.table,
        samples=rules.validation_apriori.output.samples,
    output:
        pdf=report(
            figure_path("apriori", "pdf"),
            caption="../report/apriori.rst",
            category="Validation",
            subcategory="Figures",
        ),
        png=figure_path("apriori", "png"),
    log:
        log_path("validation_figure_apriori"),
    benchmark:
        benchmark_path("validation_figure_apriori")
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_figure_apriori.py"


rule validation_numbers:
    input:
        lib=library_sources("../scripts/validation_numbers.py"),
        orbits=rules.validation_orbits.output.table,
        orders=rules.validation_orders.output.table,
        energy=rules.validation_energy.output.table,
        apriori=rules.validation_apriori.output.table,
    output:
        numbers=report(
            validation_path("numbers.json"),
            caption="../report/numbers.rst",
            category="Validation",
            subcategory="Tables",
        ),
    log:
        log_path("validation_numbers"),
    benchmark:
        benchmark_path("validation_numbers")
    params:
        seed=config["validation"]["seed"],
        validation=config["validation"],
        pendulum=config["pendulum"],
    conda:
        NOFALL_ENV
    script:
        "../scripts/validation_numbers.py"
