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
    # "module:function" returning a fresh, unwrapped GoalEnv when called with ``factory_args``;
    # imported lazily so that robosuite is only loaded when a Door task is asked for.
    factory: str
    factory_args: tuple[str, ...]
    horizon: int
    # baselines' default n_cycles for the task (FetchReach uses 10, the rest 50).
    n_cycles: int
    # Arguments for the training episodes' envs where they differ from the test envs' (a training-only
    # start-state mixture, say); None: the same env for both.
    train_factory_args: tuple[str, ...] | None = None
    # The env's own version where the task is ours (recorded in run.json); empty for library envs.
    env_version: str = ""

    def make(self, training: bool = False) -> gym.Env:
        """A fresh env; ``training`` picks the training episodes' variant where the task has one."""
        module_name, func_name = self.factory.split(":")
        args = self.train_factory_args if training and self.train_factory_args is not None else self.factory_args
        return getattr(importlib.import_module(module_name), func_name)(*args)


_FETCH = "gaher.envs.fetch:make_fetch_env"
_DOOR = "gaher.envs.door:make_door_env"


TASKS: dict[str, TaskSpec] = {
    spec.name: spec
    for spec in (
        TaskSpec("FetchReach-v4", _FETCH, ("FetchReach-v4",), horizon=50, n_cycles=10),
        TaskSpec("FetchPush-v4", _FETCH, ("FetchPush-v4",), horizon=50, n_cycles=50),
        TaskSpec("FetchSlide-v4", _FETCH, ("FetchSlide-v4",), horizon=50, n_cycles=50),
        TaskSpec("FetchPickAndPlace-v4", _FETCH, ("FetchPickAndPlace-v4",), horizon=50, n_cycles=50),
        # env_version 1: robosuite's OSC_POSE controller at every physics substep (until 2026-12-15);
        # 2: the gripper on a mocap weld, MuJoCo stepped directly (docs/door.md).
        TaskSpec(
            "DoorOpening-v0", _DOOR, ("test",), horizon=50, n_cycles=50, train_factory_args=("train",),
            env_version="2",
        ),
    )
}


def get_task(name: str) -> TaskSpec:
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task {name!r}; choose one of: {', '.join(TASKS)}") from None
