# Local execution. Snakemake loads it by default: it looks for profiles/default next to the Snakefile,
# and the repository's profiles/ is a link to workflow/profiles/. Threads and cores live here, not in config/.
cores: 2
# Off: every rule but one runs a script, for which Snakemake would print "Shell command: None".
printshellcmds: false
keep-going: false
rerun-incomplete: true
show-failed-logs: true
latency-wait: 5
# No directory lock: Snakemake cannot tell a killed run's lock from a live one, so after a crash the
# plain rerun would refuse ("Directory cannot be locked") until `snakemake --unlock`. The reviewer's
# rerun matters more here than guarding against two concurrent runs in one directory (and even then
# every output is written through a temporary file and a rename, so no reader sees a partial file).
nolock: true
