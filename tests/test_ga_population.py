"""Generations as data: the fitness cache, elitism, steady-state replacement, determinism, best."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest

from gaher.atomic import dumps_json
from gaher.config import ORIGINAL_PARAMS
from gaher.ga import evaluations_in_generation, planned_trainings
from gaher.ga.population import (
    GAError,
    assess,
    best_individual,
    breed,
    cache_key,
    check_file,
    generation_rng,
    initial_population,
)


def outcome(fitness: float) -> dict[str, Any]:
    return {"status": "ok", "fitness": fitness, "epochs_to_threshold": None,
            "env_steps_to_threshold": None, "run": f"runs/f{fitness}"}


def assess_with(population: dict[str, Any], fitness: list[float]) -> dict[str, Any]:
    """Assess, giving fitness[i] to individual i when it trains."""
    return assess(population, [outcome(f) if ind["evaluation"] == "train" else None
                               for ind, f in zip(population["individuals"], fitness, strict=True)])


def test_initial_population_records_every_individual():
    pop = initial_population({"population_size": 3, "searched": ["gamma", "polyak"], "seed": 5})
    assert pop["kind"] == "population" and pop["generation"] == 0 and pop["members"] is None
    assert pop["config"]["searched"] == ["polyak", "gamma"]  # the paper's order
    first = pop["individuals"][0]
    assert first["id"] == "g000-i00" and first["origin"] == "random" and first["parents"] == []
    assert first["evaluation"] == "train" and first["fitness"] is None
    assert len(first["bits"].replace(" ", "")) == 22
    params = first["params"]
    assert list(params) == ["polyak", "gamma", "q_lr", "pi_lr", "random_eps", "noise_eps"]
    assert {k: params[k] for k in ("q_lr", "pi_lr", "random_eps", "noise_eps")} == {
        k: ORIGINAL_PARAMS[k] for k in ("q_lr", "pi_lr", "random_eps", "noise_eps")}
    assert first["key"] == cache_key(params, ["polyak", "gamma"], 0)
    assert first["key"] == f"polyak={params['polyak']:.3f},gamma={params['gamma']:.3f}|seed=0"


def test_the_seed_and_generation_fix_every_draw():
    cfg = {"population_size": 6, "generations": 3}
    assert dumps_json(initial_population(cfg)) == dumps_json(initial_population(cfg))
    assert initial_population(cfg) != initial_population({**cfg, "seed": 1})
    assessed = assess_with(initial_population(cfg), [0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert dumps_json(breed(assessed)) == dumps_json(breed(assessed))
    other = assess_with(initial_population({**cfg, "seed": 1}), [0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert breed(assessed)["individuals"][0]["bits"] != breed(other)["individuals"][0]["bits"]


def test_fitness_cache_within_and_across_generations():
    # Bounds [0, 0.002] leave three values, so duplicates are certain.
    cfg = {"population_size": 8, "generations": 2, "searched": ["polyak"], "bounds": {"polyak": [0, 0.002]}}
    gen0 = initial_population(cfg)
    first: dict[str, str] = {}
    for ind in gen0["individuals"]:
        if ind["key"] in first:
            assert (ind["evaluation"], ind["cached_from"]) == ("cache", first[ind["key"]])
        else:
            assert (ind["evaluation"], ind["cached_from"]) == ("train", None)
            first[ind["key"]] = ind["id"]
    assert len(first) < 8
    assessed = assess_with(gen0, [ind["params"]["polyak"] for ind in gen0["individuals"]])
    for ind in assessed["individuals"]:
        assert ind["fitness"] == ind["params"]["polyak"]
        assert ind["fitness_from"] == first[ind["key"]]
    assert sorted(assessed["cache"]) == sorted(first)
    assert {k: v["individual"] for k, v in assessed["cache"].items()} == first
    assert assessed["summary"]["trained"] == len(first)

    gen1 = breed(assessed)
    seen = dict(first)
    for ind in gen1["individuals"]:
        if ind["key"] in seen:
            assert (ind["evaluation"], ind["cached_from"]) == ("cache", seen[ind["key"]])
        else:
            assert ind["evaluation"] == "train"
            seen[ind["key"]] = ind["id"]


def test_generational_elites_are_carried_over_and_cost_no_training():
    cfg = {"population_size": 6, "generations": 2, "elitism": 2, "seed": 3}
    gen0 = initial_population(cfg)
    gen1 = breed(assess_with(gen0, [0.1, 0.6, 0.3, 0.6, 0.0, 0.2]))
    inds = gen1["individuals"]
    assert [i["id"] for i in inds] == [f"g001-i0{k}" for k in range(6)]
    for ind, source in zip(inds[:2], ("g000-i01", "g000-i03"), strict=True):  # tie: lower index first
        assert ind["origin"] == "elite" and ind["parents"] == [source]
        assert ind["bits"] == gen0["individuals"][int(source[-2:])]["bits"]
        assert (ind["evaluation"], ind["cached_from"]) == ("cache", source)
    for ind in inds[2:]:
        assert ind["origin"] == "crossover+mutation" and len(ind["parents"]) == 2
        assert all(p.startswith("g000-") for p in ind["parents"])
    assert gen1["members"] is None


def test_generational_odd_population_drops_the_last_child():
    cfg = {"population_size": 5, "generations": 2}
    gen1 = breed(assess_with(initial_population(cfg), [0.1, 0.2, 0.3, 0.4, 0.5]))
    assert len(gen1["individuals"]) == 5


def test_steady_state_child_replaces_the_current_worst_only_if_strictly_fitter():
    cfg = {"scheme": "steady_state", "population_size": 4, "pairs": 2, "generations": 3,
           "searched": ["polyak", "gamma"], "seed": 0}
    assessed0 = assess_with(initial_population(cfg), [0.5, 0.2, 0.2, 0.9])
    assert [m["fitness"] for m in assessed0["population"]] == [0.5, 0.2, 0.2, 0.9]
    gen1 = breed(assessed0)
    assert len(gen1["individuals"]) == 4 and gen1["members"] == assessed0["population"]
    assert all(ind["evaluation"] == "train" for ind in gen1["individuals"])
    assessed1 = assess_with(gen1, [0.2, 0.3, 0.25, 0.1])
    # 0.2 ties the worst (slot 1): kept out; 0.3 replaces slot 1; 0.25 replaces slot 2 (0.2);
    # 0.1 loses to the worst (0.25).
    assert [ind["replaced"] for ind in assessed1["individuals"]] == [None, "g000-i01", "g000-i02", None]
    assert [m["id"] for m in assessed1["population"]] == ["g000-i00", "g001-i01", "g001-i02", "g000-i03"]
    assert [m["fitness"] for m in assessed1["population"]] == [0.5, 0.3, 0.25, 0.9]
    gen2 = breed(assessed1)
    assert gen2["members"] == assessed1["population"]
    assert all(set(i["parents"]) <= {m["id"] for m in assessed1["population"]} for i in gen2["individuals"])


def test_best_individual_prefers_earliest_generation_then_index():
    cfg = {"population_size": 2, "generations": 2, "searched": ["polyak"]}
    a0 = assess_with(initial_population(cfg), [0.5, 0.9])
    a1 = assess_with(breed(a0), [0.9, 0.9])
    best = best_individual([a1, a0])
    assert (best["id"], best["fitness"], best["generation"]) == ("g000-i01", 0.9, 0)
    assert best["params"] == a0["individuals"][1]["params"] and best["run"] == "runs/f0.9"
    with pytest.raises(GAError, match="twice"):
        best_individual([a0, a0])


def test_steps_refuse_the_wrong_input():
    cfg = {"population_size": 2, "generations": 1}
    pop = initial_population(cfg)
    with pytest.raises(GAError, match="has kind 'population'; this step needs kind 'assessed'"):
        breed(pop)
    assessed = assess_with(pop, [0.1, 0.2])
    with pytest.raises(GAError, match="last of 1"):
        breed(assessed)
    with pytest.raises(GAError, match="2 individuals"):
        assess(pop, [outcome(0.1)])
    with pytest.raises(GAError, match="not a GA file"):
        check_file({"individuals": []}, "population", "x.json")


def test_evaluations_in_generation():
    assert evaluations_in_generation({}, 0) == 30
    assert evaluations_in_generation({}, 29) == 30
    steady = {"scheme": "steady_state", "generations": 31}
    assert evaluations_in_generation(steady, 0) == 30
    assert evaluations_in_generation(steady, 30) == 10
    assert evaluations_in_generation({**steady, "pairs": 3}, 1) == 6
    with pytest.raises(ValueError, match=r"generation = 30 must be an integer in \[0, 30\)"):
        evaluations_in_generation({}, 30)


def test_a_hand_edited_generation_file_is_refused():
    pop = initial_population({"population_size": 3, "searched": ["gamma", "polyak"], "seed": 5})
    assert check_file(pop, "population", "gen000.json") is pop
    edited = copy.deepcopy(pop)
    edited["individuals"][1]["params"]["gamma"] = 0.5  # new params, bits and cache key left alone
    with pytest.raises(GAError, match=r"gen000.json: individual g000-i01: params .* bits decode to"):
        check_file(edited, "population", "gen000.json")
    rekeyed = copy.deepcopy(pop)
    rekeyed["individuals"][2]["key"] = "polyak=0.500,gamma=0.500|seed=0"
    with pytest.raises(GAError, match="individual g000-i02: cache key"):
        check_file(rekeyed, "population", "gen000.json")


def _polyak_gamma(**changes: Any) -> dict[str, Any]:
    return {"population_size": 6, "searched": ["polyak", "gamma"], "seed": 3, **changes}


def test_a_stream_of_its_own_shares_no_draw_with_the_ga_of_the_same_seed():
    config = _polyak_gamma()
    own = {**config, "rng_stream": 1}
    ga_bits = [ind["bits"] for ind in initial_population(config)["individuals"]]
    own_bits = [ind["bits"] for ind in initial_population(own)["individuals"]]
    assert not set(ga_bits) & set(own_bits)
    assert own_bits == [ind["bits"] for ind in initial_population(own)["individuals"]]  # still seeded
    assert generation_rng(config, 0).integers(2**62) == np.random.default_rng([config["seed"], 0]).integers(2**62)


@pytest.mark.parametrize(("changes", "trainings"), [
    ({"scheme": "generational", "population_size": 6, "generations": 3, "elitism": 1}, 16),
    ({"scheme": "generational", "population_size": 6, "generations": 4, "elitism": 0}, 24),
    ({"scheme": "steady_state", "population_size": 6, "generations": 4, "elitism": 0, "pairs": 5}, 36),
    ({"scheme": "random", "population_size": 16, "generations": 1, "elitism": 0}, 16),
])
def test_planned_trainings_leave_out_the_elites_the_cache_serves(changes, trainings):
    assert planned_trainings(_polyak_gamma(**changes)) == trainings


def test_the_config_alone_chooses_the_selection_operator():
    """operators.selection: tournament changes who breeds and nothing else: the same generation 0,
    children still from one seeded stream (same file twice), parents drawn by the tournament."""
    cfg = {"population_size": 8, "generations": 2, "seed": 2}
    fitness = [0.1, 0.9, 0.2, 0.3, 0.0, 0.4, 0.5, 0.6]
    paper = assess_with(initial_population(cfg), fitness)
    tourney_cfg = {**cfg, "operators": {"selection": {"name": "tournament", "size": 8}}}
    tourney = assess_with(initial_population(tourney_cfg), fitness)
    assert [i["bits"] for i in tourney["individuals"]] == [i["bits"] for i in paper["individuals"]]
    assert dumps_json(breed(tourney)) == dumps_json(breed(tourney))
    # Eight aspirants of eight, with replacement: the best (g000-i01) wins most tournaments.
    parents = [p for ind in breed(tourney)["individuals"] for p in ind["parents"]]
    assert parents.count("g000-i01") > len(parents) / 2 > [p for ind in breed(paper)["individuals"]
                                                           for p in ind["parents"]].count("g000-i01")
