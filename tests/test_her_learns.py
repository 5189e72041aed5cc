"""DDPG+HER learns the bit-flipping task of the HER paper in seconds; without relabelling it does not.

Six bits and a random target: a policy that has never reached its goal sees reward -1 only, so the
difference between replay_k = 4 and replay_k = 0 is HER's alone (Stable-Baselines3 keeps the same
check on its BitFlippingEnv).
"""

import csv

import pytest

from gaher import tasks
from gaher.config import TrainConfig
from gaher.trainer import train


@pytest.fixture
def bitflip(monkeypatch):
    spec = tasks.TaskSpec("BitFlip-v0", "data.bitflip:make_env", (), horizon=6, n_cycles=10)
    monkeypatch.setitem(tasks.TASKS, spec.name, spec)
    return spec.name


def _late_success(task: str, replay_k: int, out) -> float:
    cfg = TrainConfig(task=task, seed=0, epochs=30, n_cycles=10, n_batches=40, batch_size=128, hidden=(64, 64),
                      n_test_rollouts=5, replay_k=replay_k, gamma=0.9, buffer_size=100_000, stop=False)
    train(cfg, out, log=lambda _: None)
    with open(out / "progress.csv", newline="") as handle:
        success = [float(row["test/success_rate"]) for row in csv.DictReader(handle)]
    return sum(success[-5:]) / 5


def test_her_learns_bit_flipping_and_plain_replay_does_not(bitflip, tmp_path):
    with_her = _late_success(bitflip, 4, tmp_path / "her")
    without = _late_success(bitflip, 0, tmp_path / "plain")
    assert with_her >= 0.5, with_her
    assert without <= 0.15, without
