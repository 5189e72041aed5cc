# The GA study (issue: a GA worth its compute), arm "race": the GA of plain.yaml with racing (race_factor 2),
# with learning rates in [0, 0.1] (docs/ga.md: in the paper's [0, 1] not one of 33 trainings learnt) and a cap where non-learners cost (15 epochs).
# The other arms: plain.yaml (with random search), race.yaml, fine.yaml.
#   snakemake --cores 2 --configfile config/ga_study/race.yaml
# About 12 GA runs of 24 FetchReach trainings of up to 15 epochs in all; docs/ga.md has the study's results; results/ga_study/<arm> its raw logs.
results_dir: results/ga_study/race
scale_note: >-
  GA study: FetchReach-v4, 1 worker, 5 cycles per epoch, GA population 6 x 4 generations over all
  six parameters (learning rates in [0, 0.1], the rest in [0, 1]), trainings capped at 15 epochs,
  3 GA seeds per arm, 5 evaluation seeds
raw_logs_only: false
tau_sweep:
  enabled: false
  tasks: []
  polyaks: [0.95]
  seeds: [100]
  train: {}
ga:
  train:
    epochs: 15
ga_polyak_gamma:
  enabled: false
  runs: []
  ga: {}
ga_all:
  enabled: true
  runs:
    - {task: FetchReach-v4, ga_seeds: [0, 1, 2]}
  ga:
    race_factor: 2.0
    bounds:
      q_lr: [0.0, 0.1]
      pi_lr: [0.0, 0.1]
random_search:
  enabled: false
  runs:
    - {task: FetchReach-v4, ga_seeds: [0, 1, 2]}
  ga:
    bounds:
      q_lr: [0.0, 0.1]
      pi_lr: [0.0, 0.1]
compare:
  enabled: true
  tasks: []
  seeds: [100, 101, 102, 103, 104]
  param_sets: [original]
  stop: false
  per_task: {}
  train: {}
