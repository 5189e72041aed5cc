"""Fitness from run.json: 1/epochs, the never-reached and diverged rules, and refused runs."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from gaher.config import TrainConfig
from gaher.ga import GAError, initial_population, load_ga_config
from gaher.ga.fitness import check_cached_stub, run_outcome


@pytest.fixture
def case(tmp_path):
    """A config, its first individual, and a writer of that individual's run.json."""
    config = load_ga_config({"population_size": 2, "train": {"epochs": 40}, "train_seed": 3})
    ind = initial_population(config)["individuals"][0]
    run_dir = tmp_path / "run"
    run_dir.mkdir()

    def write(**fields: Any) -> Path:
        train_cfg = TrainConfig.from_dict({**config["train"], **ind["params"], "seed": 3}).to_dict()
        record = {"status": "ok", "epochs_to_threshold": None, "env_steps_to_threshold": None,
                  "config": train_cfg, **fields}
        (run_dir / "run.json").write_text(json.dumps(record))
        return run_dir

    return config, ind, write


def test_fitness_is_one_over_epochs_to_threshold(case):
    config, ind, write = case
    run_dir = write(epochs_to_threshold=8, env_steps_to_threshold=40_000)
    assert run_outcome(run_dir, ind, config) == {
        "status": "ok", "fitness": 0.125, "epochs_to_threshold": 8,
        "env_steps_to_threshold": 40_000, "run": str(run_dir)}


def test_never_reached_scores_zero_or_one_over_max_epochs(case):
    config, ind, write = case
    assert run_outcome(write(), ind, config)["fitness"] == 0.0
    assert run_outcome(write(), ind, {**config, "never_reached": "one_over_max"})["fitness"] == 1 / 40


def test_diverged_scores_zero(case):
    config, ind, write = case
    assert run_outcome(write(status="diverged", epochs_to_threshold=3), ind, config)["fitness"] == 0.0


def test_failed_missing_or_unreadable_runs_stop_with_the_run_named(case, tmp_path):
    config, ind, write = case
    run_dir = write(status="error", message="MuJoCo exploded")
    with pytest.raises(GAError, match=rf"run {run_dir} \(individual g000-i00\) failed.*MuJoCo exploded"):
        run_outcome(run_dir, ind, config)
    (run_dir / "run.json").write_text("{not json")
    with pytest.raises(GAError, match=rf"run {run_dir} .*cannot read {run_dir}/run.json"):
        run_outcome(run_dir, ind, config)
    with pytest.raises(GAError, match=rf"run {tmp_path / 'nowhere'} .*no run.json"):
        run_outcome(tmp_path / "nowhere", ind, config)
    with pytest.raises(GAError, match="epochs_to_threshold = 0"):
        run_outcome(write(epochs_to_threshold=0), ind, config)
    with pytest.raises(GAError, match="status 'running'"):
        run_outcome(write(status="running"), ind, config)


def test_a_run_of_other_parameters_is_refused(case):
    config, ind, write = case
    run_dir = write()
    record = json.loads((run_dir / "run.json").read_text())
    record["config"]["polyak"] = 0.123 if ind["params"]["polyak"] != 0.123 else 0.321
    (run_dir / "run.json").write_text(json.dumps(record))
    with pytest.raises(GAError, match=r"trained with polyak = 0\.\d+, but individual g000-i00 has polyak"):
        run_outcome(run_dir, ind, config)
    record["config"].update(polyak=ind["params"]["polyak"], seed=0)
    (run_dir / "run.json").write_text(json.dumps(record))
    with pytest.raises(GAError, match="seed = 0, but individual g000-i00 has seed = 3"):
        run_outcome(run_dir, ind, config)
    record["config"].update(seed=3, epochs=50)
    (run_dir / "run.json").write_text(json.dumps(record))
    with pytest.raises(GAError, match="epochs = 50"):
        run_outcome(run_dir, ind, config)


def test_cache_stub_must_be_the_one_written_for_the_individual(case):
    config, ind, write = case
    cached = {**ind, "id": "g001-i04", "evaluation": "cache", "cached_from": "g000-i00"}
    run_dir = write()
    with pytest.raises(GAError, match="expected the cache stub"):
        check_cached_stub(run_dir, cached)
    (run_dir / "run.json").write_text(json.dumps(
        {"status": "cached", "cached_from": "g000-i00", "individual": "g001-i04"}))
    check_cached_stub(run_dir, cached)
    with pytest.raises(GAError, match="cache stub, but this individual had to be trained"):
        run_outcome(run_dir, ind, config)
