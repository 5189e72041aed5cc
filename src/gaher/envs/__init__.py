"""Environments of our own. Importing this package registers them with gymnasium (robosuite stays unloaded).

``gym.make("gaher.envs:DoorOpening-v0")`` imports and registers in one go; the trainer instead builds
the raw env through the task registry (``get_task("DoorOpening-v0").make()``).
"""

import gymnasium as gym

from gaher.tasks import get_task

gym.register(
    id="DoorOpening-v0",
    entry_point="gaher.envs.door:DoorOpeningEnv",
    max_episode_steps=get_task("DoorOpening-v0").horizon,
)
