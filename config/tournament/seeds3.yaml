# The FetchReach tournament (docs/ga.md), arm "seeds3": the GA with the seed-robust fitness, each
# candidate trained on training seeds 0, 1 and 2 (fitness 1 / mean epochs, a never-reached seed at
# 16), racing across seeds; population 4 x 2 generations with 1 elite, so 7 candidates x 3 seeds =
# 21 trainings per run at most, as many as the paper's GA (paper_ga.yaml). The original parameters'
# held-out runs are paper_ga's (a symbolic link).
#   snakemake --cores 2 --configfile config/tournament/seeds3.yaml
results_dir: results/tournament/seeds3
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
    population_size: 4
    generations: 2
    fitness: mean_epochs
    train_seeds: [0, 1, 2]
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
