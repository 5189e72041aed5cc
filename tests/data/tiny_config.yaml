# The whole DAG at the smallest scale that still runs every rule: tests/test_workflow.py runs it
# end to end through `snakemake` in CI. Nothing learns at this scale. Every key of
# config/config.yaml is restated (--configfile merges into it key by key).
results_dir: results/tiny
scale_note: "tiny CI scale: FetchReach-v4, 1-2 epochs of 1 cycle, population 3, 2 generations; nothing learns"
raw_logs_only: false
train:
  epochs: 2
  stop_at: 0.85
  workers: 1
  n_cycles: 1
  n_test_rollouts: 1
  n_batches: 5
  batch_size: 64
  rollout_batch_size: 2
  replay_k: 4
  buffer_size: 10000
  hidden: [32, 32]
  precision: fp32
  threads: 1
ga:
  scheme: generational
  population_size: 3
  generations: 2
  selection_pressure: 1.5
  crossover_swap_prob: 0.5
  mutation_rate: 0.1
  elitism: 1
  pairs: 5
  decoding: paper
  never_reached: zero
  train_seed: 0
  bounds: {}
  fixed: {}
  train:
    epochs: 1
tau_sweep:
  enabled: true
  tasks: [FetchReach-v4]
  polyaks: [0.50, 0.95]
  seeds: [1]
  train: {}
ga_polyak_gamma:
  enabled: true
  runs:
    - {task: FetchReach-v4, ga_seeds: [0]}
  ga: {}
ga_all:
  enabled: true
  runs:
    - {task: FetchReach-v4, ga_seeds: [0]}
  ga:
    bounds:
      q_lr: [0.0, 0.01]
      pi_lr: [0.0, 0.01]

random_search:
  enabled: false
  # null: the shared `ga` block's evaluations, from the GA's stream; polyak_gamma or all: the
  # control of that GA experiment (its trainings, a stream of its own; docs/ga.md).
  match: null
  runs: []
  ga: {}

compare:
  enabled: true
  tasks: []
  seeds: [1]
  param_sets: [original]
  stop: false
  per_task: {}
  train: {}
resources:
  train: {runtime: 10, mem_mb: 2000}
  train_per_task: {}
  ga_step: {runtime: 5, mem_mb: 1000}
