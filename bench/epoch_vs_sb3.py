"""Wall time of one baselines HER epoch: gaher's trainer against Stable-Baselines3's DDPG + HER.

One epoch of one baselines worker is 50 cycles x (2 episodes of T = 50 steps, then 40 updates on
batches of 256, then a target update): 5,000 env steps and 2,000 updates. Everything runs on one
thread (torch.set_num_threads(1), OMP/MKL_NUM_THREADS=1).

Variants (all at baselines' settings: 3 x 256 hidden, lr 1e-3, gamma 0.98, polyak 0.95, buffer 1e6,
HER "future" with k = 4, Gaussian action noise 0.2):

* ``ours-fp32`` / ``ours-bf16``: ``gaher.trainer.Trainer``, ``n_cycles`` calls of ``trainer.cycle()``,
  with ``precision="fp32"`` / ``"bf16"``; environments from gaher's factory (fast robot-joint read).
* ``ours-fp32-stockobs``: as ``ours-fp32``, but every Fetch env built with
  ``make_fetch_env(..., fast_obs=False)`` (gymnasium-robotics' own per-step joint lookup), so the
  physics cost is the stock one.
* ``sb3``: ``stable_baselines3.DDPG`` + ``HerReplayBuffer`` on the stock ``gym.make(task)``
  (TimeLimit 50), ``train_freq=(2, "episode")``, ``gradient_steps=40``, ``learning_starts=0``, so that
  each rollout of 2 episodes is followed by 40 gradient steps: 50 rollouts give 2,000 updates.

Timing, the same for every variant: construction (envs, networks, buffer) and one warm-up cycle
(2 episodes + 40 updates) are not timed; then one epoch is timed. Variants alternate within each
repeat (their order rotates from repeat to repeat). The actual env steps and updates of each timed
epoch are counted and printed.

    python bench/epoch_vs_sb3.py                      # both tasks, all variants, 3 repeats
    python bench/epoch_vs_sb3.py --tasks FetchPush-v4 --repeats 1 --variants ours-bf16 sb3
    python bench/epoch_vs_sb3.py --profile ours-fp32 --tasks FetchPush-v4   # cProfile one epoch

stable-baselines3 is a benchmark-only extra (``pip install -e '.[bench]'``), never imported by gaher.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import contextlib  # noqa: E402
import cProfile  # noqa: E402
import datetime  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import pstats  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import asdict, dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import torch  # noqa: E402

TASKS = ("FetchReach-v4", "FetchPush-v4")
OURS = ("ours-fp32", "ours-bf16", "ours-fp32-stockobs")
VARIANTS = (*OURS, "sb3")

# baselines HER's settings (Plappert et al. 2018; baselines/her/experiment/config.py), shared by both implementations.
N_CYCLES = 50
EPISODES_PER_CYCLE = 2
HORIZON = 50
N_BATCHES = 40
BATCH_SIZE = 256
BUFFER_SIZE = 1_000_000
LR = 1e-3
GAMMA = 0.98
POLYAK = 0.95
NOISE_EPS = 0.2
REPLAY_K = 4
HIDDEN = (256, 256, 256)


@dataclass
class Measurement:
    task: str
    variant: str
    repeat: int
    wall_s: float
    cpu_s: float  # CPU time of this process over the timed epoch: less sensitive to a loaded machine
    env_steps: int
    updates: int


def _single_thread() -> None:
    torch.set_num_threads(1)


@contextlib.contextmanager
def _stock_fetch_obs():
    """Build every Fetch env of the trainer with gymnasium-robotics' own joint reads (fast_obs=False)."""
    from gaher import tasks
    from gaher.envs.fetch import make_fetch_env

    original = tasks.TaskSpec.make

    def make(spec):
        if spec.name.startswith("Fetch"):
            return make_fetch_env(spec.name, fast_obs=False)
        return original(spec)

    tasks.TaskSpec.make = make
    try:
        yield
    finally:
        tasks.TaskSpec.make = original


# Each setup builds everything untimed and returns (warm_up, epoch, counters):
# warm_up() runs one cycle, epoch() runs n_cycles cycles, counters() gives (env_steps, updates) so far.
Setup = tuple[Callable[[], None], Callable[[], None], Callable[[], tuple[int, int]]]


