# The FetchReach tournament of tuners (docs/ga.md, "The FetchReach tournament"), arm "paper_ga":
# the paper's GA over all six parameters on one training seed, exactly the GA study's plain arm
# (config/ga_study/plain.yaml: population 6 x 4 generations, 1 elite, 21 trainings per run, cap
# 15 epochs, learning rates in [0, 0.1]), with two more GA seeds (5 runs) and every best, and the
# original parameters, on 10 held-out seeds. The plain arm's GA runs 0-2 and its held-out runs on
# seeds 100-104 are symbolic links into results/ga_study/plain (results/tournament/PROVENANCE.md).
#   snakemake --cores 2 --configfile config/tournament/paper_ga.yaml
results_dir: results/tournament/paper_ga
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
