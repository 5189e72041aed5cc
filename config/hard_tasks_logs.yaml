# Regenerate the hard-task study's figures, tables and report from the committed raw logs in
# results/hard (results/hard/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/hard_tasks.yaml config/hard_tasks_logs.yaml
# It names the runs that exist: FetchPush-v4, original and paper_table1, the seeds below; the
# FetchPickAndPlace-v4 and FetchSlide-v4 runs of config/hard_tasks.yaml have not been trained yet.
raw_logs_only: true
compare:
  tasks: [FetchPush-v4]
  seeds: [100, 101, 102]
