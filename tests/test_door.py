"""DoorOpening-v0: the GoalEnv contract the trainer relies on, and that the task can be solved in T steps.

One env for the whole module: building robosuite's Door costs seconds.
"""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from gaher.envs.door import (
    ANGLE_TOLERANCE,
    GRIPPER_ORIENTATION,
    HORIZON,
    OBS,
    OBS_DIM,
    DoorOpeningEnv,
)
from gaher.tasks import get_task


@pytest.fixture(scope="module")
def env():
    env = get_task("DoorOpening-v0").make()
    yield env
    env.close()


class ScriptedOpener:
    """Hand-written policy: stop in front of the handle, move the open fingers around the bar,
    close them, then pull the handle along its arc to theta*, at most 1.5 cm per step (faster
    pulls slip out of the fingers on some seeds). Reads only the observation."""

    def __init__(self) -> None:
        self.phase, self.closed_steps = "approach", 0

    def __call__(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        o = obs["observation"]
        eef, handle, anchor = o[OBS["eef_pos"]], o[OBS["handle_pos"]], o[OBS["hinge_anchor"]]
        grip = -1.0
        if self.phase == "approach":
            target = handle + np.array([0.0, 0.07, 0.0])
            if np.linalg.norm(eef - target) < 0.015:
                self.phase = "insert"
        elif self.phase == "insert":
            target = handle + np.array([0.0, -0.01, 0.0])
            if np.linalg.norm(eef - target) < 0.012:
                self.phase = "close"
        elif self.phase == "close":
            target, grip = handle, 1.0
            self.closed_steps += 1
            if self.closed_steps > 5:
                self.phase = "pull"
        else:
            # The hinge axis is vertical: rotate the handle about it by the remaining angle.
            turn = obs["desired_goal"][3] - o[OBS["hinge_angle"]][0]
            c, s = np.cos(turn), np.sin(turn)
            r = handle - anchor
            target = anchor + np.array([c * r[0] - s * r[1], s * r[0] + c * r[1], r[2]])
            return np.append(np.clip(20.0 * (target - eef), -0.3, 0.3), 1.0)
        return np.append(np.clip(20.0 * (target - eef), -1.0, 1.0), grip)


def _rotation_deg(env: DoorOpeningEnv) -> float:
    site = env.robosuite_env.robots[0].eef_site_id["right"]
    current = env.robosuite_env.sim.data.site_xmat[site].reshape(3, 3)
    cos = (np.trace(GRIPPER_ORIENTATION.T @ current) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))


def test_import_registers_without_loading_robosuite_and_construction_is_quiet():
    code = (
        "import sys, gymnasium as gym, gaher.envs.door\n"
        "assert 'robosuite' not in sys.modules\n"
        f"assert gym.spec('DoorOpening-v0').max_episode_steps == {HORIZON}\n"
        "env = gaher.envs.door.make_door_env(); env.reset(seed=0); env.step(env.action_space.sample())\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout + result.stderr == ""


def test_spaces_and_horizon_match_the_task_registry(env):
    assert isinstance(env, DoorOpeningEnv)
    assert env.horizon == HORIZON == get_task("DoorOpening-v0").horizon
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
    assert env.observation_space["observation"].shape == (OBS_DIM,)
    assert env.observation_space["achieved_goal"].shape == env.observation_space["desired_goal"].shape == (4,)


def test_passes_gymnasium_env_checker(env):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # Unbounded observations are Fetch's convention too; render modes: there are none.
        warnings.filterwarnings("ignore", message=".*observation space (minimum|maximum) value is -?infinity")
        warnings.filterwarnings("ignore", message=".*Not able to test alternative render modes")
        check_env(env)


def test_same_seed_same_start_and_same_trajectory(env):
    actions = np.random.default_rng(0).uniform(-1, 1, size=(10, 4))

    def run(seed: int) -> list[np.ndarray]:
        obs, _ = env.reset(seed=seed)
        frames = [np.concatenate([obs["observation"], obs["desired_goal"]])]
        for action in actions:
            obs, *_ = env.step(action)
            frames.append(np.concatenate([obs["observation"], obs["desired_goal"]]))
        return frames

    first, again = run(3), run(3)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(run(4)[0], first[0])

    # Unseeded resets continue the seeded generators deterministically.
    env.reset(seed=5)
    follow_up = env.reset()[0]["observation"]
    env.reset(seed=5)
    np.testing.assert_array_equal(env.reset()[0]["observation"], follow_up)


def test_truncates_at_the_horizon_and_never_terminates(env):
    env.reset(seed=1)
    for t in range(1, HORIZON + 1):
        _, _, terminated, truncated, info = env.step(np.zeros(4))
        assert not terminated
        assert truncated == (t == HORIZON)
        assert info["is_success"] in (0.0, 1.0)


def test_scripted_opener_succeeds_and_compute_reward_matches_step(env):
    obs, _ = env.reset(seed=7)
    policy = ScriptedOpener()
    achieved, desired, rewards, successes, rotations = [], [], [], [], []
    for _ in range(HORIZON):
        obs, reward, _, _, info = env.step(policy(obs))
        achieved.append(obs["achieved_goal"])
        desired.append(obs["desired_goal"])
        rewards.append(reward)
        successes.append(info["is_success"])
        rotations.append(_rotation_deg(env))
    assert successes[-1] == 1.0 and rewards[-1] == 0.0
    assert 0.0 < np.mean(successes) < 1.0  # both rewards occur in the recorded episode
    assert max(rotations) < 5.0  # the orientation hold keeps the hand square to the door

    achieved, desired = np.array(achieved), np.array(desired)
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, None), rewards)
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, {}), np.array(successes) - 1.0)
    # Relabelled goals (HER): the batch call agrees with one call per pair.
    relabelled = achieved[np.random.default_rng(1).permutation(HORIZON)]
    batch = env.compute_reward(achieved, relabelled, None)
    assert batch.shape == (HORIZON,)
    assert list(batch) == [float(env.compute_reward(a, g, None)) for a, g in zip(achieved, relabelled, strict=True)]


def test_door_at_the_goal_angle_with_the_gripper_at_the_handle_is_success(env):
    obs, _ = env.reset(seed=11)
    goal_angle = obs["desired_goal"][3]
    sim = env.robosuite_env.sim
    sim.data.qpos[env.robosuite_env.hinge_qpos_addr] = goal_angle
    sim.forward()

    # The door alone is not the goal: the gripper must also hold the handle.
    obs, reward, _, _, info = env.step(np.zeros(4))
    assert abs(obs["achieved_goal"][3] - goal_angle) < ANGLE_TOLERANCE / 10
    assert info["is_success"] == 0.0 and reward == -1.0

    for _ in range(40):  # bring the open gripper just in front of the (opened) handle
        o = obs["observation"]
        target = o[OBS["handle_pos"]] + np.array([0.0, 0.03, 0.0])
        obs, reward, _, _, info = env.step(np.append(np.clip(20.0 * (target - o[OBS["eef_pos"]]), -1, 1), -1))
    assert abs(obs["achieved_goal"][3] - goal_angle) < ANGLE_TOLERANCE / 10
    assert info["is_success"] == 1.0 and reward == 0.0
    assert env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info) == 0.0
