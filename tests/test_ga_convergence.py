"""The GA against a synthetic fitness: it beats random search, and finds the optimum when its
mutation rate lets it fine-tune.

The synthetic fitness is 1 / (1 + 10 ||x - target||) over the six parameters, with the target at
the paper's Table 1 GA values. "Finds the optimum" means: the best individual of the run lies
within 0.05 of the target in every coordinate. Random search gets the same number of trainings
(distinct evaluations), drawn as random genomes and decoded the same way.

With the paper's settings exactly (mutation 0.1 per bit, i.e. about 6.6 flips per 66-bit child,
no elitism) the GA beats random search but does not fine-tune: over seeds 0-19 its best is
within 0.05 in every coordinate in none, within 0.15 in 14 (docs/ga.md, "Operator study").
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from gaher.ga import load_ga_config
from gaher.ga.encoding import Encoding
from gaher.ga.population import all_params
from gaher.ga.synthetic import run_synthetic, synthetic_distance


def random_search_best(config: dict[str, Any], evaluations: int, seed: int) -> float:
    enc = Encoding.from_config(config)
    genomes = np.random.default_rng([seed, 10**6]).integers(0, 2, size=(evaluations, enc.length), dtype=np.uint8)
    return max(synthetic_distance(all_params(enc, g, config["fixed"]), config) for g in genomes)


def worst_coordinate_error(config: dict[str, Any], best: dict[str, Any]) -> float:
    target = config["synthetic"]["target"]
    return max(abs(best["params"][name] - target[name]) for name in config["searched"])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_paper_settings_beat_random_search(seed):
    config = load_ga_config({"seed": seed})  # pop 30, 30 generations, six parameters, paper operators
    _, best = run_synthetic(config)
    assert best["trainings"] <= 900
    assert best["fitness"] > random_search_best(config, 900, seed)
    assert worst_coordinate_error(config, best) <= 0.25


@pytest.mark.parametrize("seed", [0, 1])
def test_generational_finds_the_optimum_with_a_fine_tuning_mutation_rate(seed):
    config = load_ga_config({"seed": seed, "mutation_rate": 0.01, "elitism": 1})
    files, best = run_synthetic(config)
    assert len(files) == 30 and all(len(f["individuals"]) == 30 for f in files)
    assert worst_coordinate_error(config, best) <= 0.05
    assert best["fitness"] > random_search_best(config, best["trainings"], seed)


def test_steady_state_as_the_original_ran_it_beats_random_search():
    config = load_ga_config({"scheme": "steady_state", "generations": 31})  # 30 + 30 x 10 trainings
    _, best = run_synthetic(config)
    assert best["trainings"] == 330
    assert best["fitness"] > random_search_best(config, 330, 0)
