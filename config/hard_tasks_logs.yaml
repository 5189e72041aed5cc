# Regenerate the hard-task study's figures, tables and report from the committed raw logs in
# results/hard (results/hard/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/hard_tasks.yaml config/hard_tasks_logs.yaml
# It names every run of config/hard_tasks.yaml, all trained: FetchPush-v4 (original and paper_table1,
# seeds 100-102), FetchPickAndPlace-v4 and FetchSlide-v4 (both sets, seed 100, 15 epochs).
raw_logs_only: true
compare:
  tasks: [FetchPush-v4, FetchPickAndPlace-v4, FetchSlide-v4]
  seeds: [100, 101, 102]
