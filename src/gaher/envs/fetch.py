"""The Fetch tasks of gymnasium-robotics (v4, MuJoCo), with a faster read of the robot's joints.

``make_fetch_env`` returns the raw (unwrapped) env: the trainer counts the horizon itself. Its
``_utils`` are gymnasium-robotics' ``mujoco_utils`` with the joint addresses looked up once.
"""

from __future__ import annotations

import contextlib
import io

import gymnasium as gym


class FastFetchUtils:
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
        env._utils = FastFetchUtils(env._utils, env.model, env._model_names.joint_names)
    return env
