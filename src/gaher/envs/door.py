"""DoorOpening-v0: robosuite's Door, opened by a Panda arm, as a goal-conditioned GoalEnv.

The goal is "hold the handle with the door at angle theta*": achieved goal = (gripper position
relative to the handle, hinge angle), desired goal = (0, 0, 0, theta*). The gripper part gives
HER relabelling something to learn from before the door has ever moved; docs/door.md explains
this and every other choice (tolerances, latch, T, control frequency, action, observation, and
the mocap weld that drives the gripper, as in the Fetch tasks).

robosuite is imported on first construction only, so importing this module (and registering the
task) stays cheap for the Fetch tasks.
"""

from __future__ import annotations

import contextlib
import io
import logging
import xml.etree.ElementTree as ET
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
"""Actions per second: robosuite's default."""

SUBSTEPS: int = 25
"""Physics steps of robosuite's 2 ms per action (1 / CONTROL_FREQ s)."""

MAX_STEP: float = 0.05
"""Gripper displacement (m) per step at action 1, Fetch's scale."""

MOCAP_SITE = "gaher_gripper_target"
"""The mocap body's site, welded to robosuite's grip site: moving it moves the gripper."""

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


def _mocap_xml(xml: str, grip_site: str, robot_prefixes: tuple[str, ...]) -> str:
    """robosuite's Door model with a mocap body welded to the grip site and the robot's gravity compensated.

    This is how the Fetch tasks drive their gripper (a weld with Fetch's solref and solimp): the
    constraint solver moves the arm, so no controller runs at the physics substeps. Gravity
    compensation stands in for the OSC controller's, so the arm does not hang on the weld.
    """
    root = ET.fromstring(xml)
    target = ET.SubElement(root.find("worldbody"), "body", name=MOCAP_SITE, mocap="true")
    ET.SubElement(target, "site", name=MOCAP_SITE, size="0.005", rgba="0 0 0 0")
    equality = root.find("equality")
    if equality is None:
        equality = ET.SubElement(root, "equality")
    ET.SubElement(
        equality, "weld", site1=MOCAP_SITE, site2=grip_site, solref="0.02 1", solimp="0.9 0.95 0.001"
    )
    for body in root.iter("body"):
        if body.get("name", "").startswith(robot_prefixes):
            body.set("gravcomp", "1")
    return ET.tostring(root, encoding="unicode")


