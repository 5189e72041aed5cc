"""DoorOpening-v0: robosuite's Door, opened by a Panda arm, as a goal-conditioned GoalEnv.

The goal is "hold the handle with the door at angle theta*": achieved goal = (gripper position
relative to the handle, hinge angle), desired goal = (0, 0, 0, theta*). The gripper part gives
HER relabelling something to learn from before the door has ever moved; docs/door.md explains
this and every other choice (tolerances, latch, T, control frequency, action, observation).

robosuite is imported on first construction only, so importing this module (and registering the
task) stays cheap for the Fetch tasks.
"""

from __future__ import annotations

import contextlib
import io
import logging
from types import ModuleType
from typing import Any, ClassVar

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from gaher.tasks import get_task

with contextlib.redirect_stderr(io.StringIO()):
    # gymnasium_robotics' import prints a notice about Adroit reward versions (as in gaher.tasks).
    from gymnasium_robotics.core import GoalEnv

HORIZON: int = get_task("DoorOpening-v0").horizon
"""Steps per episode; the task registry owns it so that trainer and env agree."""

CONTROL_FREQ: int = 20
"""Actions per second: robosuite's default, 25 physics steps of 2 ms per action."""

TARGET_ANGLES: tuple[float, float] = (0.2, 0.4)
"""theta* is uniform in this range (rad). The hinge's range is [0, 0.4]; robosuite calls > 0.3 open."""

ANGLE_TOLERANCE: float = 0.05
"""|hinge - theta*| below this (rad, about 1.6 cm of handle travel) counts as at the goal angle."""

POSITION_TOLERANCE: float = 0.05
"""Gripper within this distance (m) of the handle counts as holding it: Fetch's distance_threshold."""

INIT_QPOS: tuple[float, ...] = (0.6958, 0.5368, -0.3978, -2.3367, -1.1774, 1.6464, 2.0032)
"""Panda joint angles at reset (before robosuite's 0.02 rad noise): the gripper 16 cm in front of the
closed door's handle, pointing at the door (-y) with its fingers opening vertically. Solved once by
damped least-squares IK; robosuite's default top-down pose cannot reach the handle (the hand hits
the door panel before the fingers reach the bar)."""

GRIPPER_ORIENTATION: np.ndarray = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])
"""World orientation of the grip site that the env holds throughout (columns: site x, y, z axes).
The site's z axis (approach) is world -y, its x axis (finger opening) world -z."""

_OBSERVATION_FIELDS: tuple[tuple[str, int], ...] = (
    ("eef_pos", 3),
    ("eef_vel", 3),
    ("gripper_qpos", 2),
    ("gripper_qvel", 2),
    ("handle_pos", 3),
    ("eef_rel_handle", 3),
    ("hinge_angle", 1),
    ("hinge_vel", 1),
    ("hinge_anchor", 3),
)


def _field_slices(fields: tuple[tuple[str, int], ...]) -> dict[str, slice]:
    slices, start = {}, 0
    for name, size in fields:
        slices[name] = slice(start, start + size)
        start += size
    return slices


OBS: dict[str, slice] = _field_slices(_OBSERVATION_FIELDS)
"""Where each quantity sits in ``obs["observation"]`` (positions in m, velocities per second, world frame)."""

OBS_DIM: int = sum(size for _, size in _OBSERVATION_FIELDS)
GOAL_DIM: int = 4

_ROBOSUITE_LOGGER = "robosuite_logs"


def _errors_only(record: logging.LogRecord) -> bool:
    return record.levelno >= logging.ERROR


def _import_robosuite() -> ModuleType:
    """Import robosuite without its import-time warnings.

    Importing it logs that there is no private macro file, no robosuite_models and no mink IK; none
    matters to Door with a Panda arm. Its logger is set up during the import, so a filter on that
    logger is the only clean hook. Afterwards INFO lines (controller config paths) are dropped too.
    """
    logger = logging.getLogger(_ROBOSUITE_LOGGER)
    logger.addFilter(_errors_only)
    try:
        import robosuite
    finally:
        logger.removeFilter(_errors_only)
    logger.setLevel(logging.WARNING)
    return robosuite


