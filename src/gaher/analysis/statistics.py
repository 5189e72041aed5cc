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
from itertools import combinations
from math import comb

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
    No values give NaNs; identical values give a zero-width interval. Where the bootstrap can give
    only the values' range (:func:`bootstrap_is_range`: 3 values or fewer at 95%), the interval is
    that range exactly, and nothing is drawn: a finite number of resamples would miss an end of it
    now and then.
    """
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return Interval(float("nan"), float("nan"), float("nan"), 0)
    if n_resamples < 1 or not 0.0 < confidence < 1.0:
        raise ValueError(f"need n_resamples >= 1 and 0 < confidence < 1, got {n_resamples}, {confidence}")
    if bootstrap_is_range(x.size, confidence):
        return Interval(float(x.mean()), float(x.min()), float(x.max()), int(x.size))
    means = x[rng.integers(0, x.size, size=(n_resamples, x.size))].mean(axis=1)
    low, high = np.quantile(means, [(1.0 - confidence) / 2.0, (1.0 + confidence) / 2.0])
    return Interval(float(x.mean()), float(low), float(high), int(x.size))


def bootstrap_is_range(n: int, confidence: float) -> bool:
    """Whether the percentile bootstrap interval of a mean of ``n`` values is their range.

    A resample of n copies of the smallest value has probability n^-n; where that exceeds the
    interval's lower tail (1 - confidence) / 2, the lower end is the smallest value (the upper
    likewise): 3 values at 95% (1/27 > 0.025), never 4 (1/256).
    """
    return n >= 1 and float(n) ** -n > (1.0 - confidence) / 2.0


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


# ---------------------------------------------------------------- censored epochs to the threshold
# A run that never reached the threshold within its cap is censored: its epochs to the threshold
# are only known to exceed the cap. A mean over the runs that reached it then flatters a set that
# often fails, so the comparison also reports the share reached by each epoch, the median with a
# distribution-free interval, and a paired test over the seeds both sets trained.


def reached_share(epochs_to_threshold: Sequence[float], max_epoch: int) -> np.ndarray:
    """Share of the runs that had reached the threshold by each epoch 1..max_epoch (NaN = never)."""
    x = np.asarray(epochs_to_threshold, dtype=float)
    if x.size == 0:
        return np.full(max_epoch, np.nan)
    epochs = np.arange(1, max_epoch + 1)
    return (x[None, :] <= epochs[:, None]).sum(axis=1) / x.size  # NaN <= e is False


@dataclass(frozen=True)
class MedianInterval:
    """Median epochs over ``n`` runs (censored ones count as beyond every cap: inf) and its
    distribution-free interval [low, high] (order statistics, coverage >= ``coverage``); inf
    where the order statistic is a censored run; the median is NaN unless more than half reached."""

    median: float
    low: float
    high: float
    n: int
    coverage: float


def median_interval(epochs_to_threshold: Sequence[float], confidence: float = 0.95) -> MedianInterval:
    """The median and its order-statistic interval [x_(j), x_(n+1-j)], j the largest with
    P(Binomial(n, 1/2) < j) <= (1 - confidence) / 2; for n < 6 no j qualifies at 95%, and the
    interval is the range [x_(1), x_(n)] with its coverage 1 - 2^(1-n) stated."""
    x = np.sort(np.where(np.isnan(np.asarray(epochs_to_threshold, dtype=float)), np.inf,
                         np.asarray(epochs_to_threshold, dtype=float)))
    n = int(x.size)
    if n == 0:
        return MedianInterval(float("nan"), float("nan"), float("nan"), 0, float("nan"))
    reached = int(np.isfinite(x).sum())
    median = float(np.median(x)) if 2 * reached > n else float("nan")
    cdf = np.cumsum([comb(n, k) for k in range(n + 1)]) / 2.0**n  # P(B <= k)
    j = 1
    for candidate in range(1, n // 2 + 1):
        if cdf[candidate - 1] <= (1.0 - confidence) / 2.0:
            j = candidate
    coverage = 1.0 - 2.0 * float(cdf[j - 1])
    return MedianInterval(median, float(x[j - 1]), float(x[n - j]), n, coverage)


@dataclass(frozen=True)
class PairedTest:
    """An exact paired sign-flip permutation test of mean(a - b) over ``n`` pairs (two-sided)."""

    n: int
    mean_difference: float
    faster: int
    slower: int
    p_value: float


def paired_permutation_test(a: Sequence[float], b: Sequence[float], censored_at: float) -> PairedTest:
    """Exact two-sided test of a - b = 0 by flipping the sign of each pair's difference (2^n
    assignments), with a never-reached run (NaN) counted at ``censored_at`` (the cap + 1: the
    least it could be). ``faster``: pairs where b < a; ``slower``: b > a; ties count in neither.
    p is the share of assignments whose |mean| is at least the observed one (n = 1 gives 1)."""
    x = np.where(np.isnan(np.asarray(a, dtype=float)), censored_at, np.asarray(a, dtype=float))
    y = np.where(np.isnan(np.asarray(b, dtype=float)), censored_at, np.asarray(b, dtype=float))
    if x.shape != y.shape:
        raise ValueError(f"paired values need equal lengths, got {x.size} and {y.size}")
    d = x - y
    n = int(d.size)
    if n == 0:
        return PairedTest(0, float("nan"), 0, 0, float("nan"))
    if n > 20:
        raise ValueError(f"the exact test enumerates 2^n sign assignments; n = {n} > 20")
    signs = 1 - 2 * ((np.arange(2**n)[:, None] >> np.arange(n)[None, :]) & 1)
    means = np.abs((signs * d[None, :]).mean(axis=1))
    observed = abs(float(d.mean()))
    p = float(np.mean(means >= observed - 1e-12))
    return PairedTest(n, float(d.mean()), int((d > 0).sum()), int((d < 0).sum()), p)


@dataclass(frozen=True)
class TwoSampleTest:
    """An exact two-sample permutation test of mean(a) - mean(b) (two-sided)."""

    n_a: int
    n_b: int
    mean_difference: float
    p_value: float


def two_sample_permutation_test(a: Sequence[float], b: Sequence[float]) -> TwoSampleTest:
    """Exact two-sided test that ``a`` and ``b`` come from one distribution: every split of the pooled
    values into groups of their sizes (C(n_a + n_b, n_a) of them); p is the share whose |mean
    difference| is at least the observed one. Unpaired: for units that share nothing, such as the
    search runs of two tuners (5 vs 5 gives 252 splits, so p >= 1/126)."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if np.isnan(x).any() or np.isnan(y).any():
        raise ValueError("the two-sample test takes counted values, not NaN (count a never-reached run first)")
    n_a, n_b = int(x.size), int(y.size)
    if n_a == 0 or n_b == 0:
        return TwoSampleTest(n_a, n_b, float("nan"), float("nan"))
    if comb(n_a + n_b, n_a) > 200_000:
        raise ValueError(f"the exact test enumerates C({n_a + n_b}, {n_a}) splits; too many")
    pooled = np.concatenate([x, y])
    total = pooled.sum()
    observed = abs(float(x.mean() - y.mean()))
    extreme = 0
    splits = 0
    for chosen in combinations(range(n_a + n_b), n_a):
        first = pooled[list(chosen)].sum()
        diff = first / n_a - (total - first) / n_b
        extreme += abs(diff) >= observed - 1e-12
        splits += 1
    return TwoSampleTest(n_a, n_b, float(x.mean() - y.mean()), extreme / splits)
