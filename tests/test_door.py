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
    DESIGNS,
    DOOR_MOVED,
    GRIPPER_ORIENTATION,
    HORIZON,
    OBS,
    OBS_DIM,
    TARGET_ANGLES,
    DoorOpeningEnv,
    make_door_env,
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


def _play(env: DoorOpeningEnv, policy, seed: int | None = None) -> dict:
    """One episode's diagnostics (the module's env also plays other tests' episodes: dropped first)."""
    env.pop_episode_stats()
    obs, _ = env.reset(seed=seed)
    for _ in range(HORIZON):
        obs, *_ = env.step(policy(obs))
    (stats,) = env.pop_episode_stats()
    return stats


@pytest.mark.parametrize("seed", range(5))
def test_scripted_opener_opens_the_door_on_every_seed_and_the_diagnostics_say_so(env, seed):
    stats = _play(env, ScriptedOpener(), seed)
    assert stats["success"] and stats["door_moved"]
    assert stats["final_distance"] < 0.05 and stats["final_hinge"] > TARGET_ANGLES[0] - ANGLE_TOLERANCE
    assert stats["group"] == "standard"


def test_door_moved_is_false_when_nothing_touches_the_door(env):
    stats = _play(env, lambda obs: np.array([0.0, 0.0, 0.0, -1.0]), seed=2)
    assert not stats["door_moved"] and not stats["success"]
    assert abs(stats["final_hinge"]) < DOOR_MOVED
    assert stats["final_distance"] > 0.1  # the standard start is 16 cm in front of the handle
    assert env.pop_episode_stats() == []  # popped once


def test_door_moved_compares_the_hinge_travel_with_its_threshold(env):
    """The door set open mid-episode, just below and just above DOOR_MOVED, then left alone."""
    for angle, moved in ((DOOR_MOVED - 0.01, False), (DOOR_MOVED + 0.01, True)):
        env.pop_episode_stats()
        env.reset(seed=4)
        for t in range(HORIZON):
            if t == 10:
                sim = env.robosuite_env.sim
                sim.data.qpos[env.robosuite_env.hinge_qpos_addr] = angle
                sim.forward()
            env.step(np.array([0.0, 0.0, 0.0, -1.0]))
        (stats,) = env.pop_episode_stats()
        assert stats["door_moved"] == moved, (angle, stats)
        assert stats["final_hinge"] == pytest.approx(angle, abs=1e-3)


@pytest.fixture(scope="module")
def grasp_start_envs():
    train_env, test_env = make_door_env("train", "grasp_start"), make_door_env("test", "grasp_start")
    yield train_env, test_env
    train_env.close()
    test_env.close()


def test_grasp_start_mixture_has_its_fraction_in_training_and_never_in_tests(grasp_start_envs):
    train_env, test_env = grasp_start_envs
    assert DESIGNS["grasp_start"][0]["start_mixture"] == {"grasped": 0.5}
    train_env.reset(seed=0)
    starts = [train_env.reset()[1]["start"] for _ in range(200)]
    # 200 draws of probability 0.5: 100 +- 3.5 standard deviations.
    assert 65 <= starts.count("grasped") <= 135 and set(starts) == {"grasped", "standard"}
    test_env.reset(seed=0)
    assert {test_env.reset()[1]["start"] for _ in range(50)} == {"standard"}


def test_grasped_start_holds_the_bar_with_the_door_closed_and_is_seeded(grasp_start_envs):
    train_env, _ = grasp_start_envs

    def grasped_start(seed: int) -> dict[str, np.ndarray]:
        obs, info = train_env.reset(seed=seed)
        while info["start"] != "grasped":
            obs, info = train_env.reset()
        return obs

    obs = grasped_start(3)
    o = obs["observation"]
    assert np.linalg.norm(o[OBS["eef_rel_handle"]]) < 0.02
    assert abs(o[OBS["hinge_angle"]][0]) < DOOR_MOVED
    assert o[OBS["gripper_qpos"]][0] < 0.03  # fingers closed on the 4 cm bar, not fully open (0.04)
    np.testing.assert_array_equal(grasped_start(3)["observation"], o)
    train_env.pop_episode_stats()

    # From the grasp, the opener's pull alone opens the door.
    obs = grasped_start(3)
    opener = ScriptedOpener()
    opener.phase = "pull"
    for _ in range(HORIZON):
        obs, _, _, _, info = train_env.step(opener(obs))
    assert info["is_success"] == 1.0
    stats = train_env.pop_episode_stats()[-1]
    assert stats["group"] == "grasped" and stats["door_moved"]


def test_goal_curriculum_draws_training_goals_below_the_test_range_only_in_training():
    train_env, test_env = make_door_env("train", "goal_curriculum"), make_door_env("test", "goal_curriculum")
    train_env.reset(seed=0)
    test_env.reset(seed=0)
    train_goals = np.array([train_env.reset()[0]["desired_goal"][3] for _ in range(100)])
    test_goals = np.array([test_env.reset()[0]["desired_goal"][3] for _ in range(100)])
    assert train_goals.min() < TARGET_ANGLES[0] <= test_goals.min() and test_goals.max() <= TARGET_ANGLES[1]
    assert train_goals.min() >= 0.0 and train_goals.max() <= TARGET_ANGLES[1]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"start_mixture": {"grapsed": 0.5}}, "start_mixture"),
        ({"start_mixture": {"grasped": 0.7, "at_handle": 0.5}}, "start_mixture"),
        ({"goal_angles": (0.3, 0.1)}, "goal_angles"),
    ],
)
def test_bad_design_arguments_are_refused_naming_them(kwargs, message):
    with pytest.raises(ValueError, match=message):
        DoorOpeningEnv(**kwargs)


def test_unknown_design_or_role_is_refused_naming_the_choices():
    with pytest.raises(ValueError, match=r"unknown door design 'grasp'.*grasp_start"):
        make_door_env("train", "grasp")
    with pytest.raises(ValueError, match="role"):
        make_door_env("training")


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
