"""baselines' normaliser: running sums over a count that starts at one per worker, eps floor on std, clip."""

import numpy as np
import pytest
import torch

from gaher.config import TrainConfig
from gaher.normalizer import Normalizer
from gaher.trainer import Trainer


def _baselines_stats(samples: np.ndarray, workers: int, eps: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    # Each worker's count variable starts at 1 (tf.ones_initializer); sums and counts are MPI means.
    count = workers + samples.shape[0]
    mean = samples.sum(axis=0) / count
    std = np.sqrt(np.maximum(eps**2, np.square(samples).sum(axis=0) / count - np.square(mean)))
    return mean, std


@pytest.mark.parametrize("workers", [1, 4])
def test_statistics_accumulate_over_batches_with_baselines_initial_count(workers):
    rng = np.random.default_rng(0)
    a, b = rng.normal(3.0, 2.0, (50, 2)), rng.normal(-1.0, 0.5, (30, 2))
    norm = Normalizer(2, initial_count=workers)
    norm.update(a)
    norm.update(b)
    mean, std = _baselines_stats(np.concatenate([a, b]), workers)
    np.testing.assert_allclose(norm.mean.numpy(), mean, rtol=1e-6)
    np.testing.assert_allclose(norm.std.numpy(), std, rtol=1e-5)


def test_first_batch_mean_is_shrunk_by_the_initial_count():
    # 10 samples of 7.0, one worker: baselines' mean is 70 / 11, not 7.
    norm = Normalizer(1)
    norm.update(np.full((10, 1), 7.0))
    assert float(norm.mean[0]) == np.float32(70.0 / 11.0)


def test_std_is_floored_at_eps():
    norm = Normalizer(1, eps=0.01, initial_count=0)
    norm.update(np.full((10, 1), 7.0))
    assert float(norm.std[0]) == np.float32(0.01)
    assert float(norm.mean[0]) == 7.0


def test_normalised_values_are_clipped():
    norm = Normalizer(1, eps=0.01, clip=5.0, initial_count=0)
    norm.update(np.array([[0.0], [2.0]]))  # mean 1, std 1
    out = norm.normalize(torch.tensor([[1.5], [100.0], [-100.0]]))
    torch.testing.assert_close(out, torch.tensor([[0.5], [5.0], [-5.0]]))


def test_trainer_normalisers_start_at_one_count_per_worker():
    trainer = Trainer(TrainConfig(task="FetchReach-v4", workers=3, hidden=(8,), buffer_size=1000))
    assert trainer.o_norm.count == 3 and trainer.g_norm.count == 3