def setup_ours(task: str, variant: str, seed: int, n_cycles: int) -> Setup:
    from gaher.config import TrainConfig
    from gaher.trainer import Trainer

    cfg = TrainConfig(
        task=task, seed=seed, n_cycles=n_cycles, n_batches=N_BATCHES, batch_size=BATCH_SIZE,
        rollout_batch_size=EPISODES_PER_CYCLE, buffer_size=BUFFER_SIZE, q_lr=LR, pi_lr=LR, gamma=GAMMA,
        polyak=POLYAK, noise_eps=NOISE_EPS, replay_k=REPLAY_K, hidden=HIDDEN,
        precision="bf16" if variant == "ours-bf16" else "fp32", threads=1,
    )
    stock = _stock_fetch_obs() if variant == "ours-fp32-stockobs" else contextlib.nullcontext()
    with stock:
        trainer = Trainer(cfg)
    if variant == "ours-fp32-stockobs":
        assert not any(type(env._utils).__name__ == "FastFetchUtils" for env in trainer.train_worker.envs)
    steps = [0]

    def one_cycle() -> None:
        success, _, _ = trainer.cycle()
        steps[0] += success.size * trainer.horizon

    def epoch() -> None:
        for _ in range(n_cycles):
            one_cycle()

    return one_cycle, epoch, lambda: (steps[0], trainer.agent.actor_opt.t)


def setup_sb3(task: str, seed: int, n_cycles: int) -> Setup:
    import gymnasium as gym
    import gymnasium_robotics  # noqa: F401  (registers Fetch)
    from stable_baselines3 import DDPG, HerReplayBuffer
    from stable_baselines3.common.noise import NormalActionNoise

    env = gym.make(task)  # stock env: TimeLimit(50), OrderEnforcing, PassiveEnvChecker
    n_u = env.action_space.shape[0]
    model = DDPG(
        "MultiInputPolicy", env,
        learning_rate=LR, buffer_size=BUFFER_SIZE, batch_size=BATCH_SIZE, gamma=GAMMA,
        tau=1.0 - POLYAK,  # SB3's tau is 1 - polyak (and SB3 applies it after every gradient step)
        # learning_starts=0: the policy acts from the first step and every rollout (2 episodes) is
        # followed by gradient_steps updates, as in a baselines cycle (learn() trains when
        # num_timesteps > learning_starts, after each collect_rollouts of train_freq episodes).
        learning_starts=0, train_freq=(EPISODES_PER_CYCLE, "episode"), gradient_steps=N_BATCHES,
        action_noise=NormalActionNoise(np.zeros(n_u), NOISE_EPS * np.ones(n_u)),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": REPLAY_K, "goal_selection_strategy": "future"},
        policy_kwargs={"net_arch": {"pi": list(HIDDEN), "qf": list(HIDDEN)}},
        seed=seed, device="cpu", verbose=0,
    )
    steps_per_cycle = EPISODES_PER_CYCLE * HORIZON

    def warm_up() -> None:
        model.learn(total_timesteps=steps_per_cycle)

    def epoch() -> None:
        model.learn(total_timesteps=n_cycles * steps_per_cycle, reset_num_timesteps=False)

    return warm_up, epoch, lambda: (model.num_timesteps, model._n_updates)


def measure(task: str, variant: str, repeat: int, n_cycles: int, profile: bool = False) -> Measurement:
    _single_thread()
    seed = repeat
    if variant == "sb3":
        warm_up, epoch, counters = setup_sb3(task, seed, n_cycles)
    else:
        warm_up, epoch, counters = setup_ours(task, variant, seed, n_cycles)
    warm_up()
    _single_thread()  # in case a library changed it while building
    steps0, updates0 = counters()
    profiler = cProfile.Profile() if profile else None
    start, cpu_start = time.perf_counter(), time.process_time()
    if profiler is not None:
        profiler.enable()
    epoch()
    if profiler is not None:
        profiler.disable()
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    steps1, updates1 = counters()
    if profiler is not None:
        out = io.StringIO()
        stats = pstats.Stats(profiler, stream=out)
        stats.sort_stats("tottime").print_stats(15)
        print(f"\n=== cProfile {task} {variant}: wall {wall:.2f} s, cpu {cpu:.2f} s (profiled), top 15 by tottime ===")
        print(out.getvalue())
    return Measurement(task, variant, repeat, wall, cpu, steps1 - steps0, updates1 - updates0)


