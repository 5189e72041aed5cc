# Regenerate the five-task comparison's figures, tables and report from the committed raw logs in
# results/hard (results/hard/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/hard_tasks.yaml config/hard_tasks_logs.yaml
# It names exactly the runs committed so far for both sets (the comparison is under way):
# FetchReach-v4 (seeds 100-109), FetchPush-v4 (seeds 100-104; paper_table1 105-108 are committed
# too, and join when their original runs do), FetchPickAndPlace-v4 and FetchSlide-v4 (seed 100,
# 15 epochs: the study's first sitting, before the cap became 50). Extend it as runs land.
raw_logs_only: true
scale_note: >-
  five-task comparison, the runs committed so far: 4 workers, baselines' cycles per epoch (50, a
  20,000-step epoch; FetchReach 10), each run stops at the first epoch with test success >= 0.85
  or at its cap; FetchReach seeds 100-109 and FetchPush seeds 100-104 up to 50 epochs,
  FetchPickAndPlace and FetchSlide seed 100 up to 15; original vs the paper's Table 1 parameters
compare:
  tasks: [FetchReach-v4, FetchPush-v4, FetchPickAndPlace-v4, FetchSlide-v4]
  seeds: [100, 101, 102]
  per_task:
    FetchReach-v4: {seeds: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]}
    FetchPush-v4: {seeds: [100, 101, 102, 103, 104]}
    FetchPickAndPlace-v4: {seeds: [100], train: {epochs: 15}}
    FetchSlide-v4: {seeds: [100], train: {epochs: 15}}
