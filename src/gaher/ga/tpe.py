"""The ``tpe`` scheme: Optuna's TPE sampler asked for a whole generation through ask-and-tell.

Nothing is stored between steps: each breed rebuilds an in-memory study from the fitness cache of
the assessed file (every candidate trained so far, in the order it was trained), seeds a fresh
sampler from the generation's own stream, and asks ``population_size`` candidates before any is
told, so the generation trains in parallel and a rerun asks the same candidates. The grid is the
GA's: each searched parameter in its bounds, in steps of 0.001.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import optuna

from gaher.ga.encoding import Encoding

SEED_RANGE = 2**32
"""Optuna's TPESampler takes its seed as an integer below 2**32 (numpy's RandomState)."""


def _distributions(encoding: Encoding) -> dict[str, optuna.distributions.FloatDistribution]:
    return {name: optuna.distributions.FloatDistribution(lo / 1000, hi / 1000, step=0.001)
            for name, (lo, hi) in zip(encoding.searched, encoding.bounds_milli, strict=True)}


def tpe_genomes(config: dict[str, Any], encoding: Encoding, trained: list[tuple[dict[str, float], float]],
                rng: np.random.Generator) -> list[np.ndarray]:
    """``population_size`` genomes TPE proposes after the ``trained`` candidates (searched values,
    fitness), in the order they trained. The sampler's first ``population_size`` trials are
    generation 0's, so from generation 1 on every ask is TPE's."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    distributions = _distributions(encoding)
    sampler = optuna.samplers.TPESampler(seed=int(rng.integers(SEED_RANGE)),
                                         n_startup_trials=config["population_size"])
    study = optuna.create_study(direction="maximize", sampler=sampler)
    for params, fitness in trained:
        study.add_trial(optuna.trial.create_trial(params=params, distributions=distributions, value=float(fitness)))
    genomes = []
    for _ in range(config["population_size"]):
        trial = study.ask(distributions)
        genomes.append(encoding.encode({name: round(trial.params[name], 3) for name in encoding.searched}))
    return genomes
