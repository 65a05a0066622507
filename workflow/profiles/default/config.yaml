# Local execution (snakemake picks this profile up with --workflow-profile workflow/profiles/default,
# or by default since it lives at workflow/profiles/default). Threads and cores live here, not in config/.
cores: 2
printshellcmds: true
keep-going: false
rerun-incomplete: true
show-failed-logs: true
latency-wait: 5