def goal_reached(achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
    """Whether each goal is met: gripper at the handle and hinge at theta*; works on (..., 4) arrays."""
    achieved_goal, desired_goal = np.asarray(achieved_goal), np.asarray(desired_goal)
    distance = np.linalg.norm(achieved_goal[..., :3] - desired_goal[..., :3], axis=-1)
    angle_error = np.abs(achieved_goal[..., 3] - desired_goal[..., 3])
    return (distance < POSITION_TOLERANCE) & (angle_error < ANGLE_TOLERANCE)


START_STATES: tuple[str, ...] = ("standard", "at_handle", "grasped")
"""Where an episode can start: robosuite's reset with our arm pose (16 cm in front of the handle),
the handle bar between the open fingers, or the bar held by the closed fingers."""

DOOR_MOVED: float = 0.05
"""An episode moved the door if the hinge got this far (rad) from its start: the diagnostics' measure."""


class DoorOpeningEnv(GoalEnv):
    """Open robosuite's Door (no latch) to a sampled angle while holding its handle.

    Action: 4-D in [-1, 1], like Fetch: gripper displacement (x, y, z; 1 = 5 cm per step, through a
    mocap weld at a fixed orientation) and gripper open (-1) / close (+1). Episodes are truncated
    (never terminated) after ``horizon`` steps.

    ``start_mixture`` gives the probability of each non-standard start state (the rest start
    standard) and ``goal_angles`` the range of theta*; the defaults are the task's, the others
    serve training-only variants (docs/door.md, pilots/door_pilots.py). Each finished episode's
    diagnostics (did the door move, where did it end) are kept for ``pop_episode_stats``.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": []}

    def __init__(
        self,
        horizon: int = HORIZON,
        start_mixture: dict[str, float] | None = None,
        goal_angles: tuple[float, float] = TARGET_ANGLES,
    ) -> None:
        self.start_mixture = dict(start_mixture or {})
        unknown = set(self.start_mixture) - set(START_STATES[1:])
        if unknown or sum(self.start_mixture.values()) > 1.0 or min(self.start_mixture.values(), default=0) < 0:
            raise ValueError(
                f"start_mixture must map some of {START_STATES[1:]} to probabilities summing to at most 1, "
                f"got {start_mixture}"
            )
        if not 0.0 <= goal_angles[0] <= goal_angles[1]:
            raise ValueError(f"goal_angles must be an increasing pair of angles >= 0, got {goal_angles}")
        self.goal_angles = goal_angles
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
        robot = env.robots[0]
        robot.init_qpos = np.array(INIT_QPOS)
        gripper = robot.gripper["right"]
        grip_site = env.sim.model.site_id2name(robot.eef_site_id["right"])
        prefixes = (robot.robot_model.naming_prefix, gripper.naming_prefix)
        env.reset_from_xml_string(_mocap_xml(env.model.get_xml(), grip_site, prefixes))
        # Observations are read straight from the sim: robosuite's observables would only add cost.
        for name in env.observation_names:
            env.modify_observable(name, "enabled", False)

        model = env.sim.model
        self._model, self._data = model._model, env.sim.data._data
        self._eef_site = robot.eef_site_id["right"]
        self._mocap = int(self._model.body_mocapid[model.body_name2id(MOCAP_SITE)])
        self._mocap_quat = np.empty(4)
        mujoco.mju_mat2Quat(self._mocap_quat, GRIPPER_ORIENTATION.ravel())
        self._handle_site = env.door_handle_site_id
        self._hinge_joint = model.joint_name2id(env.door.joints[0])
        self._hinge_qpos = env.hinge_qpos_addr
        self._hinge_qvel = int(model.jnt_dofadr[self._hinge_joint])
        fingers = [model.joint_name2id(name) for name in gripper.joints]
        self._gripper_qpos = model.jnt_qposadr[fingers]
        self._gripper_qvel = model.jnt_dofadr[fingers]
        # Finger position actuators: ctrl = open_ctrl * (1 - a) / 2, fully open at a = -1, shut at +1.
        self._finger_actuators = np.array([model.actuator_name2id(name) for name in gripper.actuators])
        ranges = self._model.actuator_ctrlrange[self._finger_actuators]
        self._open_ctrl = np.where(np.abs(ranges[:, 1]) > np.abs(ranges[:, 0]), ranges[:, 1], ranges[:, 0])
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
        self.start = START_STATES[0]
        self._start_hinge = self._max_hinge_travel = 0.0
        self._episode_stats: list[dict[str, Any]] = []

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Place the door and the arm (robosuite's randomisation), pick the start state, sample theta*.

        A seed reseeds both this env's generator and robosuite's (which places the door and adds
        the joint noise); unseeded resets continue both, so a seeded run is reproducible throughout.
        The info dict names the start state.
        """
        super().reset(seed=seed)
        if seed is not None:
            # Set in place: robosuite's placement sampler holds the same Generator object.
            sim_seed = int(self.np_random.integers(2**63))
            self.robosuite_env.rng.bit_generator.state = np.random.default_rng(sim_seed).bit_generator.state
        self.robosuite_env.reset()
        data = self._data
        data.ctrl[:] = 0.0
        data.mocap_pos[self._mocap] = data.site_xpos[self._eef_site]
        data.mocap_quat[self._mocap] = self._mocap_quat
        self.start = START_STATES[0]
        if self.start_mixture:
            draw, cumulative = self.np_random.random(), 0.0
            for state, probability in self.start_mixture.items():
                cumulative += probability
                if draw < cumulative:
                    self.start = state
                    break
        self._drive_to_start(self.start)
        self._steps = 0
        self._desired_goal = np.array([0.0, 0.0, 0.0, self.np_random.uniform(*self.goal_angles)])
        self._start_hinge = float(data.qpos[self._hinge_qpos])
        self._max_hinge_travel = 0.0
        return self._get_obs(), {"start": self.start}

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Apply one 4-D action for 1/CONTROL_FREQ s; sparse reward -1 until the goal is met, then 0."""
        self._apply(np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0))
        self._steps += 1
        obs = self._get_obs()
        success = bool(goal_reached(obs["achieved_goal"], self._desired_goal))
        hinge = float(obs["achieved_goal"][3])
        self._max_hinge_travel = max(self._max_hinge_travel, abs(hinge - self._start_hinge))
        truncated = self._steps >= self.horizon
        if truncated:
            goal_angle = float(self._desired_goal[3])
            easy_goal = goal_angle < TARGET_ANGLES[0]
            self._episode_stats.append({
                "group": f"{self.start}, theta* < {TARGET_ANGLES[0]}" if easy_goal else self.start,
                "goal_angle": goal_angle,
                "door_moved": self._max_hinge_travel > DOOR_MOVED,
                "final_distance": float(np.linalg.norm(obs["achieved_goal"][:3])), "final_hinge": hinge,
                "success": success,
            })
        info = {"is_success": float(success)}
        reward = float(self.compute_reward(obs["achieved_goal"], self._desired_goal, info))
        return obs, reward, False, truncated, info

    def rng_streams(self) -> dict[str, np.random.Generator]:
        """The generators the next reset draws from: this env's and robosuite's (door placement,
        joint noise); a checkpoint saves both (gaher.rollout.env_streams)."""
        return {"np_random": self.np_random, "robosuite": self.robosuite_env.rng}

    def pop_episode_stats(self) -> list[dict[str, Any]]:
        """Diagnostics of the episodes finished since the last call: group (the start state, marked
        where theta* is below the test range), goal angle, whether the door moved more than
        DOOR_MOVED, final gripper-to-handle distance and hinge angle, success."""
        stats, self._episode_stats = self._episode_stats, []
        return stats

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

    def _apply(self, action: np.ndarray) -> None:
        """Fetch's step: the weld target moves by MAX_STEP x action from where the gripper is; the
        finger actuators get their position targets; MuJoCo steps SUBSTEPS times."""
        data = self._data
        data.mocap_pos[self._mocap] = data.site_xpos[self._eef_site] + MAX_STEP * action[:3]
        data.ctrl[self._finger_actuators] = self._open_ctrl * (1.0 - action[3]) / 2.0
        mujoco.mj_step(self._model, data, nstep=SUBSTEPS)

    def _drive_to_start(self, start: str) -> None:
        """Bring the gripper to a non-standard start state with straight-line moves (not episode
        steps): 7 cm in front of the bar, then around it, fingers open; closed for 'grasped'."""
        if start == START_STATES[0]:
            return
        handle = self._data.site_xpos[self._handle_site]
        for offset, steps in ((np.array([0.0, 0.07, 0.0]), 6), (np.array([0.0, -0.01, 0.0]), 4)):
            for _ in range(steps):
                error = handle + offset - self._data.site_xpos[self._eef_site]
                self._apply(np.append(np.clip(error / MAX_STEP, -1.0, 1.0), -1.0))
        if start == "grasped":
            for _ in range(4):
                self._apply(np.array([0.0, 0.0, 0.0, 1.0]))

    def _get_obs(self) -> dict[str, np.ndarray]:
        data = self._data
        eef = data.site_xpos[self._eef_site]
        handle = data.site_xpos[self._handle_site]
        hinge = data.qpos[self._hinge_qpos]
        mujoco.mj_objectVelocity(self._model, data, mujoco.mjtObj.mjOBJ_SITE, self._eef_site, self._velocity, 0)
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


DESIGNS: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {
    "plain": ({}, {}),
    "grasp_start": ({"start_mixture": {"grasped": 0.5}}, {}),
    "goal_curriculum": ({"goal_angles": (0.0, TARGET_ANGLES[1])}, {}),
    "handle_start": ({"start_mixture": {"at_handle": 1.0}}, {"start_mixture": {"at_handle": 1.0}}),
}
"""The pilots' designs (docs/door.md): keyword arguments of the training envs and of the test envs.
plain: today's task for both; grasp_start: half of the training episodes start with the bar grasped
(the HER paper's pick-and-place recipe), tests start standard; goal_curriculum: training theta*
from [0, 0.4], tests [0.2, 0.4]; handle_start: every episode starts with the bar between the open
fingers (a narrower task)."""

DESIGN: str = "plain"
"""The design DoorOpening-v0 uses."""


def make_door_env(role: str = "test", design: str = DESIGN) -> gym.Env:
    """The task registry's factory: a fresh, unwrapped env for training or test episodes of a design."""
    if design not in DESIGNS:
        raise ValueError(f"unknown door design {design!r}; choose one of: {', '.join(DESIGNS)}")
    if role not in ("train", "test"):
        raise ValueError(f"role must be 'train' or 'test', got {role!r}")
    train_kwargs, test_kwargs = DESIGNS[design]
    return DoorOpeningEnv(**(train_kwargs if role == "train" else test_kwargs))
