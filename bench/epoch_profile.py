"""Where the time of a 4-worker FetchPush epoch goes: physics, acting, sampling, updates, tests.

Usage: python bench/epoch_profile.py [--precisions fp32 bf16] [--cycles 5] [--repeats 3] [--workers 4]

One thread. Each repeat builds a Trainer (FetchPush-v4, the given workers, baselines' settings), plays
one untimed warm-up cycle, then times ``--cycles`` cycles phase by phase and one test (n_test_rollouts
x workers x 2 episodes), and scales the cycle phases to baselines' 50 cycles per epoch. Printed: the
median over repeats of each phase in seconds per epoch, and the share of env stepping (MuJoCo and
gymnasium-robotics' Python around it) in the whole epoch. Precisions alternate within a repeat.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import torch

from gaher.config import TrainConfig
from gaher.trainer import Trainer

PHASES = ("env.step", "act", "rollout other", "store+normalise", "sample", "inputs", "update", "targets", "test")


def _timed_steps(trainer: Trainer, clock: dict[str, float]) -> None:
    """Count the time spent inside every env.step (training and test envs)."""
    for env in trainer.train_worker.envs + trainer.test_worker.envs:
        step = env.step

        def timed(action, step=step):
            start = time.perf_counter()
            out = step(action)
            clock["env.step"] += time.perf_counter() - start
            return out

        env.step = timed


def profile_once(precision: str, workers: int, cycles: int, seed: int) -> dict[str, float]:
    cfg = TrainConfig(task="FetchPush-v4", workers=workers, precision=precision, seed=seed)
    trainer = Trainer(cfg)
    clock = dict.fromkeys(PHASES, 0.0)
    _timed_steps(trainer, clock)
    act = trainer.act

    def timed_act(o, g):
        start = time.perf_counter()
        out = act(o, g)
        clock["act"] += time.perf_counter() - start
        return out

    def tick(name: str, start: float) -> float:
        now = time.perf_counter()
        clock[name] += now - start
        return now

    for cycle in range(cycles + 1):
        if cycle == 1:  # the first cycle warms up (allocations, first products); untimed
            clock.update(dict.fromkeys(PHASES, 0.0))
        t = time.perf_counter()
        before = clock["env.step"] + clock["act"]
        result = trainer.train_worker.generate(timed_act, exploration=(cfg.random_eps, cfg.noise_eps,
                                                                        trainer.explore_rng))
        t = tick("rollout other", t)
        clock["rollout other"] -= clock["env.step"] + clock["act"] - before
        trainer.buffer.store(result.episodes, trainer.replay_rng)
        trainer._update_normalizers(result.episodes)
        t = tick("store+normalise", t)
        for _ in range(cfg.n_batches):
            batch = trainer.buffer.sample(cfg.workers * cfg.batch_size, trainer.replay_rng, trainer.reward_fn,
                                          cfg.replay_k)
            t = tick("sample", t)
            inputs, inputs2 = trainer._inputs(batch.o, batch.g), trainer._inputs(batch.o2, batch.g)
            t = tick("inputs", t)
            stats = trainer.agent.update(inputs, inputs2, torch.from_numpy(batch.u), torch.from_numpy(batch.r))
            float(stats.critic_loss)
            t = tick("update", t)
        trainer.agent.update_targets()
        tick("targets", t)
    per_epoch = {name: value * 50 / cycles for name, value in clock.items()}
    steps_before = clock["env.step"]
    start = time.perf_counter()
    trainer.test()
    test_s = time.perf_counter() - start
    per_epoch["test"] = test_s
    per_epoch["env.step"] += clock["env.step"] - steps_before  # the test episodes' physics
    per_epoch["test"] -= clock["env.step"] - steps_before
    return per_epoch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--precisions", nargs="+", default=["fp32", "bf16"], choices=["fp32", "bf16"])
    parser.add_argument("--workers", type=int, default=4)
    parser.add_argument("--cycles", type=int, default=5, help="timed cycles per repeat (scaled to 50)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {platform.processor() or platform.machine()}, torch {torch.__version__}, "
          f"load {os.getloadavg()[0]:.2f} at start")
    runs: dict[str, list[dict[str, float]]] = {p: [] for p in args.precisions}
    for repeat in range(args.repeats):
        order = args.precisions if repeat % 2 == 0 else list(reversed(args.precisions))
        for precision in order:
            runs[precision].append(profile_once(precision, args.workers, args.cycles, seed=repeat))
            total = sum(runs[precision][-1].values())
            print(f"repeat {repeat} {precision}: {total:.1f} s per epoch  load {os.getloadavg()[0]:.2f}", flush=True)
    print(f"\nFetchPush-v4, {args.workers} workers, s per epoch (50 cycles + test), median of {args.repeats}")
    print("| phase | " + " | ".join(args.precisions) + " |")
    print("| --- | " + " | ".join("---:" for _ in args.precisions) + " |")
    medians = {p: {name: statistics.median(r[name] for r in runs[p]) for name in PHASES} for p in args.precisions}
    for name in PHASES:
        print(f"| {name} | " + " | ".join(f"{medians[p][name]:.2f}" for p in args.precisions) + " |")
    totals = {p: statistics.median(sum(r.values()) for r in runs[p]) for p in args.precisions}
    print("| **epoch** | " + " | ".join(f"**{totals[p]:.1f}**" for p in args.precisions) + " |")
    print("| env stepping share | " + " | ".join(
        f"{100 * medians[p]['env.step'] / totals[p]:.0f}%" for p in args.precisions) + " |")


if __name__ == "__main__":
    main()
