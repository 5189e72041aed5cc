# The FetchPush GA study's GA against random search (docs/ga.md, "The FetchPush GA study"), from
# the study's own tables alone: first the study's run (config/push_ga.yaml, or from its raw logs
# config/push_ga.yaml config/push_ga_logs.yaml; results/push_ga/PROVENANCE.md), then
#   snakemake --cores 1 --configfile config/push_ga/study.yaml
# writes results/push_ga/study/study.{csv,md,png,pdf} and study_tests.{csv,md}: the GA arm and the
# random-search arm side by side (trainings and env steps spent, bests found, bests held out), and
# random search tested against the GA (exact permutation test over the search runs: 2 vs 2 gives
# 6 splits, so p >= 1/3) and each arm against the original parameters (exact sign-flip test over
# the 5 held-out seeds, p >= 1/16). It trains nothing.
results_dir: results/push_ga/study  # its own: an arm's results_dir would have its tables rebuilt
scale_note: >-
  FetchPush GA study: FetchPush-v4, 4 workers, 50 cycles per epoch; the GA over polyak and gamma
  (population 6 x 3 generations, 1 elite, racing, trainings capped at 30 epochs, training seed 0)
  and random search matched to its 16 trainings per run; bests and the original on held-out seeds
  100-104, to 0.85 or 50 epochs

tau_sweep: {enabled: false}
ga_polyak_gamma: {enabled: false}
ga_all: {enabled: false}
random_search: {enabled: false}
compare: {enabled: false}

study:
  reference: ga
  arms:
    - {label: ga, results_dir: results/push_ga, experiment: polyak_gamma}
    - {label: random, results_dir: results/push_ga, experiment: random}
