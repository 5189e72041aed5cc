# The paper's scale (Sehgal et al., IRC 2019): population 30, 30 generations, 4 workers,
# 50 epochs, threshold 0.85, 10 evaluation seeds, the paper's tasks. Weeks of CPU time: run it on
# a cluster, `snakemake --workflow-profile profiles/slurm --configfile config/paper.yaml`
# (docs/workflow.md). The schema's defaults are the paper's (but 1 worker and 1 thread); what is set here is what the paper
# changes from them, and every key config/config.yaml sets, restated because --configfile merges
# into it key by key (`gaher config --show config/paper.yaml` prints the result).

results_dir: results/paper
scale_note: >-
  paper scale: GA population 30 x 30 generations, 4 workers, 50 epochs, threshold 0.85,
  10 evaluation seeds

train:
  epochs: 50
  workers: 4
  n_cycles: null          # baselines: FetchReach 10, the others 50
  threads: 4              # one job = the paper's 4 CPUs

# The paper's GA: racing, the finer fitness and random search (docs/ga.md) stay off here.
ga:
  population_size: 30
  generations: 30
  elitism: 0
  train:
    epochs: 50            # the original code's cap; a never-converged run scores 0

tau_sweep:
  tasks: [FetchPickAndPlace-v4]
  polyaks: [0.05, 0.25, 0.50, 0.75, 0.95]
  seeds: [100, 101, 102]

ga_polyak_gamma:
  runs:
    - {task: FetchPush-v4, ga_seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
    - {task: FetchSlide-v4, ga_seeds: [0, 1]}

ga_all:
  runs:
    - {task: FetchReach-v4, ga_seeds: [0]}
    - {task: FetchPush-v4, ga_seeds: [0]}
    - {task: FetchSlide-v4, ga_seeds: [0]}
    - {task: FetchPickAndPlace-v4, ga_seeds: [0]}
    - {task: DoorOpening-v0, ga_seeds: [0]}
  ga:
    # The paper's range, stated so that it replaces the local config's narrower one.
    bounds:
      q_lr: [0.0, 1.0]
      pi_lr: [0.0, 1.0]

compare:
  seeds: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
  # Named parameter sets beside the GA-found ones: baselines' originals and the paper's Table 1.
  param_sets: [original, paper_table1]

resources:
  train: {runtime: 720, mem_mb: 6000}
  ga_step: {runtime: 10}
