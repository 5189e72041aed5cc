"""A whole GA run in one process against a cheap synthetic fitness, for tests and operator studies.

It goes through the same steps as the workflow (initial population, assess, breed, best), with a
function of the decoded parameters in place of training, so what it shows about the operators
holds for the real pipeline.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gaher import layout
from gaher.atomic import write_json_atomic
from gaher.ga.config import validate_ga_config
from gaher.ga.population import Outcome, assess, best_individual, breed, initial_population


def synthetic_distance(params: dict[str, float], config: dict[str, Any]) -> float:
    """1 / (1 + scale * ||x - target||) over the searched parameters: one smooth peak, at target."""
    target = config["synthetic"]["target"]
    distance = math.sqrt(sum((params[name] - target[name]) ** 2 for name in config["searched"]))
    return 1.0 / (1.0 + config["synthetic"]["scale"] * distance)


SYNTHETIC_FITNESS: dict[str, Callable[[dict[str, float], dict[str, Any]], float]] = {
    "synthetic-distance": synthetic_distance,
}
"""Synthetic fitness functions by name."""


def synthetic_outcome(individual: dict[str, Any], config: dict[str, Any], name: str) -> Outcome:
    """An outcome without training: status 'synthetic', no epochs, no run."""
    return {
        "status": "synthetic",
        "fitness": SYNTHETIC_FITNESS[name](individual["params"], config),
        "epochs_to_threshold": None,
        "env_steps_to_threshold": None,
        "run": None,
    }


def run_synthetic(
    config: dict[str, Any], fitness: str = "synthetic-distance",
    out_dir: str | os.PathLike[str] | None = None,
) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Run every generation; return the assessed generations and the best individual.

    With ``out_dir``, also write genNNN.json, genNNN.assessed.json and best.json there, exactly
    as the workflow would.
    """
    if fitness not in SYNTHETIC_FITNESS:
        choices = ", ".join(SYNTHETIC_FITNESS)
        raise ValueError(f"unknown synthetic fitness {fitness!r}; choose one of: {choices}")
    cfg = validate_ga_config(config)
    out = Path(out_dir) if out_dir is not None else None
    population = initial_population(cfg)
    assessed_files = []
    for generation in range(cfg["generations"]):
        outcomes = [synthetic_outcome(ind, cfg, fitness) if ind["evaluation"] == "train" else None
                    for ind in population["individuals"]]
        assessed = assess(population, outcomes)
        assessed_files.append(assessed)
        if out is not None:
            write_json_atomic(out / layout.ga_population_file(generation), population)
            write_json_atomic(out / layout.ga_assessed_file(generation), assessed)
        if generation + 1 < cfg["generations"]:
            population = breed(assessed)
    best = best_individual(assessed_files)
    if out is not None:
        write_json_atomic(out / layout.GA_BEST_FILE, best)
    return assessed_files, best
