"""Episode replay buffer with Hindsight Experience Replay's ``future`` relabelling.

Relabelling happens at sampling time, as in baselines: a transition (episode e, step t) keeps its
goal with probability 1/(1+k); otherwise its goal becomes the achieved goal at a uniformly drawn
later index t' in {t+1, ..., T} of the same episode (ag[t'] is the goal achieved after step
t'-1 >= t). Rewards are recomputed by the task's vectorised ``compute_reward``.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

RewardFn = Callable[[np.ndarray, np.ndarray, object], np.ndarray]


class GoalSelection(enum.Enum):
    FUTURE = "future"
    NONE = "none"  # plain experience replay, for ablations and tests


@dataclass
class EpisodeBatch:
    """Arrays of a batch of episodes: o, ag of shape (n, T+1, .); g, u of shape (n, T, .)."""

    o: np.ndarray
    ag: np.ndarray
    g: np.ndarray
    u: np.ndarray

    @property
    def n_episodes(self) -> int:
        return self.u.shape[0]


@dataclass
class Transitions:
    o: np.ndarray
    o2: np.ndarray
    ag: np.ndarray
    ag2: np.ndarray
    g: np.ndarray
    u: np.ndarray
    r: np.ndarray
    # Provenance, kept for the tests of the relabelling.
    episode: np.ndarray
    t: np.ndarray
    goal_t: np.ndarray  # index into ag of the goal used; -1 where the original goal was kept


def sample_her_transitions(
    batch: EpisodeBatch,
    n_episodes: int,
    size: int,
    rng: np.random.Generator,
    reward_fn: RewardFn,
    replay_k: int,
    strategy: GoalSelection = GoalSelection.FUTURE,
) -> Transitions:
    """Draw ``size`` transitions uniformly from the first ``n_episodes`` episodes of ``batch``."""
    horizon = batch.u.shape[1]
    episode = rng.integers(0, n_episodes, size)
    t = rng.integers(0, horizon, size)
    g = batch.g[episode, t].copy()
    goal_t = np.full(size, -1, dtype=np.int64)
    if strategy is GoalSelection.FUTURE and replay_k > 0:
        future_p = 1.0 - 1.0 / (1.0 + replay_k)
        relabel = rng.random(size) < future_p
        offset = (rng.random(size) * (horizon - t)).astype(np.int64)
        future_t = t + 1 + offset
        g[relabel] = batch.ag[episode[relabel], future_t[relabel]]
        goal_t[relabel] = future_t[relabel]
    ag2 = batch.ag[episode, t + 1]
    return Transitions(
        o=batch.o[episode, t],
        o2=batch.o[episode, t + 1],
        ag=batch.ag[episode, t],
        ag2=ag2,
        g=g,
        u=batch.u[episode, t],
        r=np.asarray(reward_fn(ag2, g, None), dtype=np.float32),
        episode=episode,
        t=t,
        goal_t=goal_t,
    )


class ReplayBuffer:
    """Fixed-capacity store of whole episodes; when full, new episodes overwrite random old ones."""

    def __init__(self, capacity_transitions: int, horizon: int, dims: dict[str, int]) -> None:
        self.capacity = max(1, capacity_transitions // horizon)
        self.horizon = horizon
        # np.zeros maps pages lazily, so a large capacity costs memory only once it is used.
        self.data = EpisodeBatch(
            o=np.zeros((self.capacity, horizon + 1, dims["o"]), dtype=np.float32),
            ag=np.zeros((self.capacity, horizon + 1, dims["g"]), dtype=np.float32),
            g=np.zeros((self.capacity, horizon, dims["g"]), dtype=np.float32),
            u=np.zeros((self.capacity, horizon, dims["u"]), dtype=np.float32),
        )
        self.size = 0

    def _storage_indices(self, n: int, rng: np.random.Generator) -> np.ndarray:
        # baselines' rule: append while there is room, then overwrite uniformly drawn slots.
        free = min(n, self.capacity - self.size)
        appended = np.arange(self.size, self.size + free)
        overwritten = rng.integers(0, max(self.size, 1), n - free)
        self.size += free
        return np.concatenate([appended, overwritten])

    def store(self, episodes: EpisodeBatch, rng: np.random.Generator) -> None:
        idx = self._storage_indices(episodes.n_episodes, rng)
        for name in ("o", "ag", "g", "u"):
            getattr(self.data, name)[idx] = getattr(episodes, name)

    def state(self) -> tuple[int, dict[str, np.ndarray]]:
        """(episodes stored, arrays: the filled part of the buffer only)."""
        return self.size, {name: getattr(self.data, name)[: self.size].copy() for name in ("o", "ag", "g", "u")}

    def load_state(self, size: int, arrays: dict[str, np.ndarray]) -> None:
        if size > self.capacity:
            raise ValueError(f"{size} stored episodes do not fit a buffer of {self.capacity}")
        for name in ("o", "ag", "g", "u"):
            getattr(self.data, name)[:size] = arrays[name]
        self.size = int(size)

    def sample(
        self,
        size: int,
        rng: np.random.Generator,
        reward_fn: RewardFn,
        replay_k: int,
        strategy: GoalSelection = GoalSelection.FUTURE,
    ) -> Transitions:
        if self.size == 0:
            raise RuntimeError("cannot sample from an empty replay buffer")
        return sample_her_transitions(self.data, self.size, size, rng, reward_fn, replay_k, strategy)
