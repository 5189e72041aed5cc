"""Episode collection over a list of environments, stepped in lock-step.

One call plays one episode in each environment: the W baselines workers times their
rollout_batch_size episodes. Exploration is baselines': with probability random_eps a whole action
is drawn uniformly from [-max_u, max_u]; otherwise pi(s) + N(0, (noise_eps * max_u)^2), clipped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from gaher.checkpoint import generator_state, set_generator_state
from gaher.her import EpisodeBatch

Policy = Callable[[np.ndarray, np.ndarray], torch.Tensor]


@dataclass
class RolloutResult:
    episodes: EpisodeBatch
    success: np.ndarray  # bool: info["is_success"] at each episode's last step
    q_sum: float  # sum of Q(s, a) over all steps, when asked for
    steps: int


def explore(
    actions: np.ndarray, max_u: float, random_eps: float, noise_eps: float, rng: np.random.Generator
) -> np.ndarray:
    """baselines' behaviour policy applied to deterministic actions of shape (n, dim_u)."""
    noisy = actions + noise_eps * max_u * rng.standard_normal(actions.shape)
    noisy = np.clip(noisy, -max_u, max_u)
    random_actions = rng.uniform(-max_u, max_u, actions.shape)
    take_random = rng.binomial(1, random_eps, (actions.shape[0], 1))
    return noisy + take_random * (random_actions - noisy)


def env_streams(env: Any) -> dict[str, np.random.Generator]:
    """The generators an env's next episode depends on: its ``np_random``, or what its
    ``rng_streams()`` names where it has more (DoorOpening also has robosuite's). Every other part of
    a Fetch or Door env's state is rebuilt by its reset (MuJoCo's mj_resetData), so these streams
    are all that carries over from one episode to the next."""
    streams = getattr(env, "rng_streams", None)
    return streams() if streams is not None else {"np_random": env.np_random}


class RolloutWorker:
    def __init__(self, envs: list, horizon: int, max_u: float) -> None:
        self.envs = envs
        self.horizon = horizon
        self.max_u = max_u
        self._seeds: list[int] | None = None

    def seed(self, seeds: list[int]) -> None:
        """Seeds for the first reset of each env; later resets continue each env's own RNG."""
        self._seeds = list(seeds)

    def state(self) -> dict[str, Any]:
        """The seeds still to be used, or (after the first episode) each env's random streams."""
        if self._seeds is not None:
            return {"seeds": list(self._seeds), "envs": None}
        return {"seeds": None, "envs": [{name: generator_state(rng) for name, rng in env_streams(env).items()}
                                        for env in self.envs]}

    def load_state(self, state: dict[str, Any]) -> None:
        self._seeds = None if state["seeds"] is None else list(state["seeds"])
        if state["envs"] is not None:
            for env, saved in zip(self.envs, state["envs"], strict=True):
                streams = env_streams(env)
                if set(streams) != set(saved):
                    raise ValueError(f"the checkpoint has env streams {sorted(saved)}, the env {sorted(streams)}")
                for name, rng in streams.items():
                    set_generator_state(rng, saved[name])

    def _reset(self) -> list[dict]:
        seeds = self._seeds or [None] * len(self.envs)
        self._seeds = None
        return [env.reset(seed=seed)[0] for env, seed in zip(self.envs, seeds, strict=True)]

    def generate(
        self,
        act: Policy,
        q_value: Callable[[np.ndarray, np.ndarray, np.ndarray], torch.Tensor] | None = None,
        exploration: tuple[float, float, np.random.Generator] | None = None,
    ) -> RolloutResult:
        """Play one episode per env; ``exploration`` = (random_eps, noise_eps, rng), None to test."""
        n, horizon = len(self.envs), self.horizon
        first = self._reset()
        dim_o, dim_g = first[0]["observation"].size, first[0]["desired_goal"].size
        dim_u = self.envs[0].action_space.shape[0]
        o = np.empty((n, horizon + 1, dim_o), dtype=np.float32)
        ag = np.empty((n, horizon + 1, dim_g), dtype=np.float32)
        g = np.empty((n, horizon, dim_g), dtype=np.float32)
        u = np.empty((n, horizon, dim_u), dtype=np.float32)
        o[:, 0] = [obs["observation"] for obs in first]
        ag[:, 0] = [obs["achieved_goal"] for obs in first]
        goal = np.stack([obs["desired_goal"] for obs in first]).astype(np.float32)
        success = np.zeros(n, dtype=bool)
        q_sum = 0.0
        for t in range(horizon):
            g[:, t] = goal
            actions = act(o[:, t], goal).numpy()
            if q_value is not None:
                q_sum += float(q_value(o[:, t], goal, actions).sum())
            if exploration is not None:
                actions = explore(actions, self.max_u, *exploration)
            u[:, t] = actions
            for i, env in enumerate(self.envs):
                obs, _, _, _, info = env.step(u[i, t].astype(np.float64))
                o[i, t + 1] = obs["observation"]
                ag[i, t + 1] = obs["achieved_goal"]
                if t == horizon - 1:
                    success[i] = bool(info["is_success"])
        return RolloutResult(EpisodeBatch(o=o, ag=ag, g=g, u=u), success, q_sum, n * horizon)
