"""Behavioural check: baselines' original parameters solve FetchReach within 5 epochs (minutes)."""

import pytest

from gaher.config import TrainConfig
from gaher.trainer import train


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_original_parameters_reach_085_on_fetchreach_within_5_epochs(tmp_path, seed):
    record = train(TrainConfig(task="FetchReach-v4", seed=seed, epochs=5, stop_at=0.85), tmp_path)
    assert record.status == "ok"
    assert record.epochs_to_threshold is not None and record.epochs_to_threshold <= 5
