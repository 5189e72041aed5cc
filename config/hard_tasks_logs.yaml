# Regenerate the hard-task study's figures, tables and report from the committed raw logs in
# results/hard (results/hard/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/hard_tasks.yaml config/hard_tasks_logs.yaml
# It names the runs that exist: FetchPush-v4 (original and paper_table1, seeds 100-102) and
# FetchPickAndPlace-v4 (both sets, seed 100, 15 epochs); the FetchSlide-v4 runs of
# config/hard_tasks.yaml have not been trained yet.
raw_logs_only: true
compare:
  tasks: [FetchPush-v4, FetchPickAndPlace-v4]
  seeds: [100, 101, 102]
