# The hard-task study (docs/hard_tasks.md): does our trainer learn FetchPush, FetchPickAndPlace and
# FetchSlide the way baselines does, and do the paper's Table 1 parameters beat the original ones?
# No GA: the two named parameter sets of compare.param_sets, trained at the paper's 4 workers and
# baselines' 50 cycles per epoch, each run stopping at the first epoch with test success >= 0.85
# or at the cap. Run with:
#   snakemake --cores 2 --configfile config/hard_tasks.yaml
# Each key here replaces the one of config/config.yaml (--configfile merges key by key).

results_dir: results/hard
scale_note: >-
  hard-task study: 4 workers, 50 cycles per epoch (baselines' epoch x 4 = 20,000 env steps), each
  run stops at the first epoch with test success >= 0.85 or at its cap; FetchPush up to 50 epochs,
  FetchPickAndPlace and FetchSlide up to 15; no GA (original vs the paper's Table 1 parameters)
raw_logs_only: false

train:
  epochs: 50
  stop_at: 0.85
  workers: 4
  n_cycles: null
  n_test_rollouts: 10
  n_batches: 40
  batch_size: 256
  rollout_batch_size: 2
  replay_k: 4
  buffer_size: 1000000
  hidden: [256, 256, 256]
  precision: fp32
  threads: 1

tau_sweep:
  enabled: false
  tasks: []
  polyaks: [0.95]
  seeds: [100]
  train: {}

ga_polyak_gamma:
  enabled: false
  runs: []
  ga: {}

ga_all:
  enabled: false
  runs: []
  ga: {}

random_search:
  enabled: false
  runs: []
  ga: {}

compare:
  enabled: true
  tasks: [FetchPush-v4, FetchPickAndPlace-v4, FetchSlide-v4]
  seeds: [100, 101, 102]
  param_sets: [original, paper_table1]
  stop: true
  per_task:
    FetchPickAndPlace-v4: {seeds: [100], train: {epochs: 15}}
    FetchSlide-v4: {seeds: [100], train: {epochs: 15}}
  train: {}

resources:
  train: {runtime: 180, mem_mb: 3000}
  ga_step: {runtime: 5, mem_mb: 1000}
