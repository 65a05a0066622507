# nofall: every result of the paper, from config/config.yaml (scientific parameters only).
#   snakemake -j2                                  the full run
#   snakemake -j2 --configfile config/quick.yaml   the CI-sized run
#   snakemake --lint                               must report nothing
# Threads, cores and the executor come from the command line or workflow/profiles/.


# Relative to this file, not to --directory, so a run in another working directory reads the same
# defaults (a --configfile given on the command line is merged over them).
configfile: os.path.join(workflow.basedir, "config", "config.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/validation.smk"


rule all:
    default_target: True
    input:
        all_targets(),
