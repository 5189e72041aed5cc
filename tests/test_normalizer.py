"""baselines' normaliser: running sums, eps floor on std, clipped output."""

import numpy as np
import torch

from gaher.normalizer import Normalizer


def test_statistics_accumulate_over_batches():
    rng = np.random.default_rng(0)
    a, b = rng.normal(3.0, 2.0, (50, 2)), rng.normal(-1.0, 0.5, (30, 2))
    norm = Normalizer(2)
    norm.update(a)
    norm.update(b)
    both = np.concatenate([a, b])
    np.testing.assert_allclose(norm.mean.numpy(), both.mean(axis=0), rtol=1e-6)
    np.testing.assert_allclose(norm.std.numpy(), both.std(axis=0), rtol=1e-5)


def test_std_is_floored_at_eps():
    norm = Normalizer(1, eps=0.01)
    norm.update(np.full((10, 1), 7.0))
    assert float(norm.std[0]) == np.float32(0.01)
    assert float(norm.mean[0]) == 7.0


def test_normalised_values_are_clipped():
    norm = Normalizer(1, eps=0.01, clip=5.0)
    norm.update(np.array([[0.0], [2.0]]))  # mean 1, std 1
    out = norm.normalize(torch.tensor([[1.5], [100.0], [-100.0]]))
    torch.testing.assert_close(out, torch.tensor([[0.5], [5.0], [-5.0]]))
