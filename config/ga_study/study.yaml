# The GA study's table and figure across its arms (docs/ga.md, "The GA study"), from the arms'
# tables alone: first each arm's own run (its config, or from its committed raw logs with
# config/logs.yaml; results/ga_study/PROVENANCE.md), then
#   snakemake --cores 1 --configfile config/ga_study/study.yaml
# writes results/ga_study/study.{csv,md,png,pdf}. It trains nothing and has no run of its own.
results_dir: results/ga_study
scale_note: >-
  FetchReach-v4, GA population 6 x 4 generations, trainings capped at 15 epochs, learning rates in
  [0, 0.1], 3 GA seeds per arm, 5 evaluation seeds

tau_sweep: {enabled: false}
ga_polyak_gamma: {enabled: false}
ga_all: {enabled: false}
random_search: {enabled: false}
compare: {enabled: false}

study:
  arms:
    - {label: plain, results_dir: results/ga_study/plain, experiment: all}
    - {label: race, results_dir: results/ga_study/race, experiment: all}
    - {label: fine, results_dir: results/ga_study/fine, experiment: all}
    - {label: random, results_dir: results/ga_study/plain, experiment: random}
