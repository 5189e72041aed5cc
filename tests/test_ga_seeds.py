"""train_seeds: k trainings per candidate, fitness 1 / mean counted epochs, racing across seeds.

The CLI steps run as the workflow runs them, with a fake trainer whose epochs to 0.85 depend on
the parameters and the seed, so every outcome is known in advance and racing can be checked
against a brute force that trains every seed.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
import yaml

from gaher.atomic import write_json_atomic
from gaher.cli import parse_train_args
from gaher.ga import GAConfigError, load_ga_config, planned_trainings
from gaher.ga.cli import main
from gaher.ga.fitness import fitness_bound, raced_off

SEEDS = [5, 6, 7]
CAP = 6
CONFIG = {
    "population_size": 6,
    "generations": 3,
    "searched": ["polyak", "gamma"],
    "bounds": {"polyak": [0.3, 0.31], "gamma": [0.9, 0.91]},
    "elitism": 1,
    "seed": 4,
    "fitness": "mean_epochs",
    "train_seeds": SEEDS,
    "train": {"task": "FetchReach-v4", "epochs": CAP},
}


def true_epochs(polyak: float, gamma: float, seed: int) -> int | None:
    """The fake trainer's epochs to 0.85 (None: not within the cap)."""
    epochs = 1 + round(1000 * (polyak - 0.3)) // 2 + (round(1000 * (gamma - 0.9)) + seed) % 4
    return epochs if epochs <= CAP else None


@pytest.fixture
def trainer(monkeypatch):
    calls: list[tuple[float, float, int]] = []

    def run(command: list[str]) -> int:
        assert command[:4] == [sys.executable, "-m", "gaher", "train"]
        cfg, args = parse_train_args(command[4:])
        calls.append((cfg.polyak, cfg.gamma, cfg.seed))
        epochs = true_epochs(cfg.polyak, cfg.gamma, cfg.seed)
        write_json_atomic(args.out / "run.json", {
            "status": "ok", "epochs_to_threshold": epochs,
            "env_steps_to_threshold": None if epochs is None else 100 * epochs,
            "epochs_run": epochs or cfg.epochs, "config": cfg.to_dict()})
        return 0

    monkeypatch.setattr("gaher.ga.cli.run_training", run)
    return calls


def seed_dirs(generation: int, index: int) -> list[str]:
    return [f"runs/gen{generation:03d}/ind{index:03d}/seed{s}" for s in SEEDS]


def whole_run(workdir: Path, monkeypatch, config: dict = CONFIG) -> dict[str, bytes]:
    workdir.mkdir()
    monkeypatch.chdir(workdir)
    Path("ga.yaml").write_text(yaml.safe_dump(config))
    assert main(["init", "--config", "ga.yaml", "--out", "gen000.json"]) == 0
    for generation in range(config["generations"]):
        population = f"gen{generation:03d}.json"
        n = len(json.loads(Path(population).read_text())["individuals"])
        for i in range(n):
            dirs = seed_dirs(generation, i)
            for j, run_dir in enumerate(dirs):
                assert main(["evaluate", "--population", population, "--index", str(i), "--seed-index", str(j),
                             "--previous", *dirs[:j], "--out", run_dir]) == 0
        runs = [d for i in range(n) for d in seed_dirs(generation, i)]
        assert main(["assess", "--population", population, "--runs", *runs,
                     "--out", f"gen{generation:03d}.assessed.json"]) == 0
        if generation + 1 < config["generations"]:
            assert main(["breed", "--assessed", f"gen{generation:03d}.assessed.json",
                         "--out", f"gen{generation + 1:03d}.json"]) == 0
    assert main(["best", "--assessed", *(f"gen{g:03d}.assessed.json" for g in range(config["generations"])),
                 "--out", "best.json"]) == 0
    return {p.name: p.read_bytes() for p in sorted(workdir.glob("*.json"))}


def full_fitness(polyak: float, gamma: float) -> float:
    counted = [true_epochs(polyak, gamma, s) or CAP + 1 for s in SEEDS]
    return len(SEEDS) / sum(counted)


def test_racing_trains_exactly_the_seeds_that_could_still_beat_the_best(tmp_path, monkeypatch, trainer):
    files = whole_run(tmp_path / "a", monkeypatch)
    expected, best = [], None
    for generation in range(3):
        gen = json.loads(files[f"gen{generation:03d}.assessed.json"])
        for ind in gen["individuals"]:
            if ind["evaluation"] != "train":
                continue
            counted = []
            for seed in SEEDS:
                if best is not None and fitness_bound(counted, 3) <= best:
                    break
                expected.append((ind["params"]["polyak"], ind["params"]["gamma"], seed))
                counted.append(true_epochs(ind["params"]["polyak"], ind["params"]["gamma"], seed) or CAP + 1)
            status = "raced" if len(counted) < 3 else "ok"
            assert ind["status"] == status and ind["fitness"] == pytest.approx(fitness_bound(counted, 3))
            assert [s["status"] for s in ind["seeds"]].count("raced") == 3 - len(counted)
        best = max([best or 0.0, *(ind["fitness"] for ind in gen["individuals"])])
    assert trainer == expected
    raced = [s for g in range(3) for ind in json.loads(files[f"gen{g:03d}.assessed.json"])["individuals"]
             for s in ind.get("seeds") or [] if s["status"] == "raced"]
    assert raced, "the test must race some seeds off"
    assert json.loads(files["best.json"])["trainings"] == len(trainer)


