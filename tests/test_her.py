"""HER future relabelling: same episode, later steps, the 1 - 1/(1+k) fraction, recomputed rewards."""

import numpy as np
import pytest

from gaher.her import EpisodeBatch, GoalSelection, ReplayBuffer, sample_her_transitions

T, N_EP = 10, 6


def _reward(achieved, desired, info):
    """Fetch's sparse reward: -1 unless within 0.05."""
    return -(np.linalg.norm(achieved - desired, axis=-1) > 0.05).astype(np.float32)


def _episodes(seed: int = 0) -> EpisodeBatch:
    rng = np.random.default_rng(seed)
    # ag encodes (episode, index) so that every relabelled goal can be traced back.
    ag = np.zeros((N_EP, T + 1, 2), dtype=np.float32)
    ag[:, :, 0] = np.arange(N_EP)[:, None]
    ag[:, :, 1] = np.arange(T + 1)[None, :]
    return EpisodeBatch(
        o=rng.standard_normal((N_EP, T + 1, 3)).astype(np.float32), ag=ag,
        g=np.full((N_EP, T, 2), 100.0, dtype=np.float32),
        u=rng.standard_normal((N_EP, T, 2)).astype(np.float32),
    )


def test_relabelled_goals_come_from_the_same_episode_at_a_later_step():
    batch = _episodes()
    tr = sample_her_transitions(batch, N_EP, 5000, np.random.default_rng(1), _reward, replay_k=4)
    relabelled = tr.goal_t >= 0
    assert np.array_equal(tr.g[relabelled, 0], tr.episode[relabelled])
    assert np.array_equal(tr.g[relabelled, 1], tr.goal_t[relabelled])
    assert np.all(tr.goal_t[relabelled] >= tr.t[relabelled] + 1)
    assert np.all(tr.goal_t[relabelled] <= T)
    assert np.all(tr.g[~relabelled] == 100.0)


def test_every_future_index_is_reachable_including_the_last():
    batch = _episodes()
    tr = sample_her_transitions(batch, N_EP, 20000, np.random.default_rng(2), _reward, replay_k=4)
    at_zero = (tr.t == 0) & (tr.goal_t >= 0)
    assert set(np.unique(tr.goal_t[at_zero])) == set(range(1, T + 1))


@pytest.mark.parametrize(("k", "fraction"), [(4, 0.8), (1, 0.5), (0, 0.0)])
def test_relabelled_fraction_is_one_minus_one_over_one_plus_k(k, fraction):
    tr = sample_her_transitions(_episodes(), N_EP, 20000, np.random.default_rng(3), _reward, replay_k=k)
    assert abs(np.mean(tr.goal_t >= 0) - fraction) < 0.01


def test_no_relabelling_strategy_keeps_goals():
    tr = sample_her_transitions(_episodes(), N_EP, 500, np.random.default_rng(3), _reward, 4, GoalSelection.NONE)
    assert np.all(tr.goal_t == -1)


def test_rewards_are_compute_reward_of_next_achieved_goal():
    batch = _episodes()
    tr = sample_her_transitions(batch, N_EP, 2000, np.random.default_rng(4), _reward, replay_k=4)
    assert np.array_equal(tr.ag2, batch.ag[tr.episode, tr.t + 1])
    assert np.array_equal(tr.o2, batch.o[tr.episode, tr.t + 1])
    assert np.array_equal(tr.r, _reward(tr.ag2, tr.g, None))
    # A goal taken from index t+1 is the achieved goal itself: reward 0.
    assert np.all(tr.r[tr.goal_t == tr.t + 1] == 0.0)
    assert np.all(tr.r[tr.goal_t == -1] == -1.0)


def test_buffer_appends_then_overwrites_random_slots():
    buffer = ReplayBuffer(capacity_transitions=4 * T, horizon=T, dims={"o": 3, "g": 2, "u": 2})
    rng = np.random.default_rng(0)
    batch = _episodes()
    buffer.store(EpisodeBatch(batch.o[:3], batch.ag[:3], batch.g[:3], batch.u[:3]), rng)
    assert buffer.size == 3
    buffer.store(EpisodeBatch(batch.o[3:5], batch.ag[3:5], batch.g[3:5], batch.u[3:5]), rng)
    assert buffer.size == 4
    # Slot 3 got episode 3; episode 4 overwrote one of the first three slots.
    assert np.array_equal(buffer.data.ag[3], batch.ag[3])
    assert sum(np.array_equal(buffer.data.ag[i], batch.ag[4]) for i in range(3)) == 1
    tr = buffer.sample(100, rng, _reward, replay_k=4)
    assert tr.episode.max() < 4


def test_sampling_is_deterministic_for_a_seed():
    a = sample_her_transitions(_episodes(), N_EP, 300, np.random.default_rng(9), _reward, 4)
    b = sample_her_transitions(_episodes(), N_EP, 300, np.random.default_rng(9), _reward, 4)
    assert np.array_equal(a.g, b.g) and np.array_equal(a.t, b.t)
