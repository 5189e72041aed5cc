"""Training runs end to end at a tiny budget: outputs, stop rule, determinism, extreme parameters."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from gaher.config import ConfigError, TrainConfig
from gaher.envs.fetch import make_fetch_env
from gaher.records import PROGRESS_COLUMNS, WALL_CLOCK_COLUMNS
from gaher.tasks import get_task
from gaher.trainer import (
    EPISODE_STATS_COLUMNS,
    success_rate,
    summarise_episode_stats,
    train,
)

TINY = {"task": "FetchReach-v4", "epochs": 2, "n_cycles": 2, "n_batches": 3, "batch_size": 32,
        "n_test_rollouts": 1, "hidden": (16, 16), "stop": False}


def _rows(path):
    with open(path / "progress.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def test_cli_smoke_run_writes_progress_and_run_json(tmp_path):
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "gaher", "train", "--task", "FetchReach-v4", "--seed", "3", "--epochs", "2",
           "--n-cycles", "1", "--n-batches", "2", "--batch-size", "16", "--n-test-rollouts", "1",
           "--hidden", "8", "--stop-at", "1.0", "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    rows = _rows(out)
    assert [int(r["epoch"]) for r in rows] == [1, 2]
    assert tuple(rows[0]) == PROGRESS_COLUMNS
    assert [int(r["env_steps"]) for r in rows] == [100, 200]  # 1 cycle x 2 episodes x 50 steps
    assert [int(r["updates"]) for r in rows] == [2, 4]
    record = json.loads((out / "run.json").read_text())
    assert record["status"] == "ok"
    assert record["config"]["seed"] == 3 and record["config"]["hidden"] == [8]
    assert set(record["versions"]) >= {"torch", "mujoco", "gymnasium_robotics", "gaher"}
    assert "epoch 2/2" in done.stderr


def test_workers_scale_episodes_per_cycle(tmp_path):
    record = train(TrainConfig.from_dict({**TINY, "workers": 3, "epochs": 1}), tmp_path)
    assert int(_rows(tmp_path)[0]["env_steps"]) == 2 * 3 * 2 * 50
    assert record.epochs_run == 1


def test_stop_rule_ends_at_first_epoch_reaching_threshold(tmp_path):
    record = train(TrainConfig.from_dict({**TINY, "epochs": 5, "stop_at": 0.0, "stop": True}), tmp_path)
    assert record.epochs_to_threshold == 1
    assert record.env_steps_to_threshold == 200
    assert len(_rows(tmp_path)) == 1


def test_threshold_never_reached_gives_null(tmp_path):
    record = train(TrainConfig.from_dict({**TINY, "stop_at": 1.0, "stop": True}), tmp_path)
    # An untrained FetchReach policy does not succeed in every test episode.
    assert record.status == "ok"
    assert record.epochs_to_threshold is None and record.epochs_run == 2


def test_same_seed_gives_identical_progress_apart_from_wall_clock(tmp_path):
    cfg = TrainConfig.from_dict({**TINY, "seed": 7})
    train(cfg, tmp_path / "a")
    train(cfg, tmp_path / "b")
    train(TrainConfig.from_dict({**TINY, "seed": 8}), tmp_path / "c")

    def strip(rows):
        return [{k: v for k, v in r.items() if k not in WALL_CLOCK_COLUMNS} for r in rows]

    assert strip(_rows(tmp_path / "a")) == strip(_rows(tmp_path / "b"))
    assert strip(_rows(tmp_path / "a")) != strip(_rows(tmp_path / "c"))


@pytest.mark.parametrize("params", [
    {"gamma": 1.0}, {"q_lr": 1.0, "pi_lr": 1.0}, {"q_lr": 0.0, "pi_lr": 0.0}, {"polyak": 1.0},
    {"polyak": 0.0, "gamma": 0.0}, {"random_eps": 1.0, "noise_eps": 1.0},
])
def test_any_value_in_unit_interval_ends_ok_or_diverged(tmp_path, params):
    record = train(TrainConfig.from_dict({**TINY, **params}), tmp_path)
    assert record.status in ("ok", "diverged")
    assert json.loads((tmp_path / "run.json").read_text())["status"] == record.status


@pytest.mark.parametrize(("args", "field"), [
    (["--gamma", "1.5"], "gamma"), (["--noise-eps", "-0.1"], "noise_eps"), (["--task", "Nope-v0"], "Nope-v0"),
    (["--workers", "0"], "workers"), (["--precision", "fp8"], "precision"),
])
def test_bad_options_exit_nonzero_naming_the_field(tmp_path, args, field):
    done = subprocess.run([sys.executable, "-m", "gaher", "train", "--out", str(tmp_path), *args],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert field in done.stderr
    assert not (tmp_path / "run.json").exists()


def test_unknown_option_in_mapping_is_refused():
    with pytest.raises(ConfigError, match="polyakk"):
        TrainConfig.from_dict({"polyakk": 0.5})


@pytest.mark.parametrize("env_id", ["FetchReach-v4", "FetchPush-v4"])
def test_fast_joint_reads_give_the_stock_observations(env_id):
    fast, stock = make_fetch_env(env_id, fast_obs=True), make_fetch_env(env_id, fast_obs=False)
    obs_f, obs_s = fast.reset(seed=5)[0], stock.reset(seed=5)[0]
    rng = np.random.default_rng(0)
    for _ in range(30):
        for key in obs_f:
            assert np.array_equal(obs_f[key], obs_s[key])
        action = rng.uniform(-1, 1, 4)
        obs_f, obs_s = fast.step(action)[0], stock.step(action)[0]


def test_params_from_file_sets_searched_parameters_but_explicit_flags_win(tmp_path):
    best = tmp_path / "best.json"
    best.write_text(json.dumps({"params": {"polyak": 0.5, "gamma": 0.9}, "fitness": 0.5}))
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "gaher", "train", "--epochs", "1", "--n-cycles", "1", "--n-batches", "1",
           "--batch-size", "8", "--n-test-rollouts", "1", "--hidden", "8", "--params-from", str(best),
           "--gamma=0.97", "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    config = json.loads((out / "run.json").read_text())["config"]
    assert (config["polyak"], config["gamma"]) == (0.5, 0.97)


@pytest.mark.parametrize(("k", "n", "threshold"), [(7, 10, 0.7), (17, 20, 0.85), (9, 10, 0.9), (14, 20, 0.7)])
def test_success_rate_is_exact_so_thresholds_are_met(k, n, threshold):
    flags = np.array([True] * k + [False] * (n - k))
    rate = success_rate(flags)
    assert rate == k / n
    assert rate >= threshold


def test_an_unwritable_out_is_refused_before_any_training(tmp_path):
    # A file where the run directory should be: no directory can be made there, whoever runs the test.
    blocker = tmp_path / "file"
    blocker.write_text("")
    out = blocker / "run"
    done = subprocess.run([sys.executable, "-m", "gaher", "train", "--out", str(out), "--epochs", "1"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    assert f"--out: cannot write the run directory {out}" in done.stderr
    assert "run.json" not in done.stderr  # no pointer to a file that cannot exist
    assert "epoch 1" not in done.stderr  # nothing trained


def test_a_non_finite_loss_ends_the_run_as_diverged_with_exit_code_0(tmp_path, monkeypatch):
    # The detection itself is under test, so the NaN is injected where a real one would appear.
    import torch

    from gaher import cli
    from gaher.ddpg import DDPG, UpdateStats

    real_update = DDPG.update

    def nan_update(self, *args):
        stats = real_update(self, *args)
        return UpdateStats(critic_loss=torch.tensor(float("nan")), actor_loss=stats.actor_loss)

    monkeypatch.setattr(DDPG, "update", nan_update)
    out = tmp_path / "run"
    args = ["train", "--out", str(out), "--epochs", "2", "--n-cycles", "1", "--n-batches", "2", "--batch-size", "16",
            "--n-test-rollouts", "1", "--hidden", "8"]
    assert cli.main(args) == 0
    record = json.loads((out / "run.json").read_text())
    assert record["status"] == "diverged" and "non-finite" in record["message"]
    assert record["epochs_run"] == 0 and record["wall_s"] is not None


def test_a_training_error_leaves_run_json_with_status_error_and_exit_code_1(tmp_path, monkeypatch, capsys):
    from gaher import cli
    from gaher.trainer import Trainer

    def broken_cycle(self):
        raise RuntimeError("simulated crash in a cycle")

    monkeypatch.setattr(Trainer, "cycle", broken_cycle)
    out = tmp_path / "run"
    assert cli.main(["train", "--out", str(out), "--epochs", "1", "--hidden", "8"]) == 1
    record = json.loads((out / "run.json").read_text())
    assert record["status"] == "error" and "simulated crash" in record["message"]
    assert record["wall_s"] is not None and record["versions"]["gaher"]
    assert f"details in {out / 'run.json'}" in capsys.readouterr().err


def test_finer_tests_log_every_k_cycles_and_leave_the_epoch_tests_unchanged(tmp_path):
    base = {**TINY, "n_cycles": 2, "epochs": 2, "stop_at": 0.0}
    plain = train(TrainConfig.from_dict(base), tmp_path / "plain")
    fine = train(TrainConfig.from_dict({**base, "test_every_cycles": 1}), tmp_path / "fine")
    lines = (tmp_path / "fine" / "fine_tests.csv").read_text().splitlines()
    assert lines[0] == "cycle,env_steps,test/success_rate"
    assert [line.split(",")[:2] for line in lines[1:]] == [["1", "100"], ["2", "200"], ["3", "300"], ["4", "400"]]
    assert fine.fine_env_steps_to_threshold == 100  # stop_at 0: the first finer test reaches it

    def strip(rows):
        return [{k: v for k, v in r.items() if k not in WALL_CLOCK_COLUMNS} for r in rows]

    assert strip(_rows(tmp_path / "plain")) == strip(_rows(tmp_path / "fine"))
    assert "fine_env_steps_to_threshold" not in json.loads((tmp_path / "plain" / "run.json").read_text())
    assert "test_every_cycles" not in plain.config


def test_summarise_episode_stats_averages_each_group_and_all():
    stats = [
        {"group": "standard", "door_moved": False, "final_hinge": 0.0},
        {"group": "grasped", "door_moved": True, "final_hinge": 0.3},
        {"group": "grasped", "door_moved": False, "final_hinge": 0.1},
    ]
    rows = summarise_episode_stats(4, "train", stats)
    assert [(r["group"], r["episodes"]) for r in rows] == [("all", 3), ("grasped", 2), ("standard", 1)]
    assert rows[0]["door_moved"] == pytest.approx(1 / 3) and rows[1]["final_hinge"] == pytest.approx(0.2)
    assert all(r["epoch"] == 4 and r["split"] == "train" for r in rows)
    # One group only: just the overall row.
    assert [r["group"] for r in summarise_episode_stats(1, "test", stats[:1])] == ["all"]


def test_door_runs_log_episode_stats_and_the_env_version_fetch_runs_do_not(tmp_path):
    door = {**TINY, "task": "DoorOpening-v0", "epochs": 1, "n_cycles": 1, "n_batches": 1}
    record = train(TrainConfig.from_dict(door), tmp_path / "door")
    with open(tmp_path / "door" / "episode_stats.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0])[: len(EPISODE_STATS_COLUMNS)] == EPISODE_STATS_COLUMNS
    assert {"door_moved", "final_distance", "final_hinge", "success"} <= set(rows[0])
    # 1 cycle x 2 training episodes; 1 test rollout of 2 episodes.
    assert [(r["split"], r["group"], r["episodes"]) for r in rows] == [("train", "all", "2"), ("test", "all", "2")]
    assert record.versions["env"] == get_task("DoorOpening-v0").env_version != ""

    fetch = train(TrainConfig.from_dict({**TINY, "epochs": 1}), tmp_path / "fetch")
    assert not (tmp_path / "fetch" / "episode_stats.csv").exists()
    assert "env" not in fetch.versions