def _median(values: list[float]) -> float:
    return statistics.median(values) if values else float("nan")


def report(results: list[Measurement], variants: list[str]) -> str:
    lines = []
    for task in dict.fromkeys(m.task for m in results):
        rows = [m for m in results if m.task == task]
        by = {v: [m for m in rows if m.variant == v] for v in variants}
        sb3 = {m.repeat: m for m in by.get("sb3", [])}
        lines.append(f"\n{task}")
        lines.append("| variant | median wall s | min | max | median ratio ours/SB3 (wall) | median CPU s "
                     "| median ratio ours/SB3 (CPU) | env steps | updates |")
        lines.append("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for v in variants:
            ms = by[v]
            if not ms:
                continue
            walls = [m.wall_s for m in ms]
            ratio, cpu_ratio = "", ""
            if v != "sb3":
                paired = [(m, sb3[m.repeat]) for m in ms if m.repeat in sb3]
                if paired:
                    ratio = f"{_median([m.wall_s / s.wall_s for m, s in paired]):.3f}"
                    cpu_ratio = f"{_median([m.cpu_s / s.cpu_s for m, s in paired]):.3f}"
            counts = sorted({(m.env_steps, m.updates) for m in ms})
            steps = "/".join(str(c[0]) for c in counts)
            updates = "/".join(str(c[1]) for c in counts)
            lines.append(f"| {v} | {_median(walls):.2f} | {min(walls):.2f} | {max(walls):.2f} | {ratio} "
                         f"| {_median([m.cpu_s for m in ms]):.2f} | {cpu_ratio} | {steps} | {updates} |")
    return "\n".join(lines)


def environment() -> dict[str, str]:
    import gymnasium
    import mujoco

    info = {
        "python": platform.python_version(), "torch": torch.__version__, "numpy": np.__version__,
        "mujoco": mujoco.__version__, "gymnasium": gymnasium.__version__,
        "torch_threads": str(torch.get_num_threads()),
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    try:
        import gymnasium_robotics

        info["gymnasium_robotics"] = getattr(gymnasium_robotics, "__version__", "unknown")
    except ImportError:
        pass
    try:
        import stable_baselines3

        info["stable_baselines3"] = stable_baselines3.__version__
    except ImportError:
        info["stable_baselines3"] = "not installed"
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
                break
    info["cpus_visible"] = str(os.cpu_count())
    with contextlib.suppress(OSError):
        info["loadavg"] = " ".join(Path("/proc/loadavg").read_text().split()[:3])
    return info


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tasks", nargs="+", default=list(TASKS))
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--n-cycles", type=int, default=N_CYCLES, help="cycles per timed epoch (default 50)")
    parser.add_argument("--json", type=Path, help="also write every measurement here")
    parser.add_argument("--profile", choices=VARIANTS,
                        help="instead of the benchmark, cProfile one epoch of this variant per task")
    args = parser.parse_args(argv)
    _single_thread()
    print(json.dumps(environment()), flush=True)

    if args.profile:
        for task in args.tasks:
            m = measure(task, args.profile, 0, args.n_cycles, profile=True)
            print(f"{task} {args.profile}: env steps {m.env_steps}, updates {m.updates}", flush=True)
        return 0

    results: list[Measurement] = []
    variants = list(args.variants)
    for repeat in range(args.repeats):
        order = variants[repeat % len(variants):] + variants[: repeat % len(variants)]
        for task in args.tasks:
            for variant in order:
                m = measure(task, variant, repeat, args.n_cycles)
                results.append(m)
                print(f"repeat {repeat} {task:14s} {variant:20s} wall {m.wall_s:7.2f} s  cpu {m.cpu_s:7.2f} s  "
                      f"env steps {m.env_steps}  updates {m.updates}  load {os.getloadavg()[0]:.2f}", flush=True)
    print(report(results, variants))
    if args.json:
        args.json.write_text(json.dumps(
            {"environment": environment(), "argv": sys.argv, "results": [asdict(m) for m in results]}, indent=1
        ))
    return 0


if __name__ == "__main__":
    sys.exit(main())
