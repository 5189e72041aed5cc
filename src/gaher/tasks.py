"""Task registry: what the trainer needs to know about each goal-conditioned task.

Every task is a gymnasium-robotics style GoalEnv: dict observations with ``observation``,
``achieved_goal`` and ``desired_goal``; a vectorised ``compute_reward(achieved, desired, info)``;
``info["is_success"]``; a symmetric Box action space. Episodes last exactly ``horizon`` steps.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

import gymnasium as gym


@dataclass(frozen=True)
class TaskSpec:
    name: str
    # "module:function" returning a fresh, unwrapped GoalEnv; imported lazily so that
    # robosuite is only loaded when a Door task is asked for.
    factory: str
    horizon: int
    # baselines' default n_cycles for the task (FetchReach uses 10, the rest 50).
    n_cycles: int

    def make(self) -> gym.Env:
        module_name, func_name = self.factory.split(":")
        return getattr(importlib.import_module(module_name), func_name)()


def _fetch_factory(env_id: str) -> str:
    return f"gaher.tasks:make_{env_id.split('-')[0].lower()}"


def _make_fetch(env_id: str) -> gym.Env:
    import gymnasium_robotics  # noqa: F401  (registers the Fetch environments)

    # The TimeLimit/OrderEnforcing/checker wrappers add per-step overhead; the trainer counts
    # the horizon itself, so it steps the raw environment.
    return gym.make(env_id).unwrapped


def make_fetchreach() -> gym.Env:
    return _make_fetch("FetchReach-v4")


def make_fetchpush() -> gym.Env:
    return _make_fetch("FetchPush-v4")


def make_fetchslide() -> gym.Env:
    return _make_fetch("FetchSlide-v4")


def make_fetchpickandplace() -> gym.Env:
    return _make_fetch("FetchPickAndPlace-v4")


TASKS: dict[str, TaskSpec] = {
    spec.name: spec
    for spec in (
        TaskSpec("FetchReach-v4", _fetch_factory("FetchReach-v4"), horizon=50, n_cycles=10),
        TaskSpec("FetchPush-v4", _fetch_factory("FetchPush-v4"), horizon=50, n_cycles=50),
        TaskSpec("FetchSlide-v4", _fetch_factory("FetchSlide-v4"), horizon=50, n_cycles=50),
        TaskSpec("FetchPickAndPlace-v4", _fetch_factory("FetchPickAndPlace-v4"), horizon=50, n_cycles=50),
        TaskSpec("DoorOpening-v0", "gaher.envs.door:make_door_env", horizon=100, n_cycles=50),
    )
}


def get_task(name: str) -> TaskSpec:
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task {name!r}; choose one of: {', '.join(TASKS)}") from None
