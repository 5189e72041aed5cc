"""Task registry: what the trainer needs to know about each goal-conditioned task.

Every task is a gymnasium-robotics style GoalEnv: dict observations with ``observation``,
``achieved_goal`` and ``desired_goal``; a vectorised ``compute_reward(achieved, desired, info)``;
``info["is_success"]``; a symmetric Box action space. Episodes last exactly ``horizon`` steps.
"""

from __future__ import annotations

import contextlib
import importlib
import io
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


class _FetchUtils:
    """gymnasium-robotics' mujoco_utils with joint addresses looked up once, not on every step.

    The stock ``robot_get_obs`` looks every robot joint up by name on every step, which costs as
    much as the physics itself; reading precomputed qpos/qvel addresses gives the same arrays
    (tests/test_trainer.py checks equality with the stock environment). ``set_joint_qpos`` on a
    one-dof joint likewise writes its cached address.
    """

    def __init__(self, module, model, joint_names: tuple[str, ...]) -> None:
        import mujoco
        import numpy as np

        self._module = module
        joint_ids = {n: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in joint_names}
        robot_ids = [i for n, i in joint_ids.items() if n.startswith("robot")]
        one_dof = (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)
        if not all(model.jnt_type[i] in one_dof for i in robot_ids):
            raise ValueError("fast joint reads assume hinge or slide robot joints")
        self._qpos_adr = np.array([model.jnt_qposadr[i] for i in robot_ids])
        self._qvel_adr = np.array([model.jnt_dofadr[i] for i in robot_ids])
        self._set_adr = {n: int(model.jnt_qposadr[i]) for n, i in joint_ids.items() if model.jnt_type[i] in one_dof}

    def robot_get_obs(self, model, data, joint_names):
        return data.qpos[self._qpos_adr], data.qvel[self._qvel_adr]

    def set_joint_qpos(self, model, data, name, value):
        # Called twice per step to hold a blocked gripper shut; the name lookup is cached.
        address = self._set_adr.get(name)
        if address is None:
            self._module.set_joint_qpos(model, data, name, value)
        else:
            data.qpos[address] = value

    def __getattr__(self, name: str):
        return getattr(self._module, name)


def make_fetch_env(env_id: str, fast_obs: bool = True) -> gym.Env:
    """A raw Fetch env: the trainer counts the horizon itself, so TimeLimit and checker wrappers go."""
    with contextlib.redirect_stderr(io.StringIO()):
        # Registers the Fetch environments; its import prints a notice about Adroit versions.
        import gymnasium_robotics  # noqa: F401

    env = gym.make(env_id).unwrapped
    if fast_obs:
        env._utils = _FetchUtils(env._utils, env.model, env._model_names.joint_names)
    return env


def _make_fetch(env_id: str) -> gym.Env:
    return make_fetch_env(env_id)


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
        TaskSpec("DoorOpening-v0", "gaher.envs.door:make_door_env", horizon=50, n_cycles=50),
    )
}


def get_task(name: str) -> TaskSpec:
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task {name!r}; choose one of: {', '.join(TASKS)}") from None
