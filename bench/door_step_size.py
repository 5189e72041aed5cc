"""How far one DoorOpening-v0 step moves the gripper: mean displacement over the first 20 steps of
4 seeded episodes, under a constant full action along x and under uniformly random actions.

Runs against any version of the env (it uses only DoorOpeningEnv and OBS), so the version-1
figure comes from a checkout of d5f2a95 through PYTHONPATH:

    python bench/door_step_size.py
    PYTHONPATH=/path/to/checkout-of-d5f2a95/src python bench/door_step_size.py
"""

from __future__ import annotations

import numpy as np

from gaher.envs.door import OBS, DoorOpeningEnv


def main() -> None:
    env = DoorOpeningEnv()
    rng = np.random.default_rng(0)
    for name, action in (("constant +x (1, 0, 0)", lambda: np.array([1.0, 0.0, 0.0, -1.0])),
                         ("uniform random", lambda: rng.uniform(-1.0, 1.0, 4))):
        moves = []
        for episode in range(4):
            eef = env.reset(seed=episode)[0]["observation"][OBS["eef_pos"]]
            for _ in range(20):
                after = env.step(action())[0]["observation"][OBS["eef_pos"]]
                moves.append(np.linalg.norm(after - eef))
                eef = after
        print(f"{name}: mean gripper displacement per step {np.mean(moves):.4f} m")
    env.close()


if __name__ == "__main__":
    main()
