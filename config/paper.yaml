# The paper's scale (Sehgal et al., IRC 2019): population 30, 30 generations, 4 workers,
# 50 epochs, threshold 0.85, 10 evaluation seeds, the paper's tasks. Weeks of CPU time: run it on
# a cluster, `snakemake --workflow-profile profiles/slurm --configfile config/paper.yaml`
# (docs/workflow.md). Every key of config/config.yaml is restated here, because --configfile
# merges into it key by key.

results_dir: results/paper
scale_note: >-
  paper scale: GA population 30 x 30 generations, 4 workers, 50 epochs, threshold 0.85,
  10 evaluation seeds
raw_logs_only: false

train:
  epochs: 50
  stop_at: 0.85
  workers: 4
  n_cycles: null          # baselines: FetchReach 10, the others 50
  n_test_rollouts: 10
  n_batches: 40
  batch_size: 256
  rollout_batch_size: 2
  replay_k: 4
  buffer_size: 1000000
  hidden: [256, 256, 256]
  precision: fp32
  threads: 4              # one job = the paper's 4 CPUs

# The paper's GA: racing, the finer fitness and random search (docs/ga.md) stay off here.
ga:
  scheme: generational
  population_size: 30
  generations: 30
  selection_pressure: 1.5
  crossover_swap_prob: 0.5
  mutation_rate: 0.1
  elitism: 0
  pairs: 5
  decoding: paper
  never_reached: zero
  train_seed: 0
  bounds: {}
  fixed: {}
  train:
    epochs: 50            # the original code's cap; a never-converged run scores 0

tau_sweep:
  enabled: true
  tasks: [FetchPickAndPlace-v4]
  polyaks: [0.05, 0.25, 0.50, 0.75, 0.95]
  seeds: [100, 101, 102]
  train: {}

ga_polyak_gamma:
  enabled: true
  runs:
    - {task: FetchPush-v4, ga_seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
    - {task: FetchSlide-v4, ga_seeds: [0, 1]}
  ga: {}

ga_all:
  enabled: true
  runs:
    - {task: FetchReach-v4, ga_seeds: [0]}
    - {task: FetchPush-v4, ga_seeds: [0]}
    - {task: FetchSlide-v4, ga_seeds: [0]}
    - {task: FetchPickAndPlace-v4, ga_seeds: [0]}
    - {task: DoorOpening-v0, ga_seeds: [0]}
  ga:
    # The paper's range, stated so that it replaces the local config's narrower one.
    bounds:
      q_lr: [0.0, 1.0]
      pi_lr: [0.0, 1.0]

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
  seeds: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
  # Named parameter sets beside the GA-found ones: baselines' originals and the paper's Table 1.
  param_sets: [original, paper_table1]
  stop: false
  per_task: {}
  train: {}

resources:
  train: {runtime: 720, mem_mb: 6000}
  train_per_task: {}
  ga_step: {runtime: 10, mem_mb: 1000}
