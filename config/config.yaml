# Local default: `snakemake --cores 2` runs every experiment of the paper at a scale that fits
# 2 CPU cores and about 30 minutes, on FetchReach-v4 (the one task that learns in minutes on a
# CPU). The paper's scale is config/paper.yaml; every block is explained in config/README.md.
# Keep each key that is set here also set in paper.yaml: --configfile merges key by key.

results_dir: results/local
scale_note: >-
  local scale: FetchReach-v4 only, 1 worker, 5 cycles per epoch (half of baselines' FetchReach
  epoch), GA population 6 x 4 generations (training capped at 5 epochs; learning rates searched
  in [0, 0.01]), 5 evaluation seeds; not the paper's scale
raw_logs_only: false

# Every training (GA evaluations, sweep, comparison) unless a block below overrides a field.
train:
  epochs: 8
  stop_at: 0.85
  workers: 1
  n_cycles: 5
  n_test_rollouts: 10
  n_batches: 40
  batch_size: 256
  rollout_batch_size: 2
  replay_k: 4
  buffer_size: 1000000
  hidden: [256, 256, 256]
  precision: fp32
  threads: 1

# Shared by both GA experiments.
ga:
  scheme: generational
  population_size: 6
  generations: 4
  selection_pressure: 1.5
  crossover_swap_prob: 0.5
  mutation_rate: 0.1
  # One elite keeps the best so far; it is served by the fitness cache (no training).
  elitism: 1
  pairs: 5
  decoding: paper
  never_reached: zero
  train_seed: 0
  bounds: {}
  fixed: {}
  # Racing (race_factor), the finer fitness (fitness: env_steps, fine_test_cycles), training
  # seeds (train_seeds), TPE (scheme: tpe) and random search (the random_search block) are ours,
  # and this default uses none of them: it runs the paper's GA, so that its figures are the
  # paper's procedure at a small scale and its committed results/reference stays reproducible.
  # What the GA study found of them is in docs/ga.md and results/ga_study/.
  train:
    # The fitness only needs the first epoch at stop_at; a never-converging individual costs
    # at most this many epochs (fitness resolution 1/1 .. 1/5).
    epochs: 5

# Fig. 1: polyak sweep (the paper: FetchPickAndPlace).
tau_sweep:
  enabled: true
  tasks: [FetchReach-v4]
  polyaks: [0.05, 0.50, 0.95]
  seeds: [100, 101]
  train: {}

# Fig. 2-3: GA over polyak and gamma (the paper: 10 runs on FetchPush, 2 on FetchSlide).
ga_polyak_gamma:
  enabled: true
  runs:
    - {task: FetchReach-v4, ga_seeds: [0, 1]}
  ga: {}

# Fig. 4: GA over all six parameters (the paper: once per task).
ga_all:
  enabled: true
  runs:
    - {task: FetchReach-v4, ga_seeds: [0]}
  ga:
    # Learning rates searched in [0, 0.01], not the paper's [0, 1]: in [0, 1] almost no candidate learns
    # (docs/ga.md, "First, at the paper's learning rates: no arm can learn").
    bounds:
      q_lr: [0.0, 0.01]
      pi_lr: [0.0, 0.01]

# Beyond the paper: random search with the GA's budget (docs/ga.md). Off here: this default
# reproduces the paper's procedure (and its committed reference run); config/ga_study/ compares
# random search, racing and the finer fitness with the paper's GA.
random_search:
  enabled: false
  # null: the shared `ga` block's evaluations, from the GA's stream; polyak_gamma or all: the
  # control of that GA experiment (its trainings, a stream of its own; docs/ga.md).
  match: null
  runs: []
  ga: {}

# Fig. 2-4: original vs each GA run's best, on seeds the GA never trained on.
compare:
  enabled: true
  tasks: []
  seeds: [100, 101, 102, 103, 104]
  # Named parameter sets beside the GA-found ones: baselines' originals and the paper's Table 1.
  param_sets: [original, paper_table1]
  stop: false
  per_task: {}
  train: {}

resources:
  train: {runtime: 30, mem_mb: 2000}
  train_per_task: {}
  ga_step: {runtime: 5, mem_mb: 1000}
