"""Speed of DoorOpening-v0: env steps per second, reset time, construction time.

Steps use uniformly random actions (what exploration does), in episodes of T steps; resets are
timed apart from steps. Each repeat times ``--episodes`` episodes; the median over repeats is the
figure to quote. Construction is timed twice: the first includes importing robosuite and loading
its numba cache (compiled once per machine, on first use), the second is a plain model build.

    python bench/door_speed.py                    # 5 repeats x 10 episodes of T = 50 steps
    python bench/door_speed.py --repeats 3 --episodes 4
    python bench/door_speed.py --profile 1000     # cProfile of 1,000 steps (a reset every T) instead
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from importlib.metadata import version  # noqa: E402

import numpy as np  # noqa: E402

from gaher.envs.door import HORIZON, DoorOpeningEnv  # noqa: E402


def time_episodes(env: DoorOpeningEnv, episodes: int, rng: np.random.Generator) -> tuple[float, float, list[float]]:
    """Steps per wall-clock second and per CPU second over ``episodes`` random-action episodes, and
    each reset's duration (s). CPU time is the figure to trust when other jobs share the cores."""
    wall, cpu, resets = 0.0, 0.0, []
    for _ in range(episodes):
        start = time.perf_counter()
        env.reset()
        resets.append(time.perf_counter() - start)
        actions = rng.uniform(-1.0, 1.0, size=(HORIZON, 4))
        start, start_cpu = time.perf_counter(), time.process_time()
        for action in actions:
            env.step(action)
        wall += time.perf_counter() - start
        cpu += time.process_time() - start_cpu
    steps = episodes * HORIZON
    return steps / wall, steps / cpu, resets


def profile(steps: int, seed: int) -> None:
    """cProfile of ``steps`` uniformly random steps with a reset every T, by own time."""
    import cProfile
    import pstats

    env = DoorOpeningEnv()
    env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(steps, 4))
    profiler = cProfile.Profile()
    profiler.enable()
    for t, action in enumerate(actions):
        if t % HORIZON == 0:
            env.reset()
        env.step(action)
    profiler.disable()
    env.close()
    pstats.Stats(profiler).sort_stats("tottime").print_stats(8)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=10, help="episodes of T steps per repeat")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--profile", type=int, metavar="STEPS", help="print a cProfile of STEPS steps and stop")
    args = parser.parse_args(argv)
    if args.profile:
        profile(args.profile, args.seed)
        return

    start = time.perf_counter()
    env = DoorOpeningEnv()
    first_build = time.perf_counter() - start
    start = time.perf_counter()
    DoorOpeningEnv().close()
    second_build = time.perf_counter() - start

    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}")
    print(f"load average before: {os.getloadavg()[0]:.2f} (other jobs on these cores slow every figure)")
    print(f"robosuite {version('robosuite')}, mujoco {version('mujoco')}, T = {HORIZON}")
    print(f"construction: first {first_build:.2f} s (with robosuite import), second {second_build:.2f} s")

    rng = np.random.default_rng(args.seed)
    env.reset(seed=args.seed)
    time_episodes(env, 1, rng)  # warm-up: first-call allocations, caches
    rates, cpu_rates, resets = [], [], []
    for repeat in range(args.repeats):
        rate, cpu_rate, reset_times = time_episodes(env, args.episodes, rng)
        rates.append(rate)
        cpu_rates.append(cpu_rate)
        resets.extend(reset_times)
        print(f"repeat {repeat + 1}: {rate:.0f} steps/s wall, {cpu_rate:.0f} steps per CPU second")
    env.close()
    print(
        f"steps/s median {statistics.median(rates):.0f} (min {min(rates):.0f}, max {max(rates):.0f}); "
        f"per CPU second median {statistics.median(cpu_rates):.0f}; "
        f"over {args.repeats} repeats x {args.episodes * HORIZON} steps"
    )
    print(f"reset median {1000 * statistics.median(resets):.2f} ms over {len(resets)} resets")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
