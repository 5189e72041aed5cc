"""Peak resident memory of one `gaher train` process per task and worker count.

The shipped configs' memory requests (`resources.train.mem_mb`, `resources.train_per_task`) are set
from these peaks with a margin, and tests/test_workflow_config.py holds every shipped request above
them. The peak comes at the start, while the envs are built (DoorOpening's robosuite envs dominate);
the replay buffer then grows by ``buffer_kb_per_episode`` per stored episode (7.1 kB on FetchPush: 145 MB
over a 50-epoch 4-worker run of 20,000 episodes).

    python bench/peak_rss.py --workers 1 4 --out bench/results/peak_rss.csv

Each measurement is one training of 1 epoch of 1 cycle in a fresh process, which reports its own
``ru_maxrss`` (resource.getrusage): only that process is counted.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

TASKS = ("FetchReach-v4", "FetchPush-v4", "FetchSlide-v4", "FetchPickAndPlace-v4", "DoorOpening-v0")


_CHILD = """
import resource, sys
from gaher.cli import main
rc = main(sys.argv[1:])
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
sys.exit(rc)
"""


def peak_mb(task: str, workers: int) -> float:
    """The ru_maxrss (kB on Linux) that one fresh training process reports of itself, in MB."""
    with tempfile.TemporaryDirectory() as out:
        done = subprocess.run([sys.executable, "-c", _CHILD, "train", "--task", task, "--workers", str(workers),
                               "--epochs", "1", "--n-cycles", "1", "--checkpoint-every", "0", "--out", out],
                              check=True, capture_output=True, text=True)
    return int(done.stdout.split()[-1]) / 1024


def episode_kb(task: str) -> float:
    """Replay-buffer memory of one stored episode: o and ag for T + 1 steps, g and u for T, float32."""
    from gaher.tasks import get_task

    spec = get_task(task)
    env = spec.make()
    obs = env.reset(seed=0)[0]
    o, g, u = obs["observation"].size, obs["desired_goal"].size, env.action_space.shape[0]
    env.close()
    return 4 * ((o + g) * (spec.horizon + 1) + (g + u) * spec.horizon) / 1000


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tasks", nargs="+", default=list(TASKS))
    parser.add_argument("--workers", nargs="+", type=int, default=[1, 4])
    parser.add_argument("--out", type=Path, default=Path("bench/results/peak_rss.csv"))
    args = parser.parse_args()
    rows = []
    date = datetime.date.today().isoformat()
    for task in args.tasks:
        for workers in args.workers:
            mb = peak_mb(task, workers)
            rows.append({"task": task, "workers": workers, "peak_mb": round(mb, 1),
                         "buffer_kb_per_episode": round(episode_kb(task), 2),
                         "machine": platform.processor() or platform.machine(), "date": date})
            print(f"{task} workers {workers}: {mb:.0f} MB", file=sys.stderr)
    with open(args.out, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
