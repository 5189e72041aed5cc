# Regenerate the FetchPush GA study's figures and tables from the raw logs committed so far in
# results/push_ga (results/push_ga/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/push_ga.yaml config/push_ga_logs.yaml
# The study is under way: this names exactly the runs committed so far, GA runs 0 and 1 (complete:
# three generations and a best each) and their bests on the five held-out seeds 100-104, with the
# original and Table 1 parameters on the same seeds. Extend it as runs land; once every run is
# committed, config/logs.yaml replaces it.
raw_logs_only: true
scale_note: >-
  FetchPush GA study, the runs committed so far: FetchPush-v4, 4 workers, 50 cycles per epoch; GA
  runs 0 and 1 over polyak and gamma (population 6 x 3 generations, 1 elite, racing, trainings
  capped at 30 epochs, training seed 0); their bests, the original and the paper's Table 1
  parameters on held-out seeds 100-104, to 0.85 or 50 epochs
ga_polyak_gamma:
  runs:
    - {task: FetchPush-v4, ga_seeds: [0, 1]}
random_search:
  enabled: false
compare:
  seeds: [100, 101, 102, 103, 104]