def test_racing_never_changes_the_best(tmp_path, monkeypatch, trainer):
    files = whole_run(tmp_path / "a", monkeypatch)
    candidates = [ind for g in range(3) for ind in json.loads(files[f"gen{g:03d}.assessed.json"])["individuals"]]
    best = json.loads(files["best.json"])
    brute = max(full_fitness(c["params"]["polyak"], c["params"]["gamma"]) for c in candidates)
    assert best["fitness"] == pytest.approx(brute) and best["status"] == "ok"
    assert best["mean_epochs"] == pytest.approx(1 / brute)
    for c in candidates:  # a raced candidate's score bounds its full fitness from above
        assert full_fitness(c["params"]["polyak"], c["params"]["gamma"]) <= c["fitness"] + 1e-12


def test_a_rerun_gives_byte_identical_files(tmp_path, monkeypatch, trainer):
    assert whole_run(tmp_path / "a", monkeypatch) == whole_run(tmp_path / "b", monkeypatch)


def test_the_cache_keys_on_the_parameters_and_the_seed_set(tmp_path, monkeypatch, trainer):
    files = whole_run(tmp_path / "a", monkeypatch)
    keys = [ind["key"] for ind in json.loads(files["gen000.json"])["individuals"]]
    assert all(key.endswith("|seeds=5,6,7") for key in keys)
    other = json.loads(json.dumps(CONFIG))
    other["train_seeds"] = [5, 6, 8]
    assert load_ga_config(other)["train_seeds"] == [5, 6, 8]


def test_assess_refuses_a_training_where_racing_stops_and_a_stub_where_it_does_not(
        tmp_path, monkeypatch, trainer, capsys):
    whole_run(tmp_path / "a", monkeypatch)
    gen = json.loads(Path("gen001.assessed.json").read_text())
    raced = next(ind for ind in gen["individuals"] if ind["status"] == "raced")
    stub_dir = next(s["run"] for s in raced["seeds"] if s["status"] == "raced")
    trained_dir = raced["seeds"][0]["run"]
    runs = [d for i in range(len(gen["individuals"])) for d in seed_dirs(1, i)]
    stub = Path(stub_dir, "run.json").read_text()
    Path(stub_dir, "run.json").write_text(Path(trained_dir, "run.json").read_text())
    assert main(["assess", "--population", "gen001.json", "--runs", *runs, "--out", "x.json"]) == 2
    err = capsys.readouterr().err
    assert f"run {stub_dir}" in err and "racing stops this seed" in err
    Path(stub_dir, "run.json").write_text(stub)
    Path(trained_dir, "run.json").write_text(stub)
    assert main(["assess", "--population", "gen001.json", "--runs", *runs, "--out", "x.json"]) == 2
    assert f"run {trained_dir}" in capsys.readouterr().err
    assert not Path("x.json").exists()


def test_evaluate_needs_the_seed_index_and_the_earlier_seeds(tmp_path, monkeypatch, trainer, capsys):
    whole_run(tmp_path / "a", monkeypatch)
    assert main(["evaluate", "--population", "gen000.json", "--index", "0", "--out", "x"]) == 2
    assert "--seed-index None must be in 0..2" in capsys.readouterr().err
    assert main(["evaluate", "--population", "gen000.json", "--index", "0", "--seed-index", "2",
                 "--previous", "a", "--out", "x"]) == 2
    assert "needs the 2 of the seeds before it" in capsys.readouterr().err


def test_raced_off_is_the_bound_against_the_best():
    assert not raced_off([], 3, 0.5)  # the first seed always trains
    assert not raced_off([2, 2], 3, None)  # generation 0: nothing to race against
    assert fitness_bound([2, 2], 3) == 3 / 5
    assert raced_off([2, 2], 3, 0.6) and not raced_off([2, 2], 3, 0.59)
    assert not raced_off([1, 1, 1], 3, 0.1)  # all seeds done: nothing left to skip


@pytest.mark.parametrize(("change", "message"), [
    ({"fitness": "epochs"}, "train_seeds needs fitness: mean_epochs"),
    ({"train_seeds": [1, 1]}, "train_seeds = [1, 1] must be a non-empty list of distinct integers"),
    ({"train_seeds": []}, "must be a non-empty list"),
    ({"train_seed": 3}, "train_seed and train_seeds: give one"),
    ({"train": {}}, "train_seeds needs train.epochs"),
    ({"train_seeds": None}, "fitness: mean_epochs needs train_seeds"),
])
def test_bad_seed_configs_name_the_field(change, message):
    with pytest.raises(GAConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        load_ga_config({**CONFIG, **change})


def test_planned_trainings_count_one_per_seed():
    assert planned_trainings(CONFIG) == 3 * (6 + 5 + 5)
