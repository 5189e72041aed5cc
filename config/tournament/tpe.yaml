# The FetchReach tournament (docs/ga.md), arm "tpe": Optuna's TPE (scheme tpe) on one training seed
# with the paper's fitness, population 7 x 3 generations (no elites) = 21 trainings per run; its
# random generation 0 from a stream of its own (rng_stream 2). The original parameters' held-out
# runs are paper_ga's (a symbolic link).
#   snakemake --cores 2 --configfile config/tournament/tpe.yaml
results_dir: results/tournament/tpe
scale_note: >-
  FetchReach tournament: FetchReach-v4, 1 worker, 5 cycles per epoch, six parameters (learning
  rates in [0, 0.1]), 21 trainings per search run capped at 15 epochs, 5 runs per arm, bests on 10
  held-out seeds (8 epochs)
raw_logs_only: false
tau_sweep: {enabled: false, tasks: [], polyaks: [0.95], seeds: [100], train: {}}
ga:
  train: {epochs: 15}
ga_polyak_gamma: {enabled: false, runs: [], ga: {}}
ga_all:
  enabled: true
  runs:
    - {task: FetchReach-v4, ga_seeds: [0, 1, 2, 3, 4]}
  ga:
    scheme: tpe
    elitism: 0
    population_size: 7
    generations: 3
    rng_stream: 2
    bounds: {q_lr: [0.0, 0.1], pi_lr: [0.0, 0.1]}
random_search: {enabled: false, match: null, runs: [], ga: {}}
compare:
  enabled: true
  tasks: []
  seeds: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
  param_sets: [original]
  stop: false
  per_task: {}
  train: {}
