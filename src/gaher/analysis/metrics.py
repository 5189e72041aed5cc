"""Pure metrics of learning curves: no files, no randomness, hand-checkable.

A curve is the sequence of per-epoch test success rates of one run, with the cumulative env
steps at each epoch; "reaching the threshold" is the paper's fitness criterion (success >= 0.85
for the first time).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def first_index_at_least(values: Sequence[float], threshold: float) -> int | None:
    """Index of the first value >= threshold, or None: the paper counts the *first* epoch."""
    hits = np.flatnonzero(np.asarray(values, dtype=float) >= threshold)
    return int(hits[0]) if hits.size else None


def to_threshold(epochs: Sequence[int], env_steps: Sequence[int], success: Sequence[float],
                 threshold: float) -> tuple[int | None, int | None]:
    """(epoch, env steps) at which a curve first reaches ``threshold``, or (None, None).

    Env steps are reported beside epochs because an epoch's size grows with the worker count.
    """
    i = first_index_at_least(success, threshold)
    if i is None:
        return None, None
    return int(epochs[i]), int(env_steps[i])


def reached_values(values: Sequence[float | None]) -> list[float]:
    """The values of the runs that reached the threshold (None and NaN mean: never reached)."""
    return [float(v) for v in values if v is not None and not np.isnan(v)]
