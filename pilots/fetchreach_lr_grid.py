"""Which learning rates learn FetchReach-v4 within the GA study's cap: a Q_lr x pi_lr grid.

Each cell is one training with the GA study's settings (config/ga_study/: 1 worker, 5 cycles per
epoch, capped at 15 epochs, stopping at the first epoch with test success >= 0.85, training seed
0, baselines' other parameters); it prints epochs to 0.85 per cell. The share of the paper's
[0, 1] x [0, 1] range that learns decides whether a GA of a few dozen trainings can find a learner
at all. Raw logs go to ``--out``/q<Q>_pi<P>/; ``--table-only`` rebuilds the table from them.

    python pilots/fetchreach_lr_grid.py --q-lrs 0.001 0.01 0.1 1 --pi-lrs 0.001 0.01 0.1 1
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

DEFAULT_OUT = Path("results/pilots/fetchreach_lr_grid")
GRID = (0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0)


def cell_dir(out: Path, q_lr: float, pi_lr: float) -> Path:
    return out / f"q{q_lr:g}_pi{pi_lr:g}"


def table(out: Path, q_lrs: list[float], pi_lrs: list[float]) -> str:
    """Rows Q_lr, columns pi_lr: epochs to 0.85, '-' for never within the cap, blank if not run."""
    lines = ["| Q_lr \\ pi_lr | " + " | ".join(f"{p:g}" for p in pi_lrs) + " |",
             "| --- |" + " ---: |" * len(pi_lrs)]
    for q_lr in q_lrs:
        cells = []
        for pi_lr in pi_lrs:
            path = cell_dir(out, q_lr, pi_lr) / "run.json"
            if not path.is_file():
                cells.append("")
                continue
            record = json.loads(path.read_text())
            cells.append(str(record["epochs_to_threshold"]) if record["epochs_to_threshold"] else "-")
        lines.append(f"| {q_lr:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--q-lrs", type=float, nargs="+", default=list(GRID))
    parser.add_argument("--pi-lrs", type=float, nargs="+", default=list(GRID))
    parser.add_argument("--epochs", type=int, default=15)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--table-only", action="store_true")
    args = parser.parse_args()
    if not args.table_only:
        from gaher.config import TrainConfig
        from gaher.trainer import train

        print(f"load average before: {os.getloadavg()[0]:.2f}")
        for q_lr in args.q_lrs:
            for pi_lr in args.pi_lrs:
                cfg = TrainConfig(task="FetchReach-v4", seed=0, epochs=args.epochs, stop_at=0.85, n_cycles=5,
                                  q_lr=q_lr, pi_lr=pi_lr)
                record = train(cfg, cell_dir(args.out, q_lr, pi_lr), log=lambda _: None)
                print(f"Q_lr {q_lr:g} pi_lr {pi_lr:g}: epochs to 0.85 {record.epochs_to_threshold}, "
                      f"{record.wall_s:.0f} s", flush=True)
        print(f"load average after: {os.getloadavg()[0]:.2f}")
    print(table(args.out, sorted(set(args.q_lrs)), sorted(set(args.pi_lrs))))


if __name__ == "__main__":
    main()
