# The one-page summary <results_dir>/summary.md: every family's numbers.json (the NUMBERS registry) in one
# Markdown table, with links to the figures of PAPER_FIGURES (their PNGs, which a browser shows)
# and to the animations (ANIMATION_ENTRIES of animations.smk, included before this file).
# Included after paper.smk (PAPER_FAMILIES, PAPER_FIGURE_FILES); not a result family, so it is
# registered in TARGETS only after paper.smk and archive.smk have read the families from TARGETS.

SUMMARY = f"{RESULTS}/summary.md"


rule summary:
    "<results_dir>/summary.md: the headline numbers on one page, then every number with links to the figures."
    input:
        lib=library_sources("../scripts/summary_write.py"),
        numbers=[NUMBERS[f] for f in PAPER_FAMILIES],
        figures=PAPER_FIGURE_FILES,
        pngs=[os.path.splitext(p)[0] + ".png" for p in PAPER_FIGURE_FILES],
        animations=ANIMATION_TARGETS,
    output:
        summary=report(SUMMARY, caption="../report/summary.rst", category="Summary"),
    log:
        log_path("summary"),
    benchmark:
        benchmark_path("summary")
    conda:
        NOFALL_ENV
    params:
        numbers={f: NUMBERS[f] for f in PAPER_FAMILIES},
        figures={f: list(PAPER_FIGURES.get(f, [])) for f in PAPER_FAMILIES},
        animations=ANIMATION_ENTRIES,
    script:
        "../scripts/summary_write.py"


TARGETS["summary"] = [SUMMARY]
