# The FetchReach tournament's table, figure and tests across its four arms (docs/ga.md, "The
# FetchReach tournament"), from the arms' tables alone: first each arm's own run
# (config/tournament/<arm>.yaml; results/tournament/PROVENANCE.md), then
#   snakemake --cores 1 --configfile config/tournament/study.yaml
# writes results/tournament/study.{csv,md,png,pdf} and study_tests.{csv,md}: each arm against the
# paper's GA (exact permutation test over the 5 search runs per arm) and against the original
# parameters (exact sign-flip test over the 10 held-out seeds). It trains nothing.
results_dir: results/tournament
scale_note: >-
  FetchReach tournament: FetchReach-v4, 1 worker, 5 cycles per epoch, the six parameters (learning
  rates in [0, 0.1]), trainings capped at 15 epochs, 21 trainings per search run, 5 runs per arm,
  bests and the original on held-out seeds 100-109 (8 epochs)

tau_sweep: {enabled: false}
ga_polyak_gamma: {enabled: false}
ga_all: {enabled: false}
random_search: {enabled: false}
compare: {enabled: false}

study:
  reference: paper_ga
  arms:
    - {label: paper_ga, results_dir: results/tournament/paper_ga, experiment: all}
    - {label: seeds3, results_dir: results/tournament/seeds3, experiment: all}
    - {label: random, results_dir: results/tournament/random, experiment: random}
    - {label: tpe, results_dir: results/tournament/tpe, experiment: all}
