# Run the same DAG on a SLURM cluster with the Snakemake SLURM executor plugin (Snakemake >= 8):
#   pip install snakemake-executor-plugin-slurm          # into the project venv, on the login node
#   .venv/bin/snakemake --workflow-profile workflow/profiles/slurm [--configfile config/quick.yaml]
# Every rule becomes one sbatch job; the sweeps are cut into one job per mu row (rule sweeps_chunk), so
# a sweep spreads over as many nodes as it has rows. The working directory must be on a file system
# shared by the login and compute nodes (results/, .snakemake/ and the venv are read from there).
# Results are identical to a local run: every table is independent of where and in which order jobs ran.
executor: slurm
jobs: 100                 # jobs queued or running at once
latency-wait: 60          # [s] shared file systems can be slow to show a job's outputs
retries: 1                # resubmit a job once (e.g. after a node failure)
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
keep-going: true          # one failed job does not stop independent ones
# Account and partition of your cluster (the plugin can guess the account; the partition it cannot):
default-resources:
  # slurm_account: "my_account"
  # slurm_partition: "short"
  runtime: 30             # [min] wall-time limit of one job
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  sweeps_chunk:           # one mu row: ~16 shootings, each well under a second on one core
    runtime: 20
    mem_mb: 1500
  sweeps_scaling:
    runtime: 20
set-threads:
  sweeps_chunk: 1
  sweeps_scaling: 1
