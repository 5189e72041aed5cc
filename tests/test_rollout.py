"""baselines' behaviour policy: random_eps uniform actions, otherwise clipped Gaussian noise."""

import numpy as np

from gaher.rollout import explore


def test_random_eps_zero_and_noise_zero_is_the_policy():
    actions = np.array([[0.2, -0.4], [0.9, 1.0]])
    out = explore(actions, 1.0, random_eps=0.0, noise_eps=0.0, rng=np.random.default_rng(0))
    assert np.array_equal(out, actions)


def test_random_eps_one_gives_uniform_actions_unrelated_to_the_policy():
    actions = np.full((20000, 2), 0.9)
    out = explore(actions, 2.0, random_eps=1.0, noise_eps=0.0, rng=np.random.default_rng(1))
    assert out.min() >= -2.0 and out.max() <= 2.0
    assert abs(out.mean()) < 0.03
    # Uniform on [-2, 2]: each quarter of the range holds a quarter of the samples.
    counts = np.histogram(out, bins=4, range=(-2, 2))[0] / out.size
    assert np.all(np.abs(counts - 0.25) < 0.01)


def test_noise_is_gaussian_scaled_by_max_u_and_clipped():
    actions = np.zeros((20000, 1))
    out = explore(actions, 2.0, random_eps=0.0, noise_eps=0.2, rng=np.random.default_rng(2))
    assert abs(out.std() - 0.4) < 0.01
    edge = explore(np.full((1000, 1), 1.99), 2.0, 0.0, 0.5, np.random.default_rng(3))
    assert edge.max() == 2.0


def test_random_eps_replaces_whole_actions_with_its_probability():
    actions = np.full((20000, 3), 0.5)
    out = explore(actions, 1.0, random_eps=0.3, noise_eps=0.0, rng=np.random.default_rng(4))
    replaced = np.any(out != 0.5, axis=1)
    assert abs(replaced.mean() - 0.3) < 0.01
    assert np.all(np.all(out[replaced] != 0.5, axis=1))
