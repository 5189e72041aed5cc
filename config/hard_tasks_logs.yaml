# Regenerate the five-task comparison's figures, tables and report from the committed raw logs in
# results/hard (results/hard/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/hard_tasks.yaml config/hard_tasks_logs.yaml
# It names exactly the runs committed so far (the comparison is under way): FetchPush-v4 (original
# and paper_table1, seeds 100-102), FetchPickAndPlace-v4 and FetchSlide-v4 (both sets, seed 100,
# 15 epochs: the study's first sitting, before the cap became 50). Extend it as runs land.
raw_logs_only: true
scale_note: >-
  five-task comparison, the runs committed so far: 4 workers, 50 cycles per epoch (20,000 env
  steps), each run stops at the first epoch with test success >= 0.85 or at its cap; FetchPush
  seeds 100-102 up to 50 epochs, FetchPickAndPlace and FetchSlide seed 100 up to 15; original vs
  the paper's Table 1 parameters
compare:
  tasks: [FetchPush-v4, FetchPickAndPlace-v4, FetchSlide-v4]
  seeds: [100, 101, 102]
  per_task:
    FetchPickAndPlace-v4: {seeds: [100], train: {epochs: 15}}
    FetchSlide-v4: {seeds: [100], train: {epochs: 15}}
