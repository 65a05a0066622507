# Rules that run on the submitting host under a cluster executor (workflow/profiles/slurm/), not as
# batch jobs: each takes about a second or two and a few tens of MB (results/benchmarks/ of the quick
# config), less than queueing it would cost. Locally this changes nothing. Included after every rule
# file, so a new family's <family>_numbers rule is covered without an edit here.

#: Rules by exact name, besides every rule whose name ends in "_numbers" (merges, paper, archive).
SUBMIT_HOST_RULES = ("sweeps_merge", "notebook_config", "paper_toolchain", "paper_buildinfo", "paper_pdf", "archive")

workflow.localrules(*(r.name for r in workflow.rules if r.name.endswith("_numbers") or r.name in SUBMIT_HOST_RULES))