def goal_reached(achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
    """Whether each goal is met: gripper at the handle and hinge at theta*; works on (..., 4) arrays."""
    achieved_goal, desired_goal = np.asarray(achieved_goal), np.asarray(desired_goal)
    distance = np.linalg.norm(achieved_goal[..., :3] - desired_goal[..., :3], axis=-1)
    angle_error = np.abs(achieved_goal[..., 3] - desired_goal[..., 3])
    return (distance < POSITION_TOLERANCE) & (angle_error < ANGLE_TOLERANCE)


class DoorOpeningEnv(GoalEnv):
    """Open robosuite's Door (no latch) to a sampled angle while holding its handle.

    Action: 4-D in [-1, 1], like Fetch: gripper displacement (x, y, z; 1 = 5 cm per step, through
    robosuite's OSC_POSE controller) and gripper open (-1) / close (+1). The env itself drives the
    controller's rotation inputs to hold ``GRIPPER_ORIENTATION``, so contacts cannot twist the hand.
    Episodes are truncated (never terminated) after ``horizon`` steps.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": []}

    def __init__(self, horizon: int = HORIZON) -> None:
        robosuite = _import_robosuite()
        # Renderers and cameras off; a soft reset (sim.reset, not a rebuilt model); ignore_done
        # because this class owns the horizon, as truncation.
        self.robosuite_env = robosuite.make(
            "Door",
            robots="Panda",
            use_latch=False,
            use_camera_obs=False,
            use_object_obs=False,
            has_renderer=False,
            has_offscreen_renderer=False,
            hard_reset=False,
            ignore_done=True,
            horizon=horizon,
            control_freq=CONTROL_FREQ,
            reward_shaping=False,
        )
        env = self.robosuite_env
        # Observations are read straight from the sim: robosuite's observables would only add cost.
        for name in env.observation_names:
            env.modify_observable(name, "enabled", False)
        robot = env.robots[0]
        robot.init_qpos = np.array(INIT_QPOS)
        arm = robot.part_controllers["right"]
        if arm.name_suffix != "POSE":  # the action layout below assumes the Panda default, OSC_POSE
            raise RuntimeError(f"expected robosuite's OSC_POSE arm controller, got {type(arm).__name__}")
        self._rotation_scale = np.asarray(arm.output_max[3:6], dtype=np.float64)

        model = env.sim.model
        self._eef_site = robot.eef_site_id["right"]
        self._handle_site = env.door_handle_site_id
        self._hinge_joint = model.joint_name2id(env.door.joints[0])
        self._hinge_qpos = env.hinge_qpos_addr
        self._hinge_qvel = int(model.jnt_dofadr[self._hinge_joint])
        fingers = [model.joint_name2id(name) for name in robot.gripper["right"].joints]
        self._gripper_qpos = model.jnt_qposadr[fingers]
        self._gripper_qvel = model.jnt_dofadr[fingers]
        self._velocity = np.zeros(6)

        self.horizon = horizon
        self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.observation_space = spaces.Dict(
            {
                "observation": spaces.Box(-np.inf, np.inf, shape=(OBS_DIM,), dtype=np.float64),
                "achieved_goal": spaces.Box(-np.inf, np.inf, shape=(GOAL_DIM,), dtype=np.float64),
                "desired_goal": spaces.Box(-np.inf, np.inf, shape=(GOAL_DIM,), dtype=np.float64),
            }
        )
        self._steps = 0
        self._desired_goal = np.zeros(GOAL_DIM)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Place the door and the arm (robosuite's randomisation) and sample theta*.

        A seed reseeds both this env's generator and robosuite's (which places the door and adds
        the joint noise); unseeded resets continue both, so a seeded run is reproducible throughout.
        """
        super().reset(seed=seed)
        if seed is not None:
            # Set in place: robosuite's placement sampler holds the same Generator object.
            sim_seed = int(self.np_random.integers(2**63))
            self.robosuite_env.rng.bit_generator.state = np.random.default_rng(sim_seed).bit_generator.state
        self.robosuite_env.reset()
        self._steps = 0
        self._desired_goal = np.array([0.0, 0.0, 0.0, self.np_random.uniform(*TARGET_ANGLES)])
        return self._get_obs(), {}

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Apply one 4-D action for 1/CONTROL_FREQ s; sparse reward -1 until the goal is met, then 0."""
        action = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        self.robosuite_env.step(np.concatenate([action[:3], self._hold_orientation(), action[3:]]))
        self._steps += 1
        obs = self._get_obs()
        info = {"is_success": float(goal_reached(obs["achieved_goal"], self._desired_goal))}
        reward = float(self.compute_reward(obs["achieved_goal"], self._desired_goal, info))
        return obs, reward, False, self._steps >= self.horizon, info

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> np.ndarray:
        """Fetch's sparse reward, 0 where the goal is met and -1 elsewhere; vectorised over leading axes.

        ``info`` is unused, so HER may pass None or a dict.
        """
        return goal_reached(achieved_goal, desired_goal).astype(np.float32) - np.float32(1.0)

    def compute_terminated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> bool:
        """Never: reaching the goal does not end the episode (as in Fetch)."""
        return False

    def compute_truncated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> bool:
        """Never from the goals; ``step`` truncates on time, at the horizon."""
        return False

    def close(self) -> None:
        self.robosuite_env.close()

    def _hold_orientation(self) -> np.ndarray:
        """OSC_POSE rotation inputs that turn the gripper back to ``GRIPPER_ORIENTATION``.

        robosuite's position-only controller resets its orientation goal to the current one every
        step, so a hand pushed against the door stays twisted (30 degrees after 50 steps of pushing);
        this keeps it within a few degrees. robosuite reads the inputs in the robot's base frame,
        which in Door is aligned with the world frame the error is computed in.
        """
        current = self.robosuite_env.sim.data.site_xmat[self._eef_site].reshape(3, 3)
        quat, rotation = np.empty(4), np.empty(3)
        mujoco.mju_mat2Quat(quat, (GRIPPER_ORIENTATION @ current.T).ravel())
        mujoco.mju_quat2Vel(rotation, quat, 1.0)
        return np.clip(rotation / self._rotation_scale, -1.0, 1.0)

    def _get_obs(self) -> dict[str, np.ndarray]:
        sim = self.robosuite_env.sim
        data = sim.data
        eef = data.site_xpos[self._eef_site]
        handle = data.site_xpos[self._handle_site]
        hinge = data.qpos[self._hinge_qpos]
        mujoco.mj_objectVelocity(
            sim.model._model, data._data, mujoco.mjtObj.mjOBJ_SITE, self._eef_site, self._velocity, 0
        )
        obs = np.empty(OBS_DIM)
        obs[OBS["eef_pos"]] = eef
        obs[OBS["eef_vel"]] = self._velocity[3:]
        obs[OBS["gripper_qpos"]] = data.qpos[self._gripper_qpos]
        obs[OBS["gripper_qvel"]] = data.qvel[self._gripper_qvel]
        obs[OBS["handle_pos"]] = handle
        obs[OBS["eef_rel_handle"]] = eef - handle
        obs[OBS["hinge_angle"]] = hinge
        obs[OBS["hinge_vel"]] = data.qvel[self._hinge_qvel]
        obs[OBS["hinge_anchor"]] = data.xanchor[self._hinge_joint]
        achieved = np.append(eef - handle, hinge)
        return {"observation": obs, "achieved_goal": achieved, "desired_goal": self._desired_goal.copy()}


def make_door_env() -> gym.Env:
    """The task registry's factory: a fresh, unwrapped DoorOpening-v0."""
    return DoorOpeningEnv()
