# Overlay on tiny_config.yaml (tests/test_workflow.py): the polyak/gamma experiment searched by
# Optuna's TPE from a stream of its own, the all-six GA with two training seeds per candidate.
ga_polyak_gamma:
  ga: {scheme: tpe, elitism: 0, rng_stream: 2}
ga_all:
  ga:
    fitness: mean_epochs
    train_seeds: [2, 3]
    bounds:
      q_lr: [0.0, 0.01]
      pi_lr: [0.0, 0.01]
