"""GA config: defaults, file formats, and errors that name the field and its allowed range."""

from __future__ import annotations

import json

import pytest

from gaher.config import ORIGINAL_PARAMS, SEARCHED_PARAMS
from gaher.ga import GAConfigError, load_ga_config


def test_defaults_are_the_papers_ga():
    cfg = load_ga_config({})
    assert cfg["scheme"] == "generational" and cfg["decoding"] == "paper"
    assert (cfg["population_size"], cfg["generations"]) == (30, 30)
    assert cfg["searched"] == list(SEARCHED_PARAMS)
    assert cfg["bounds"] == {name: [0.0, 1.0] for name in SEARCHED_PARAMS}
    assert cfg["fixed"] == {}
    assert (cfg["selection_pressure"], cfg["crossover_swap_prob"], cfg["mutation_rate"]) == (1.5, 0.5, 0.1)
    assert (cfg["elitism"], cfg["pairs"], cfg["never_reached"]) == (0, 5, "zero")
    assert (cfg["seed"], cfg["train_seed"], cfg["train"]) == (0, 0, {})
    assert load_ga_config(cfg) == cfg  # idempotent: steps re-validate the embedded config


def test_subset_fills_fixed_values_and_bounds(tmp_path):
    path = tmp_path / "ga.yaml"
    path.write_text("searched: [gamma, polyak]\nbounds:\n  gamma: [0.5, 1]\n"
                    "fixed:\n  noise_eps: 0.3\ntrain:\n  task: FetchPush-v4\n  epochs: 5\n")
    cfg = load_ga_config(path)
    assert cfg["searched"] == ["polyak", "gamma"]
    assert cfg["bounds"] == {"polyak": [0.0, 1.0], "gamma": [0.5, 1.0]}
    assert cfg["fixed"] == {"q_lr": 0.001, "pi_lr": 0.001, "random_eps": 0.3, "noise_eps": 0.3}
    assert cfg["train"] == {"task": "FetchPush-v4", "epochs": 5}
    json_path = tmp_path / "ga.json"
    json_path.write_text(json.dumps({"searched": ["polyak"]}))
    assert load_ga_config(json_path)["fixed"] == {k: v for k, v in ORIGINAL_PARAMS.items() if k != "polyak"}


@pytest.mark.parametrize(("override", "message"), [
    ({"population_size": 1}, "population_size = 1 must be an integer >= 2"),
    ({"population_size": 2.5}, "population_size"),
    ({"generations": 0}, "generations = 0 must be an integer in [1, 1000)"),
    ({"searched": []}, "searched = [] must be a non-empty list"),
    ({"searched": ["tau"]}, "searched: unknown parameter(s) ['tau']"),
    ({"searched": ["gamma", "gamma"]}, "lists a parameter twice"),
    ({"bounds": {"gamma": [0.5, 0.5]}}, "bounds.gamma = [0.5, 0.5] must satisfy 0 <= lo < hi <= 1"),
    ({"bounds": {"gamma": [-0.1, 0.5]}}, "bounds.gamma"),
    ({"bounds": {"gamma": [0.1, 0.5005]}}, "at most three decimals"),
    ({"searched": ["polyak"], "bounds": {"gamma": [0, 1]}}, "bounds: gamma not searched"),
    ({"searched": ["polyak"], "fixed": {"polyak": 0.5}}, "fixed: polyak is searched"),
    ({"searched": ["polyak"], "fixed": {"gamma": 1.5}}, "fixed.gamma = 1.5 must be a number in [0, 1]"),
    ({"mutation_rate": 1.2}, "mutation_rate = 1.2 must be a number in [0, 1]"),
    ({"crossover_swap_prob": -0.1}, "crossover_swap_prob"),
    ({"selection_pressure": 2.5}, "selection_pressure = 2.5 must be a number in [1, 2]"),
    ({"elitism": 30}, "elitism = 30 must be an integer in [0, 30)"),
    ({"elitism": 1, "scheme": "steady_state"}, "elitism applies to the generational scheme only"),
    ({"scheme": "islands"}, "scheme = 'islands' must be one of: generational, steady_state"),
    ({"decoding": "gray"}, "decoding = 'gray' must be one of: paper, original"),
    ({"never_reached": "max"}, "never_reached = 'max' must be one of: zero, one_over_max"),
    ({"seed": -1}, "seed = -1 must be an integer >= 0"),
    ({"pairs": 0}, "pairs = 0 must be an integer >= 1"),
    ({"train": {"gamma": 0.9}}, "train: gamma may not be set here"),
    ({"populaton_size": 10}, "unknown GA config field(s): populaton_size"),
    ({"operators": {"selection": {"name": "roulette"}}},
     "operators.selection.name = 'roulette' must be one of: linear_ranking, tournament"),
    ({"operators": {"selection": "tournament"}}, "operators.selection = 'tournament' must be a mapping"),
    ({"operators": {"breeding": {"name": "flip"}}}, "operators = {'breeding'"),
    ({"operators": {"selection": {"name": "tournament", "size": 0}}},
     "operators.selection.size = 0 must be an integer >= 1"),
    ({"operators": {"selection": {"name": "tournament", "size": 2.5}}}, "operators.selection.size = 2.5"),
    ({"operators": {"selection": {"name": "tournament", "pressure": 1.2}}},
     "operators.selection: tournament has no parameter pressure; it takes: size"),
    ({"operators": {"mutation": {"name": "flip", "rate": 1.5}}},
     "operators.mutation.rate = 1.5 must be a number in [0, 1]"),
    ({"operators": {"selection": {"name": "tournament"}}, "selection_pressure": 1.8},
     "selection_pressure sets the paper's linear_ranking selection; with operators.selection"),
    ({"operators": {"selection": {"name": "tournament"}}, "scheme": "random"},
     "operators apply to the generational and steady_state schemes, not random"),
])
def test_invalid_fields_are_named(override, message):
    with pytest.raises(GAConfigError) as err:
        load_ga_config(override)
    assert message in str(err.value)


def test_file_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("generations: 0\n")
    with pytest.raises(GAConfigError, match=r"bad\.yaml: generations = 0"):
        load_ga_config(bad)
    with pytest.raises(GAConfigError, match="cannot read GA config"):
        load_ga_config(tmp_path / "missing.yaml")
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    with pytest.raises(GAConfigError, match="not valid JSON"):
        load_ga_config(broken)


def test_operators_left_out_stay_out_and_given_ones_get_their_defaults():
    from gaher.ga.config import operator_choice

    plain = load_ga_config({})
    assert "operators" not in plain  # the GA files of runs without the option stay byte-identical
    assert operator_choice(plain, "selection") == ("linear_ranking", {"pressure": 1.5})
    tournament = load_ga_config({"operators": {"selection": {"name": "tournament"}}, "mutation_rate": 0.1})
    assert tournament["operators"] == {"selection": {"name": "tournament", "size": 3}}
    assert operator_choice(tournament, "selection") == ("tournament", {"size": 3})
    assert operator_choice(tournament, "mutation") == ("flip", {"rate": 0.1})
    assert load_ga_config(tournament) == tournament  # idempotent
