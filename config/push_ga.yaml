# The FetchPush GA study (the paper's Figure 2; docs/ga.md, "The FetchPush GA study"): does the
# paper's GA, searching polyak and gamma only (the other four at baselines' values), find
# parameters that reach 0.85 sooner than the original ones on held-out seeds, and does it beat
# random search at the same number of trainings? Run with:
#   snakemake --cores 2 --configfile config/push_ga.yaml
# From the committed raw logs alone (no training), once every run is committed (the study is under
# way: not yet), add the logs overlay: --configfile config/push_ga.yaml config/logs.yaml
#
# Budget (results/push_ga/PROVENANCE.md): 3 GA runs x 16 planned trainings (6 + 5 + 5: one elite
# per bred generation is served by the fitness cache) + 2 random searches x 16 + 5 bests x 5
# held-out seeds. Non-learners cost the 30-epoch cap (the original parameters' slowest seed took 30),
# racing caps bred generations at twice the fewest epochs found so far. At 20 epochs per training
# on average that is about 2,100 epochs (3,650 if every training runs to its cap): 44-77 core-hours
# at 76 s per 4-worker epoch (the Intel Xeon VM, bench/RESULTS.md), 50-436 on this project's 2-core
# AMD EPYC VMs, whose quiet epochs measured 86-430 s from one sitting to the next (PROVENANCE.md).
# Precision fp32 for the whole study (no native bf16 on the VM it started on; later VMs of that kind
# show avx512_bf16, and the study stays fp32; PROVENANCE.md).
#
# The original and Table 1 runs on FetchPush seeds 100-104 are the five-task comparison's
# (config/hard_tasks.yaml): results/push_ga/runs/compare/FetchPush-v4/{original,paper_table1} are
# symbolic links to results/hard's, so that they are trained once, with the same options, and read
# by both studies.

results_dir: results/push_ga
scale_note: >-
  FetchPush GA study: FetchPush-v4, 4 workers, 50 cycles per epoch; the GA over polyak and gamma
  (population 6 x 3 generations, 1 elite, racing factor 2, trainings capped at 30 epochs, training
  seed 0), 3 GA runs; random search matched to 16 trainings per run, 2 runs; each best, the
  original and the paper's Table 1 parameters on held-out seeds 100-104, to 0.85 or 50 epochs
raw_logs_only: false

train:
  epochs: 50
  stop_at: 0.85
  workers: 4
  n_cycles: null
  n_test_rollouts: 10
  n_batches: 40
  batch_size: 256
  rollout_batch_size: 2
  replay_k: 4
  buffer_size: 1000000
  hidden: [256, 256, 256]
  precision: fp32
  threads: 1

ga:
  scheme: generational
  population_size: 6
  generations: 3
  selection_pressure: 1.5
  crossover_swap_prob: 0.5
  mutation_rate: 0.1
  elitism: 1
  pairs: 5
  decoding: paper
  never_reached: zero
  train_seed: 0
  race_factor: 2.0
  bounds: {}
  fixed: {}
  train:
    epochs: 30

tau_sweep:
  enabled: false
  tasks: []
  polyaks: [0.95]
  seeds: [100]
  train: {}

ga_polyak_gamma:
  enabled: true
  runs:
    - {task: FetchPush-v4, ga_seeds: [0, 1, 2]}
  ga: {}

ga_all:
  enabled: false
  runs: []
  ga: {}

random_search:
  enabled: true
  match: polyak_gamma
  runs:
    - {task: FetchPush-v4, ga_seeds: [0, 1]}
  ga: {}

compare:
  enabled: true
  tasks: [FetchPush-v4]
  seeds: [100, 101, 102, 103, 104]
  param_sets: [original, paper_table1]
  stop: true
  per_task: {}
  train: {}

resources:
  # FetchPush with 4 workers peaks at 573 MB at its start (bench/results/peak_rss.csv) and its
  # replay buffer adds about 145 MB over 50 epochs.
  train: {runtime: 180, mem_mb: 1000}
  train_per_task: {}
  ga_step: {runtime: 5, mem_mb: 1000}
