"""Running mean/std normaliser of observations and goals, as in baselines HER.

baselines keeps running sums (not a Welford update) and recomputes the statistics after each
stored batch: mean = sum / count, std = sqrt(max(eps^2, sumsq / count - mean^2)); normalised
inputs are clipped to [-clip, clip]. Its count variable starts at one (``tf.ones_initializer`` in
baselines/her/normalizer.py) and each worker adds the MPI mean of the workers' sums and counts, so
with W workers after n samples in all, mean = sum / (W + n): ``initial_count`` is that W. We
accumulate in float64 (baselines: float32), see docs/deviations.md.
"""

from __future__ import annotations

import numpy as np
import torch


class Normalizer:
    def __init__(self, size: int, eps: float = 0.01, clip: float = 5.0, initial_count: int = 1) -> None:
        if initial_count < 0:
            raise ValueError(f"initial_count = {initial_count!r} must be >= 0")
        self.eps = eps
        self.clip = clip
        self.sum = np.zeros(size, dtype=np.float64)
        self.sumsq = np.zeros(size, dtype=np.float64)
        self.count = initial_count
        self.mean = torch.zeros(size, dtype=torch.float32)
        self.std = torch.ones(size, dtype=torch.float32)

    def update(self, values: np.ndarray) -> None:
        """Add a batch of samples, shape (n, size), and recompute mean and std."""
        values = np.asarray(values, dtype=np.float64).reshape(-1, self.sum.size)
        self.sum += values.sum(axis=0)
        self.sumsq += np.square(values).sum(axis=0)
        self.count += values.shape[0]
        mean = self.sum / self.count
        var = self.sumsq / self.count - np.square(mean)
        std = np.sqrt(np.maximum(self.eps**2, var))
        self.mean = torch.from_numpy(mean.astype(np.float32))
        self.std = torch.from_numpy(std.astype(np.float32))

    def state(self) -> tuple[int, dict[str, np.ndarray]]:
        """(count, arrays: the running sums and the statistics computed from them)."""
        return self.count, {"sum": self.sum.copy(), "sumsq": self.sumsq.copy(),
                            "mean": self.mean.numpy().copy(), "std": self.std.numpy().copy()}

    def load_state(self, count: int, arrays: dict[str, np.ndarray]) -> None:
        self.count = int(count)
        self.sum, self.sumsq = arrays["sum"].copy(), arrays["sumsq"].copy()
        self.mean, self.std = torch.from_numpy(arrays["mean"].copy()), torch.from_numpy(arrays["std"].copy())

    def normalize(self, values: torch.Tensor) -> torch.Tensor:
        return torch.clamp((values - self.mean) / self.std, -self.clip, self.clip)
