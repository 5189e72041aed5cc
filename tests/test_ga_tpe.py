"""The tpe scheme: Optuna's TPE asked for each generation, rebuilt from the files alone."""

from __future__ import annotations

import math

import pytest

from gaher.atomic import dumps_json
from gaher.ga import GAConfigError, load_ga_config
from gaher.ga.cli import main
from gaher.ga.population import breed, initial_population
from gaher.ga.synthetic import run_synthetic

CONFIG = {"scheme": "tpe", "population_size": 6, "generations": 4, "searched": ["polyak", "gamma"],
          "bounds": {"polyak": [0.0, 0.5], "gamma": [0.5, 1.0]}, "seed": 3, "rng_stream": 2}


def distance(params: dict[str, float]) -> float:
    """To the synthetic fitness's peak, the paper's Table 1 values (polyak 0.184, gamma 0.88)."""
    return math.hypot(params["polyak"] - 0.184, params["gamma"] - 0.88)


def test_a_rerun_writes_byte_identical_files(tmp_path, capsys):
    for name in ("a", "b"):
        assert main(["run", "--config", str(_config_file(tmp_path)), "--out", str(tmp_path / name)]) == 0
    first = {p.name: p.read_bytes() for p in sorted((tmp_path / "a").glob("*.json"))}
    second = {p.name: p.read_bytes() for p in sorted((tmp_path / "b").glob("*.json"))}
    assert len(first) == 9 and first == second


def _config_file(tmp_path):
    path = tmp_path / "tpe.json"
    path.write_text(dumps_json(CONFIG))
    return path


def test_each_generation_is_rebuilt_from_its_assessed_file_alone():
    assessed, _ = run_synthetic(CONFIG)
    for generation in range(3):
        # breed sees only the file (the cache holds every candidate so far): twice, the same candidates
        again = breed(assessed[generation])
        assert dumps_json(again) == dumps_json(breed(assessed[generation]))
        assert [ind["origin"] for ind in again["individuals"]] == ["tpe"] * 6
        assert again["generation"] == generation + 1


def test_candidates_lie_on_the_three_decimal_grid_within_the_bounds():
    assessed, _ = run_synthetic(CONFIG)
    for ind in (ind for f in assessed for ind in f["individuals"]):
        for name, (lo, hi) in CONFIG["bounds"].items():
            value = ind["params"][name]
            assert lo <= value <= hi and round(value, 3) == value


def test_tpe_moves_towards_the_peak_that_random_generation_zero_missed():
    assessed, best = run_synthetic(CONFIG)
    first = min(distance(ind["params"]) for ind in assessed[0]["individuals"])
    assert distance(best["params"]) < first / 2 and best["generation"] > 0


def test_generation_zero_comes_from_the_stream_of_the_config():
    own = initial_population(CONFIG)
    ga = initial_population({**CONFIG, "scheme": "generational", "rng_stream": None})
    assert [i["bits"] for i in own["individuals"]] != [i["bits"] for i in ga["individuals"]]
    assert [i["bits"] for i in own["individuals"]] == [
        i["bits"] for i in initial_population({**CONFIG, "scheme": "random"})["individuals"]]


def test_tpe_takes_no_elites():
    with pytest.raises(GAConfigError, match="elitism applies to the generational scheme only, not tpe"):
        load_ga_config({**CONFIG, "elitism": 1})
