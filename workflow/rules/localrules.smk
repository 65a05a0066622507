# Rules that run on the submitting host under a cluster executor (workflow/profiles/slurm/), not as
# batch jobs. Each takes seconds and at most 0.34 GB (results/benchmarks/ of the quick config), less
# than a batch job costs before it starts: sbatch, the queue, the status polling and two Snakemake
# starts on the node (the job step parses the workflow, then srun's job does again), about 9 s of
# CPU each. Locally this changes nothing. Included after every rule file, so a new family's
# <family>_numbers and figure rules are covered without an edit here.

#: Rules by exact name: the sweeps' merges, the notebooks (papermill, then HTML), the paper, the archive.
SUBMIT_HOST_RULES = (
    "sweeps_merge",
    "notebook_config",
    "notebook_run",
    "notebook_html",
    "paper_toolchain",
    "paper_buildinfo",
    "paper_pdf",
    "archive",
)


def runs_on_submit_host(name):
    """True for the rules above, every *_numbers rule and every figure rule (*_figure, *_figure_*, *_figures)."""
    return name in SUBMIT_HOST_RULES or name.endswith(("_numbers", "_figure", "_figures")) or "_figure_" in name


workflow.localrules(*(r.name for r in workflow.rules if runs_on_submit_host(r.name)))
