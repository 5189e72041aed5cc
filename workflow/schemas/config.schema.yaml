$schema: "https://json-schema.org/draft/2020-12/schema"
title: gaher workflow config
description: >-
  The config of the Snakemake workflow (config/config.yaml, config/paper.yaml, or any file given
  with --configfile). validate() fills each missing field with its default. The override blocks
  (ga.train, tau_sweep.train, compare.train, ga_polyak_gamma.ga, ga_all.ga, random_search.ga and
  each of those ga blocks' train) default to {}: each field they leave out inherits the value of
  the block they override. The GA options beyond the paper (race_factor, fitness, train_seeds,
  rng_stream, fine_test_cycles, operators) have no default: left out, they are off and stay out of
  the GA's config file, so that a GA run without them reads as before they existed.
type: object
additionalProperties: false

$defs:
  task:
    type: string
    description: a task of gaher.tasks.TASKS (checked in workflow/rules/common.smk)
  seeds:
    type: array
    items: {type: integer, minimum: 0}
    uniqueItems: true
  train_settings:
    description: DDPG+HER options shared by the trainings (gaher.config.TrainConfig fields).
    type: object
    additionalProperties: false
    properties:
      epochs: {type: integer, minimum: 1, description: "epochs per training (the GA's trainings stop earlier, at stop_at)"}
      stop_at: {type: number, minimum: 0, maximum: 1, description: "success threshold: epochs_to_threshold and the GA's stop rule"}
      workers: {type: integer, minimum: 1, description: "baselines MPI workers reproduced in one process (the paper: 4)"}
      n_cycles: {type: [integer, "null"], minimum: 1, description: "cycles per epoch; null = the task's baselines value (FetchReach 10, else 50)"}
      n_test_rollouts: {type: integer, minimum: 1, description: "deterministic test episodes per epoch (per worker)"}
      n_batches: {type: integer, minimum: 1, description: "gradient updates per cycle"}
      batch_size: {type: integer, minimum: 1, description: "transitions per update and worker"}
      rollout_batch_size: {type: integer, minimum: 1, description: "episodes per cycle and worker"}
      replay_k: {type: integer, minimum: 0, description: "HER relabelling ratio (future strategy)"}
      buffer_size: {type: integer, minimum: 1, description: "replay buffer size in transitions"}
      hidden: {type: array, items: {type: integer, minimum: 1}, minItems: 1, description: "hidden layer sizes"}
      precision: {type: string, enum: [fp32, bf16], description: "matrix products of the hidden layers"}
      test_every_cycles: {type: [integer, "null"], minimum: 1, description: "also test every this many cycles (the GA's finer fitness); null = off"}
      threads: {type: integer, minimum: 1, description: "torch threads of one training; also the job's Snakemake threads"}
  ga_settings:
    description: GA fields (docs/ga.md); the GA seed comes from each run's ga_seeds and `searched` from the experiment.
    type: object
    additionalProperties: false
    properties:
      scheme: {type: string, enum: [generational, steady_state, tpe], description: "generational (the paper's Alg. 1), steady_state (the original code) or tpe (Optuna's TPE, elitism 0); random_search uses scheme random itself"}
      race_factor: {type: [number, "null"], minimum: 1, description: "racing (ours, off when left out or null): generation g's trainings capped at min(train.epochs, ceil(race_factor x E)), E the fewest epochs to the threshold so far"}
      fitness: {type: string, enum: [epochs, env_steps, mean_epochs], description: "epochs: the paper's 1 / epochs to the threshold (when left out); env_steps: 1 / env steps to it, from finer tests (needs fine_test_cycles); mean_epochs: 1 / mean epochs over train_seeds, never reached = cap + 1"}
      train_seeds: {type: array, items: {type: integer, minimum: 0}, minItems: 1, uniqueItems: true, description: "k training seeds per candidate (needs fitness mean_epochs; racing across them); must be disjoint from compare.seeds; left out: the one train_seed"}
      rng_stream: {type: integer, minimum: 1, description: "the GA's draws from default_rng([seed, generation, rng_stream]), a stream of its own (docs/ga.md, Random streams); left out: default_rng([seed, generation])"}
      fine_test_cycles: {type: integer, minimum: 1, description: "with fitness env_steps (needed there, refused elsewhere): test every this many cycles"}
      operators: {type: [object, "null"], description: "null or left out: the paper's operators; {selection|crossover|mutation: {name, parameters}}: breed with an operator of gaher.ga.operators.REGISTRY instead of the paper's (generational and steady_state; names and parameters checked by the GA config, docs/ga.md)"}
      population_size: {type: integer, minimum: 2, description: "individuals per generation (steady_state: of generation 0)"}
      generations: {type: integer, minimum: 1, maximum: 999, description: "generations, numbered 0 .. generations-1"}
      selection_pressure: {type: number, minimum: 1, maximum: 2, description: "linear ranking selection pressure s"}
      crossover_swap_prob: {type: number, minimum: 0, maximum: 1, description: "uniform crossover per-bit swap probability"}
      mutation_rate: {type: number, minimum: 0, maximum: 1, description: "flip mutation per-bit probability"}
      elitism: {type: integer, minimum: 0, description: "best individuals copied unchanged to the next generation (generational only)"}
      pairs: {type: integer, minimum: 1, description: "steady_state: parent pairs (2 x pairs children) per generation"}
      decoding: {type: string, enum: [paper, original], description: "genome -> value mapping (docs/ga.md)"}
      never_reached: {type: string, enum: [zero, one_over_max], description: "fitness of a training that never reached stop_at"}
      train_seed: {type: integer, minimum: 0, description: "training seed of every individual; must differ from compare.seeds"}
      bounds: {type: object, description: "decoding range per searched parameter, {param: [lo, hi]}"}
      fixed: {type: object, description: "values of the parameters not searched (default: the original ones)"}
      train: {$ref: "#/$defs/train_override", description: "training options of the GA evaluations; left-out fields inherit"}
  train_override:
    description: Training options for these trainings only; each field left out inherits from the top-level `train`.
    $ref: "#/$defs/train_settings"
  ga_experiment_runs:
    type: array
    description: one entry per task; one GA run per GA seed (the GA's own random seed).
    items:
      type: object
      additionalProperties: false
      required: [task, ga_seeds]
      properties:
        task: {$ref: "#/$defs/task"}
        ga_seeds: {$ref: "#/$defs/seeds", minItems: 1, description: "GA seeds: one GA run each"}

properties:
  results_dir:
    type: string
    minLength: 1
    default: results/local
    description: where every output goes (relative to the working directory); results/local is git-ignored.
  scale_note:
    type: string
    default: "local scale (not the paper's)"
    description: the scale of this config in words, carried into every figure's caption.
  raw_logs_only:
    type: boolean
    default: false
    description: >-
      true: ga.smk and train.smk are not included, so no training job can appear; the analysis
      then reads the raw logs already under results_dir as plain input files.
  train:
    description: Training options shared by every training (GA evaluations, tau sweep, comparison).
    type: object
    default: {}
    allOf: [{$ref: "#/$defs/train_settings"}]
    properties:
      epochs: {default: 50, description: "epochs per training (the paper: 50)"}
      stop_at: {default: 0.85, description: "success threshold (the paper: 0.85)"}
      workers: {default: 1, description: "in-process workers (the paper: 4 MPI workers)"}
      n_cycles: {default: null, description: "cycles per epoch; null = the task's baselines value"}
      n_test_rollouts: {default: 10, description: "test episodes per epoch and worker (baselines: 10)"}
      n_batches: {default: 40, description: "updates per cycle (baselines: 40)"}
      batch_size: {default: 256, description: "batch per update and worker (baselines: 256)"}
      rollout_batch_size: {default: 2, description: "episodes per cycle and worker (baselines: 2)"}
      replay_k: {default: 4, description: "HER relabelling ratio (baselines: 4)"}
      buffer_size: {default: 1000000, description: "replay buffer transitions (baselines: 1e6)"}
      hidden: {default: [256, 256, 256], description: "hidden layers (baselines: 3 x 256)"}
      precision: {default: fp32, description: "fp32 (baselines) or bf16"}
      test_every_cycles: {default: null, description: "finer tests every this many cycles; null = off (the paper)"}
      threads: {default: 1, description: "torch threads = the training job's threads"}
  ga:
    description: GA settings shared by both GA experiments (each may override them in its own `ga` block).
    type: object
    default: {}
    allOf: [{$ref: "#/$defs/ga_settings"}]
    properties:
      scheme: {default: generational, description: "generational, steady_state or tpe"}
      population_size: {default: 30, description: "individuals per generation (the paper: 30)"}
      generations: {default: 30, description: "generations (the paper: 30)"}
      selection_pressure: {default: 1.5, description: "linear ranking s"}
      crossover_swap_prob: {default: 0.5, description: "uniform crossover swap probability"}
      mutation_rate: {default: 0.1, description: "flip mutation rate (the paper: 0.1)"}
      elitism: {default: 0, description: "elites per generation"}
      pairs: {default: 5, description: "steady_state pairs per generation"}
      decoding: {default: paper, description: "paper or original"}
      never_reached: {default: zero, description: "fitness of a never-converged run: zero or one_over_max"}
      train_seed: {default: 0, description: "training seed inside the GA (the original code: 0)"}
      bounds: {default: {}, description: "decoding ranges; {} = [0, 1] for each searched parameter"}
      fixed: {default: {}, description: "values of non-searched parameters; {} = the original ones"}
      train: {default: {}, description: "training options of the GA's evaluations; left-out fields inherit `train`"}
  tau_sweep:
    description: The paper's Fig. 1, trainings over several polyak (tau) values, full epochs (--no-stop).
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: true, description: "run this experiment"}
      tasks: {type: array, items: {$ref: "#/$defs/task"}, uniqueItems: true, default: [FetchPickAndPlace-v4], description: "tasks to sweep (the paper: FetchPickAndPlace)"}
      polyaks: {type: array, items: {type: number, minimum: 0, maximum: 1}, uniqueItems: true, minItems: 1, default: [0.05, 0.25, 0.5, 0.75, 0.95], description: "polyak values, at most two decimals"}
      seeds: {$ref: "#/$defs/seeds", minItems: 1, default: [0, 1, 2], description: "training seeds per polyak"}
      train: {$ref: "#/$defs/train_override", default: {}, description: "training options of the sweep; left-out fields inherit `train`"}
  ga_polyak_gamma:
    description: The paper's Fig. 2-3, the GA searching polyak and gamma only (the others original).
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: true, description: "run this experiment"}
      runs:
        $ref: "#/$defs/ga_experiment_runs"
        default: [{task: FetchPush-v4, ga_seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}, {task: FetchSlide-v4, ga_seeds: [0, 1]}]
        description: "per task, the GA seeds (the paper: 10 runs on FetchPush, 2 on FetchSlide)"
      ga:
        $ref: "#/$defs/ga_settings"
        default: {}
        description: "overrides of the shared `ga` block for this experiment ({} = none)"
  ga_all:
    description: The paper's Fig. 4, the GA searching all six parameters.
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: true, description: "run this experiment"}
      runs:
        $ref: "#/$defs/ga_experiment_runs"
        default:
          - {task: FetchReach-v4, ga_seeds: [0]}
          - {task: FetchPush-v4, ga_seeds: [0]}
          - {task: FetchSlide-v4, ga_seeds: [0]}
          - {task: FetchPickAndPlace-v4, ga_seeds: [0]}
          - {task: DoorOpening-v0, ga_seeds: [0]}
        description: "per task, the GA seeds (the paper: one run per task)"
      ga:
        $ref: "#/$defs/ga_settings"
        default: {}
        description: "overrides of the shared `ga` block for this experiment ({} = none)"
  random_search:
    description: >-
      Beyond the paper, the control a GA must beat: per task and seed, random genomes with the GA's
      decoding, bounds, training seed and cap, the best trained in the comparison. With `match`
      left null: as many genomes of all six parameters as a GA run of the shared `ga` block
      evaluates (population_size x generations), drawn from the GA's own stream. With `match` an
      experiment: that experiment's parameters and settings, as many trainings as one of its GA
      runs plans, in one generation, from a stream of its own (docs/ga.md, "Random streams").
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: false, description: "run this experiment"}
      match:
        type: ["null", string]
        enum: [null, polyak_gamma, all]
        default: null
        description: "the GA experiment this random search is the control of (null: the shared `ga` block, as before)"
      runs:
        $ref: "#/$defs/ga_experiment_runs"
        default: []
        description: "per task, the seeds of the random draws (one random search each)"
      ga:
        $ref: "#/$defs/ga_settings"
        default: {}
        description: "overrides of the shared `ga` block ({} = none); scheme and elitism are set to random and 0"
  compare:
    description: >-
      Per task, named parameter sets (the original parameters, the paper's Table 1) and each GA
      run's best parameters, each trained over the evaluation seeds; full epochs (--no-stop)
      unless `stop` is true.
    type: object
    default: {}
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: true, description: "run this experiment"}
      tasks: {type: array, items: {$ref: "#/$defs/task"}, uniqueItems: true, default: [], description: "tasks to compare; [] = every task of an enabled GA experiment"}
      seeds: {$ref: "#/$defs/seeds", minItems: 1, default: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109], description: "evaluation seeds (the paper: 10); disjoint from the GA's train_seed"}
      param_sets:
        type: array
        items: {type: string}
        minItems: 1
        uniqueItems: true
        default: [original]
        description: >-
          named parameter sets trained beside the GA-found ones (gaher.param_sets.PARAM_SETS):
          original (baselines' values) and paper_table1 (the GA-found column of the paper's Table 1)
      stop: {type: boolean, default: false, description: "end each comparison run at the first epoch whose test success reaches stop_at (saves compute; its curve ends there)"}
      per_task:
        type: object
        default: {}
        description: "task -> {seeds, train}: evaluation seeds and training options of that task's comparison runs; left-out fields inherit the block's"
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            seeds: {$ref: "#/$defs/seeds", minItems: 1, description: "evaluation seeds of this task"}
            train: {$ref: "#/$defs/train_override", description: "training options of this task; left-out fields inherit compare.train"}
      train: {$ref: "#/$defs/train_override", default: {}, description: "training options of the comparison; left-out fields inherit `train`"}
  study:
    description: >-
      A study across results directories, each arm a GA experiment of its own config's run (the GA
      study, the tournament; docs/ga.md): its table and figure (R/study.{csv,md,png,pdf}) from the
      arms' tables alone. Each arm's tables come from its own config's run, before this one.
    type: object
    default: {}
    additionalProperties: false
    properties:
      reference:
        type: ["null", string]
        default: null
        description: "the label of the arm every other is tested against (study_tests; null = the first arm)"
      arms:
        type: array
        default: []
        description: "the arms in the table's and figure's order ([] = no study)"
        items:
          type: object
          required: [label, results_dir, experiment]
          additionalProperties: false
          properties:
            label: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "the arm's name in the table and figure"}
            results_dir: {type: string, minLength: 1, description: "the results_dir of the arm's own config (not the study's own: its rules would rebuild the arm's tables)"}
            experiment: {type: string, enum: [polyak_gamma, all, random], description: "the arm's GA experiment there"}
  resources:
    description: Snakemake resources of each kind of job (runtime in minutes).
    type: object
    default: {}
    additionalProperties: false
    properties:
      train:
        description: one training (a GA evaluation, a sweep or comparison run)
        type: object
        default: {}
        additionalProperties: false
        properties:
          runtime: {type: integer, minimum: 1, default: 720, description: "minutes"}
          mem_mb: {type: integer, minimum: 100, default: 4000, description: "memory in MB"}
      train_per_task:
        description: >-
          a task's own training runtime or memory where it differs from `train` (DoorOpening's
          robosuite envs need several times Fetch's memory; bench/peak_rss.py measures each task)
        type: object
        default: {}
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            runtime: {type: integer, minimum: 1, description: "minutes"}
            mem_mb: {type: integer, minimum: 100, description: "memory in MB"}
      ga_step:
        description: a GA bookkeeping step (config, init, assess, breed, best)
        type: object
        default: {}
        additionalProperties: false
        properties:
          runtime: {type: integer, minimum: 1, default: 10, description: "minutes"}
          mem_mb: {type: integer, minimum: 100, default: 1000, description: "memory in MB"}
  analysis:
    description: >-
      Settings of the analysis rules (aggregate.smk, plots.smk, paper.smk; docs/analysis.md). Changing
      them re-runs only tables, figures and the report, never a training.
    type: object
    default: {}
    additionalProperties: false
    properties:
      bootstrap_resamples: {type: integer, minimum: 1, default: 2000, description: "bootstrap resamples of every mean's interval (curves and the epochs table)"}
      bootstrap_seed: {type: integer, minimum: 0, default: 0, description: "seed of the bootstrap Generators (one independent stream per group, derived from it)"}
      confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.95, description: "coverage of the bootstrap intervals"}
