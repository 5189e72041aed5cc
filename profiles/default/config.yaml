# Used by a plain `snakemake` run from the repository root: Snakemake finds profiles/default beside
# the Snakefile. Local execution on this machine's cores.
cores: 2
# An interrupted run (Ctrl-C, a killed job, a crash) leaves incomplete outputs; redo them.
rerun-incomplete: true
printshellcmds: true
# Stop scheduling new jobs at the first failure: a failed training means something is wrong.
keep-going: false
# A shared file system may show an output a little late.
latency-wait: 10
show-failed-logs: true
