"""Environments of our own. Importing this package registers them with gymnasium (robosuite stays unloaded).

``gym.make("gaher.envs:DoorOpening-v0")`` imports and registers in one go and gives the test episodes'
env; the trainer instead builds raw envs through the task registry (``get_task("DoorOpening-v0").make()``,
``make(training=True)`` for the training episodes' variant).
"""

import gymnasium as gym

from gaher.tasks import get_task

gym.register(
    id="DoorOpening-v0",
    entry_point="gaher.envs.door:make_door_env",
    max_episode_steps=get_task("DoorOpening-v0").horizon,
)
