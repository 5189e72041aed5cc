"""How often baselines' exploration moves the door, from each start state of DoorOpening-v0.

Exploration as in training (gaher.rollout.explore, random_eps 0.3, noise_eps 0.2) around the zero
action, which stands for an untrained policy's output; per start state, the share of episodes in
which the hinge moved more than DOOR_MOVED, the median final gripper-to-handle distance and the
largest final hinge angle. This is what decides whether HER ever sees an opened door.

    python pilots/door_exploration.py [--episodes 40] [--seed 0]
"""

from __future__ import annotations

import argparse

import numpy as np

from gaher.envs.door import DOOR_MOVED, HORIZON, START_STATES, DoorOpeningEnv
from gaher.rollout import explore


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    print(f"| start state | episodes in which the door moved > {DOOR_MOVED} rad | median final distance to "
          "the handle (m) | largest final hinge (rad) | successes |")
    print("| --- | --- | --- | --- | --- |")
    for start in START_STATES:
        env = DoorOpeningEnv(start_mixture=None if start == START_STATES[0] else {start: 1.0})
        rng = np.random.default_rng(args.seed)
        env.reset(seed=args.seed)
        for _ in range(args.episodes):
            env.reset()
            for _ in range(HORIZON):
                env.step(explore(np.zeros((1, 4)), 1.0, 0.3, 0.2, rng)[0])
        stats = env.pop_episode_stats()
        env.close()
        print(f"| {start} | {sum(s['door_moved'] for s in stats)} of {len(stats)} "
              f"| {np.median([s['final_distance'] for s in stats]):.3f} "
              f"| {max(s['final_hinge'] for s in stats):.3f} | {sum(s['success'] for s in stats)} |")


if __name__ == "__main__":
    main()
