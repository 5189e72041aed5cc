"""Epochs for baselines' original parameters to reach 0.85 test success on FetchReach-v4, per seed.

Usage: python pilots/fetchreach_seeds.py [--seeds 0 1 2] [--epochs 5] [--out results/pilots/fetchreach_seeds]
Each run is the trainer's default (1 worker, n_cycles 10, fp32, 1 thread); its raw logs are kept.
"""

from __future__ import annotations

import argparse
import platform
from pathlib import Path

from gaher.config import TrainConfig
from gaher.trainer import train


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--epochs", type=int, default=5)
    parser.add_argument("--precision", default="fp32")
    parser.add_argument("--out", type=Path, default=Path("results/pilots/fetchreach_seeds"))
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, precision {args.precision}")
    print("| seed | epochs to 0.85 | env steps to 0.85 | final test success | wall s |")
    print("| --- | --- | --- | --- | --- |")
    for seed in args.seeds:
        cfg = TrainConfig(task="FetchReach-v4", seed=seed, epochs=args.epochs, stop_at=0.85,
                          precision=args.precision)
        record = train(cfg, args.out / f"{args.precision}_seed{seed}", log=lambda _: None)
        print(f"| {seed} | {record.epochs_to_threshold} | {record.env_steps_to_threshold} | "
              f"{record.final_test_success:.2f} | {record.wall_s:.1f} |", flush=True)


if __name__ == "__main__":
    main()
