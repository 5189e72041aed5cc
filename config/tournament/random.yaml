# The FetchReach tournament (docs/ga.md), arm "random": random search matched to the paper's GA
# (random_search.match: all), 21 trainings per run in one generation from a stream of its own
# (rng_stream 1), so it replays none of the GA's generation 0, unlike the GA study's random arm.
# The original parameters' held-out runs are paper_ga's (a symbolic link).
#   snakemake --cores 2 --configfile config/tournament/random.yaml
results_dir: results/tournament/random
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
  # Not run here: the settings random search is matched to.
  enabled: false
  runs: []
  ga:
    bounds: {q_lr: [0.0, 0.1], pi_lr: [0.0, 0.1]}
random_search:
  enabled: true
  match: all
  runs:
    - {task: FetchReach-v4, ga_seeds: [0, 1, 2, 3, 4]}
  ga: {}
compare:
  enabled: true
  tasks: []
  seeds: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
  param_sets: [original]
  stop: false
  per_task: {}
  train: {}
