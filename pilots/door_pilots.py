"""Pilot trainings of DoorOpening-v0's candidate designs (gaher.envs.door.DESIGNS), and their table.

Each design trains with baselines' original parameters and the paper's 4 workers, 50 cycles per
epoch, for ``--epochs`` epochs (``--stop`` ends a run at the first epoch with test success >= 0.85);
the raw logs (progress.csv, run.json, episode_stats.csv) go to ``--out``/<design>_seed<seed>.
The table (printed, and kept as ``--out``/pilots.md) and the curves (``--out``/curves.png: test
success and the share of test episodes that moved the door, per epoch) read only those logs, so
``--table-only`` rebuilds both without training.

    python pilots/door_pilots.py --designs grasp_start handle_start --epochs 10
    python pilots/door_pilots.py --designs grasp_start --seeds 0 1 2 --epochs 50 --stop
    python pilots/door_pilots.py --table-only
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
from pathlib import Path

from gaher.atomic import write_text_atomic
from gaher.config import TrainConfig
from gaher.envs.door import DESIGNS, DOOR_MOVED
from gaher.tasks import TASKS, get_task

DEFAULT_OUT = Path("results/pilots/door_pilots")


def register_design(design: str) -> str:
    """A task name that trains DoorOpening-v0 under ``design`` (for this process only)."""
    name = f"DoorOpening-v0[{design}]"
    TASKS[name] = dataclasses.replace(
        get_task("DoorOpening-v0"), name=name, factory_args=("test", design), train_factory_args=("train", design)
    )
    return name


def run_dir(out: Path, design: str, seed: int) -> Path:
    return out / f"{design}_seed{seed}"


def _read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def table(out: Path) -> str:
    """One row per pilot run: test success by epoch, epochs to 0.85, and the last epoch's diagnostics."""
    lines = [
        "| design | seed | epochs | test success by epoch | epochs to 0.85 | door moved, train (by start) "
        "| door moved, test | test final distance to handle (m) | test final hinge (rad) | wall s |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for run in sorted(p for p in out.iterdir() if (p / "run.json").is_file()):
        record = json.loads((run / "run.json").read_text())
        progress = _read_csv(run / "progress.csv")
        stats = _read_csv(run / "episode_stats.csv")
        last = progress[-1]["epoch"]
        train_rows = [r for r in stats if r["epoch"] == last and r["split"] == "train"]
        test_all = next(r for r in stats if r["epoch"] == last and r["split"] == "test" and r["group"] == "all")
        moved_train = "; ".join(f"{r['group']} {float(r['door_moved']):.2f}" for r in train_rows)
        curve = " ".join(f"{float(r['test/success_rate']):.2f}" for r in progress)
        design, seed = run.name.rsplit("_seed", 1)
        lines.append(
            f"| {design} | {seed} | {last} | {curve} | {record['epochs_to_threshold'] or 'not reached'} "
            f"| {moved_train} | {float(test_all['door_moved']):.2f} | {float(test_all['final_distance']):.3f} "
            f"| {float(test_all['final_hinge']):.3f} | {record['wall_s']:.0f} |"
        )
    return "\n".join(lines) + "\n"


def plot_curves(out: Path) -> None:
    """Test success and test door-moved share per epoch, one line per run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gaher.analysis.plots import save_figure

    fig, (success_ax, moved_ax) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    for run in sorted(p for p in out.iterdir() if (p / "run.json").is_file()):
        progress = _read_csv(run / "progress.csv")
        moved = [r for r in _read_csv(run / "episode_stats.csv") if r["split"] == "test" and r["group"] == "all"]
        epochs = [int(r["epoch"]) for r in progress]
        success_ax.plot(epochs, [float(r["test/success_rate"]) for r in progress], marker=".", label=run.name)
        moved_ax.plot([int(r["epoch"]) for r in moved], [float(r["door_moved"]) for r in moved], marker=".")
    success_ax.axhline(0.85, color="grey", linestyle=":", linewidth=1)
    success_ax.set(xlabel="epoch (4 workers x 50 cycles = 20,000 env steps)", ylabel="test success rate",
                   ylim=(-0.02, 1.02))
    moved_ax.set(xlabel="epoch", ylabel=f"test episodes that moved the door > {DOOR_MOVED} rad", ylim=(-0.02, 1.02))
    success_ax.legend(fontsize=7)
    fig.suptitle("DoorOpening-v0 (version 2) pilots: original parameters, seed per run")
    save_figure(fig, [out / "curves.png"])
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--designs", nargs="+", default=[], choices=list(DESIGNS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--epochs", type=int, default=10)
    parser.add_argument("--workers", type=int, default=4)
    parser.add_argument("--stop", action="store_true", help="stop each run at the first epoch >= 0.85")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--table-only", action="store_true", help="rebuild the table from the raw logs")
    args = parser.parse_args()
    if not args.table_only:
        from gaher.trainer import train  # torch only when training

        print(f"load average before: {os.getloadavg()[0]:.2f}")
        for design in args.designs:
            for seed in args.seeds:
                cfg = TrainConfig(task=register_design(design), seed=seed, epochs=args.epochs,
                                  workers=args.workers, stop_at=0.85, stop=args.stop)
                train(cfg, run_dir(args.out, design, seed))
        print(f"load average after: {os.getloadavg()[0]:.2f}")
    text = table(args.out)
    write_text_atomic(args.out / "pilots.md", text)
    plot_curves(args.out)
    print(text)


if __name__ == "__main__":
    main()
