"""Beyond the paper's GA: racing, the finer fitness, and random search as the control."""

from __future__ import annotations

import pytest

from gaher.ga import evaluations_in_generation
from gaher.ga.config import GAConfigError, training_settings, validate_ga_config
from gaher.ga.fitness import fitness_of_run
from gaher.ga.population import GAError, assess, breed, initial_population

RACE = {"population_size": 4, "generations": 3, "searched": ["polyak", "gamma"], "seed": 3, "race_factor": 2.0,
        "train": {"task": "FetchReach-v4", "epochs": 15}}


def _outcome(epochs: int | None) -> dict:
    return {"status": "ok", "fitness": 0.0 if epochs is None else 1.0 / epochs, "epochs_to_threshold": epochs,
            "env_steps_to_threshold": None if epochs is None else 500 * epochs, "run": "r"}


def test_the_race_cap_of_a_generation_follows_from_the_fewest_epochs_so_far():
    gen0 = initial_population(RACE)
    assert gen0["epoch_cap"] == 15  # nothing reached yet: the cap
    gen1 = breed(assess(gen0, [_outcome(e) for e in (None, 4, 7, None)]))
    assert gen1["epoch_cap"] == 8  # min(15, ceil(2.0 x 4))
    assert training_settings(validate_ga_config(RACE), gen1, gen1["individuals"][0]["params"])["epochs"] == 8
    slower = breed(assess(initial_population({**RACE, "race_factor": 1.5}), [_outcome(e) for e in (None, 9, 3, 5)]))
    assert slower["epoch_cap"] == 5  # min(15, ceil(1.5 x 3)) = ceil(4.5)
    never = breed(assess(initial_population(RACE), [_outcome(None)] * 4))
    assert never["epoch_cap"] == 15


def test_without_racing_the_files_carry_no_cap():
    plain = {k: v for k, v in RACE.items() if k != "race_factor"}
    gen0 = initial_population(plain)
    assert "epoch_cap" not in gen0 and "race_factor" not in gen0["config"]
    assert training_settings(gen0["config"], gen0, gen0["individuals"][0]["params"])["epochs"] == 15


def test_a_run_stopped_by_the_race_scores_as_never_reached():
    stopped = {"status": "ok", "epochs_to_threshold": None, "config": {"epochs": 8}}
    assert fitness_of_run(stopped, "zero", "run r") == 0.0
    # one_over_max counts the GA's cap (15), not the race's (8): stopped early is no better than never.
    assert fitness_of_run(stopped, "one_over_max", "run r", cap=15) == 1.0 / 15


def test_the_finer_fitness_is_one_over_the_env_steps_of_the_first_finer_test_at_the_threshold():
    record = {"status": "ok", "epochs_to_threshold": 2, "fine_env_steps_to_threshold": 1500,
              "config": {"epochs": 5, "test_every_cycles": 1}}
    assert fitness_of_run(record, "zero", "run r", kind="env_steps") == 1.0 / 1500
    assert fitness_of_run(record, "zero", "run r") == 1.0 / 2  # the paper's fitness of the same run
    with pytest.raises(GAError, match="no fine_env_steps_to_threshold"):
        fitness_of_run({"status": "ok", "epochs_to_threshold": 2, "config": {}}, "zero", "run r", kind="env_steps")
    cfg = validate_ga_config({**RACE, "fitness": "env_steps", "fine_test_cycles": 1})
    gen0 = initial_population(cfg)
    assert training_settings(cfg, gen0, gen0["individuals"][0]["params"])["test_every_cycles"] == 1


def test_random_search_draws_fresh_genomes_reproducibly_and_counts_like_the_ga():
    cfg = {"population_size": 5, "generations": 3, "searched": ["polyak", "gamma"], "seed": 8, "scheme": "random",
           "train": {"task": "FetchReach-v4", "epochs": 5}}
    gen0 = initial_population(cfg)
    assessed = assess(gen0, [_outcome(e) for e in (1, 2, 3, 4, 5)])
    gen1, again = breed(assessed), breed(assessed)
    assert gen1 == again
    assert all(ind["origin"] == "random" and ind["parents"] == [] for ind in gen1["individuals"])
    assert {i["bits"] for i in gen1["individuals"]} != {i["bits"] for i in gen0["individuals"]}
    assert [evaluations_in_generation(cfg, g) for g in range(3)] == [5, 5, 5]
    other_seed = breed(assess(initial_population({**cfg, "seed": 9}), [_outcome(1)] * 5))
    assert [i["bits"] for i in other_seed["individuals"]] != [i["bits"] for i in gen1["individuals"]]


@pytest.mark.parametrize(("change", "message"), [
    ({"race_factor": 0.5}, "race_factor = 0.5 must be a number >= 1"),
    ({"race_factor": 2, "train": {"task": "FetchReach-v4"}}, "race_factor needs train.epochs"),
    ({"fitness": "env_steps"}, "fine_test_cycles = None must be an integer >= 1 when fitness is env_steps"),
    ({"fine_test_cycles": 2}, "fine_test_cycles applies to fitness: env_steps only"),
    ({"fitness": "seconds"}, "fitness = 'seconds' must be one of: epochs, env_steps"),
    ({"scheme": "random", "elitism": 1}, "elitism applies to the generational scheme only, not random"),
])
def test_option_errors_name_the_field(change, message):
    with pytest.raises(GAConfigError, match=message.replace("(", r"\(").replace(")", r"\)")):
        validate_ga_config({**RACE, **change})
