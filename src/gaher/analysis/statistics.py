"""Bootstrap confidence intervals, always from an explicit ``numpy.random.Generator``.

No global random state: the same inputs and seed give the same interval, so a re-run writes
byte-identical tables. :func:`rng_for` derives one independent stream per group from the seed
and the group's name, so adding a task or a seed to a config leaves every other group's
interval unchanged.
"""

from __future__ import annotations

import zlib
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from gaher.analysis.metrics import reached_values


@dataclass(frozen=True)
class Interval:
    """A mean over ``n`` values and its percentile bootstrap interval [low, high]."""

    mean: float
    low: float
    high: float
    n: int


def rng_for(seed: int, *keys: str) -> np.random.Generator:
    """A Generator that depends only on ``seed`` and the group ``keys`` (not on the other groups)."""
    return np.random.default_rng([seed, *(zlib.crc32(key.encode("utf-8")) for key in keys)])


def bootstrap_mean_ci(values: Sequence[float], rng: np.random.Generator, n_resamples: int = 2000,
                      confidence: float = 0.95) -> Interval:
    """Mean of ``values`` and the percentile bootstrap interval of the mean over them.

    ``n_resamples`` resamples of len(values) values, drawn with replacement in one call
    (``rng.integers(0, n, size=(n_resamples, n))``); the interval is the (1 - confidence) / 2
    and (1 + confidence) / 2 quantiles (numpy's default linear method) of the resample means.
    No values give NaNs; identical values give a zero-width interval.
    """
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return Interval(float("nan"), float("nan"), float("nan"), 0)
    if n_resamples < 1 or not 0.0 < confidence < 1.0:
        raise ValueError(f"need n_resamples >= 1 and 0 < confidence < 1, got {n_resamples}, {confidence}")
    means = x[rng.integers(0, x.size, size=(n_resamples, x.size))].mean(axis=1)
    low, high = np.quantile(means, [(1.0 - confidence) / 2.0, (1.0 + confidence) / 2.0])
    return Interval(float(x.mean()), float(low), float(high), int(x.size))


def curve_intervals(curves: pd.DataFrame, keys: Sequence[str], seed: int, n_resamples: int = 2000,
                    confidence: float = 0.95) -> pd.DataFrame:
    """Per group of ``keys`` and epoch: mean test success over the group's runs and its interval.

    Each epoch averages the runs that logged it (``n`` says how many: runs that stopped at
    the threshold end early). ``env_steps`` is the mean over those runs, equal for runs of
    one setup. Output columns: keys, epoch, env_steps, n, mean, low, high, confidence.
    """
    rows = []
    for group, frame in curves.groupby(list(keys), sort=True, dropna=False):
        rng = rng_for(seed, *(str(g) for g in group))
        for epoch, at_epoch in frame.groupby("epoch", sort=True):
            ci = bootstrap_mean_ci(at_epoch["success"].to_numpy(), rng, n_resamples, confidence)
            rows.append({**dict(zip(keys, group, strict=True)), "epoch": int(epoch),
                         "env_steps": float(at_epoch["env_steps"].mean()), "n": ci.n,
                         "mean": ci.mean, "low": ci.low, "high": ci.high, "confidence": confidence})
    return pd.DataFrame(rows, columns=[*keys, "epoch", "env_steps", "n", "mean", "low", "high", "confidence"])


def threshold_intervals(frame: pd.DataFrame, seed: int, keys: Sequence[str], n_resamples: int = 2000,
                        confidence: float = 0.95) -> tuple[Interval, Interval]:
    """Mean epochs and env steps to the threshold over the runs of ``frame`` that reached it
    (``epochs_to_threshold`` and ``env_steps_to_threshold``; NA = never), each with its bootstrap
    interval from its own stream of ``rng_for(seed, *keys, 'epochs' | 'env_steps')``."""
    return tuple(
        bootstrap_mean_ci(reached_values(frame[column].to_numpy(dtype=float, na_value=np.nan)),
                          rng_for(seed, *keys, what), n_resamples, confidence)
        for column, what in (("epochs_to_threshold", "epochs"), ("env_steps_to_threshold", "env_steps"))
    )
