# Local default: `snakemake --cores 2` runs every experiment of the paper at a scale that fits
# 2 CPU cores and about 30 minutes, on FetchReach-v4 (the one task that learns in minutes on a
# CPU). The paper's scale is config/paper.yaml; every block is explained in config/README.md.
# Only what the local scale changes is set here: every other field takes its default from
# workflow/schemas/config.schema.yaml, which documents each one (`gaher config --show
# config/config.yaml` prints the whole merged config). Keep each key that is set here also set
# in paper.yaml: --configfile merges key by key.

scale_note: >-
  local scale: FetchReach-v4 only, 1 worker, 5 cycles per epoch (half of baselines' FetchReach
  epoch), GA population 6 x 4 generations (training capped at 5 epochs; learning rates searched
  in [0, 0.01]), 5 evaluation seeds; not the paper's scale

# Every training (GA evaluations, sweep, comparison) unless a block below overrides a field.
train:
  epochs: 8
  n_cycles: 5

# Shared by both GA experiments. This default runs the paper's GA (none of the options of ours
# in docs/ga.md, "Beyond the paper"), so that its figures are the paper's procedure at a small
# scale and its committed results/reference stays reproducible.
ga:
  population_size: 6
  generations: 4
  # One elite keeps the best so far; it is served by the fitness cache (no training).
  elitism: 1
  train:
    # The fitness only needs the first epoch at stop_at; a never-converging individual costs
    # at most this many epochs (fitness resolution 1/1 .. 1/5).
    epochs: 5

# Fig. 1: polyak sweep (the paper: FetchPickAndPlace).
tau_sweep:
  tasks: [FetchReach-v4]
  polyaks: [0.05, 0.50, 0.95]
  seeds: [100, 101]

# Fig. 2-3: GA over polyak and gamma (the paper: 10 runs on FetchPush, 2 on FetchSlide).
ga_polyak_gamma:
  runs:
    - {task: FetchReach-v4, ga_seeds: [0, 1]}

# Fig. 4: GA over all six parameters (the paper: once per task).
ga_all:
  runs:
    - {task: FetchReach-v4, ga_seeds: [0]}
  ga:
    # Learning rates searched in [0, 0.01], not the paper's [0, 1]: in [0, 1] almost no candidate learns
    # (docs/ga.md, "First, at the paper's learning rates: no arm can learn").
    bounds:
      q_lr: [0.0, 0.01]
      pi_lr: [0.0, 0.01]

# Random search (beyond the paper) stays off, its default: config/ga_study/ compares it with the
# paper's GA.

# Fig. 2-4: original vs each GA run's best, on seeds the GA never trained on, and the named
# parameter sets beside them: baselines' originals and the paper's Table 1.
compare:
  seeds: [100, 101, 102, 103, 104]
  param_sets: [original, paper_table1]

resources:
  train: {runtime: 30, mem_mb: 2000}
  ga_step: {runtime: 5}
