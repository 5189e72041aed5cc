"""A bit-flipping GoalEnv (Andrychowicz et al. 2017), continuous actions: bit i flips where action_i > 0.

The HER paper's own toy: with n bits and a random target, a random policy almost never sees the
target, so only hindsight relabelling gives DDPG a reward to learn from. Used by the tests only.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

N_BITS = 6


class BitFlipEnv(gym.Env):
    def __init__(self, n_bits: int = N_BITS) -> None:
        self.n_bits = n_bits
        box = gym.spaces.Box(0.0, 1.0, (n_bits,), dtype=np.float32)
        self.observation_space = gym.spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n_bits,), dtype=np.float32)
        self._state = np.zeros(n_bits, dtype=np.float32)
        self._goal = np.zeros(n_bits, dtype=np.float32)

    def _obs(self) -> dict[str, np.ndarray]:
        return {"observation": self._state.copy(), "achieved_goal": self._state.copy(),
                "desired_goal": self._goal.copy()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._state = self.np_random.integers(0, 2, self.n_bits).astype(np.float32)
        self._goal = self.np_random.integers(0, 2, self.n_bits).astype(np.float32)
        return self._obs(), {}

    def step(self, action):
        flip = np.asarray(action) > 0
        self._state[flip] = 1.0 - self._state[flip]
        obs = self._obs()
        reward = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], None))
        return obs, reward, False, False, {"is_success": float(reward == 0.0)}

    def compute_reward(self, achieved_goal, desired_goal, info):
        return -np.any(np.asarray(achieved_goal) != np.asarray(desired_goal), axis=-1).astype(np.float32)


def make_env() -> BitFlipEnv:
    return BitFlipEnv()
