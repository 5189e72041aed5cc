# The five-task comparison (the paper's Figure 4; docs/hard_tasks.md): do the paper's Table 1
# parameters beat the original ones on FetchReach, FetchPush, FetchPickAndPlace, FetchSlide and
# DoorOpening? No GA: the two named parameter sets of compare.param_sets, trained at the paper's 4
# workers and baselines' cycles per epoch (50; FetchReach 10), each run stopping at the first epoch
# with test success >= 0.85 or at 50 epochs. FetchPush seeds 100-102 and the 15-epoch
# FetchPickAndPlace / FetchSlide seed-100 runs came first (results/hard/PROVENANCE.md); the latter
# two are retrained to 50 epochs (no checkpoint of them exists to continue from). Precision fp32 for
# every task (the study's one precision; PROVENANCE.md gives each machine's CPU flags). Run with:
#   snakemake --cores 2 --configfile config/hard_tasks.yaml
# Each key here replaces the one of config/config.yaml (--configfile merges key by key).

results_dir: results/hard
scale_note: >-
  five-task comparison: 4 workers, baselines' cycles per epoch (50, FetchReach 10; a 50-cycle
  epoch is 20,000 env steps), each run stops at the first epoch with test success >= 0.85 or at 50
  epochs; 10 seeds (100-109) on FetchReach, FetchPush and DoorOpening, 3 (100-102) on
  FetchPickAndPlace and FetchSlide; no GA (original vs the paper's Table 1 parameters)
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
  tasks: [FetchPush-v4, FetchReach-v4, DoorOpening-v0, FetchPickAndPlace-v4, FetchSlide-v4]
  seeds: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
  param_sets: [original, paper_table1]
  stop: true
  per_task:
    FetchPickAndPlace-v4: {seeds: [100, 101, 102]}
    FetchSlide-v4: {seeds: [100, 101, 102]}
  train: {}

resources:
  # Peaks at the start with 4 workers (bench/results/peak_rss.csv): Fetch 564-577 MB, DoorOpening
  # 2,892 MB; a 50-epoch run's replay buffer adds 134-142 MB; requests are 1.25 x their sum, rounded up.
  train: {runtime: 180, mem_mb: 1000}
  train_per_task:
    DoorOpening-v0: {mem_mb: 4000}
  ga_step: {runtime: 5, mem_mb: 1000}
