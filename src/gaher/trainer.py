"""One DDPG+HER training run, epoch by epoch, as baselines HER runs it.

An epoch is n_cycles cycles; a cycle is one episode in each of W x rollout_batch_size environments,
n_batches updates on W x batch_size relabelled transitions (baselines' MpiAdam steps on the sum of
the W workers' gradients of their batch_size-sample means; we step on the same sum, computed on the
union of their batches), then one polyak update of the targets. Each epoch ends with deterministic
test episodes; its test success rate decides the stop rule (the paper's fitness counts epochs
until it first reaches the threshold).
"""

from __future__ import annotations

import csv
import io
import math
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch

import gaher
from gaher.atomic import write_text_atomic
from gaher.config import TrainConfig
from gaher.ddpg import DDPG
from gaher.her import ReplayBuffer, sample_her_transitions
from gaher.normalizer import Normalizer
from gaher.records import RunRecord
from gaher.rollout import RolloutWorker
from gaher.tasks import get_task

PROGRESS_COLUMNS = (
    "epoch", "env_steps", "episodes", "updates", "wall_s", "test/success_rate", "train/success_rate",
    "test/mean_Q", "train/critic_loss", "train/actor_loss",
)
WALL_CLOCK_COLUMNS = ("wall_s",)


class Diverged(RuntimeError):
    """A loss or the test Q value became NaN or infinite."""


class OutputError(OSError):
    """The run directory cannot be created or written; nothing was trained."""


def check_writable(out_dir: Path) -> None:
    """Create ``out_dir`` and write a probe file in it, so that a bad --out fails before any training."""
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out_dir, prefix=".write-probe-"):
            pass
    except OSError as err:
        raise OutputError(f"cannot write the run directory {out_dir}: {err.strerror or err}") from None


def versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    def installed(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "not installed"

    return {
        "gaher": gaher.__version__, "torch": torch.__version__, "mujoco": installed("mujoco"),
        "gymnasium": installed("gymnasium"), "gymnasium_robotics": installed("gymnasium-robotics"),
        "robosuite": installed("robosuite"), "numpy": np.__version__, "python": sys.version.split()[0],
    }


def git_commit() -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=Path(__file__).parent, capture_output=True, text=True, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return None
    if out.returncode != 0:
        return None
    return out.stdout.strip() or None


def success_rate(flags: np.ndarray) -> float:
    """Share of successful episodes, k / n exactly (a float32 mean would miss thresholds like 0.7)."""
    return int(np.count_nonzero(flags)) / flags.size


def _rows_csv(rows: list[dict[str, Any]], fieldnames: Sequence[str]) -> str:
    """CSV text of ``rows``, floats as repr so that a re-read gives the same numbers."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fieldnames, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    return buffer.getvalue()


def progress_csv(rows: list[dict[str, Any]]) -> str:
    return _rows_csv(rows, PROGRESS_COLUMNS)


class Trainer:
    """Holds the environments, agent, buffer and normalisers of one run."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg = cfg
        task = get_task(cfg.task)
        self.horizon = task.horizon
        n_envs = cfg.workers * cfg.rollout_batch_size
        seeds = np.random.SeedSequence(cfg.seed)
        env_seq, test_seq, explore_seq, replay_seq, torch_seq = seeds.spawn(5)
        self.train_worker = RolloutWorker([task.make(training=True) for _ in range(n_envs)], task.horizon, 1.0)
        self.test_worker = RolloutWorker([task.make() for _ in range(n_envs)], task.horizon, 1.0)
        self.train_worker.seed([int(s.generate_state(1)[0]) for s in env_seq.spawn(n_envs)])
        self.test_worker.seed([int(s.generate_state(1)[0]) for s in test_seq.spawn(n_envs)])
        self.fine_test_worker: RolloutWorker | None = None
        if cfg.test_every_cycles is not None:
            # A stream spawned after the five above, so those (and every epoch test) stay unchanged.
            fine_seq = seeds.spawn(1)[0]
            self.fine_test_worker = RolloutWorker([task.make() for _ in range(n_envs)], task.horizon, 1.0)
            self.fine_test_worker.seed([int(s.generate_state(1)[0]) for s in fine_seq.spawn(n_envs)])
        env = self.train_worker.envs[0]
        self.max_u = float(env.action_space.high[0])
        for worker in (self.train_worker, self.test_worker, self.fine_test_worker):
            if worker is not None:
                worker.max_u = self.max_u
        self.reward_fn = env.compute_reward
        self.explore_rng = np.random.default_rng(explore_seq)
        self.replay_rng = np.random.default_rng(replay_seq)
        sample_obs = env.reset(seed=0)[0]
        dims = {"o": sample_obs["observation"].size, "g": sample_obs["desired_goal"].size,
                "u": env.action_space.shape[0]}
        # baselines' normaliser counts start at 1 in each of the W workers.
        self.o_norm = Normalizer(dims["o"], cfg.norm_eps, cfg.norm_clip, initial_count=cfg.workers)
        self.g_norm = Normalizer(dims["g"], cfg.norm_eps, cfg.norm_clip, initial_count=cfg.workers)
        # Each baselines worker keeps its own buffer of buffer_size transitions.
        self.buffer = ReplayBuffer(cfg.buffer_size * cfg.workers, task.horizon, dims)
        generator = torch.Generator().manual_seed(int(torch_seq.generate_state(1)[0]))
        self.agent = DDPG(
            input_dim=dims["o"] + dims["g"], action_dim=dims["u"], max_u=self.max_u, hidden=cfg.hidden,
            gamma=cfg.gamma, polyak=cfg.polyak, q_lr=cfg.q_lr, pi_lr=cfg.pi_lr, action_l2=cfg.action_l2,
            generator=generator, precision=cfg.precision, workers=cfg.workers,
        )

    def _inputs(self, o: np.ndarray, g: np.ndarray) -> torch.Tensor:
        clip = self.cfg.clip_obs
        o_t = torch.from_numpy(np.clip(o, -clip, clip).astype(np.float32, copy=False))
        g_t = torch.from_numpy(np.clip(g, -clip, clip).astype(np.float32, copy=False))
        return torch.cat([self.o_norm.normalize(o_t), self.g_norm.normalize(g_t)], dim=1)

    def act(self, o: np.ndarray, g: np.ndarray) -> torch.Tensor:
        return self.agent.act(self._inputs(o, g))

    def q_value(self, o: np.ndarray, g: np.ndarray, u: np.ndarray) -> torch.Tensor:
        return self.agent.q_value(self._inputs(o, g), torch.from_numpy(u.astype(np.float32, copy=False)))

    def _update_normalizers(self, episodes) -> None:
        # baselines: relabel T x (episodes) transitions of the new episodes and feed their o and g.
        n = episodes.n_episodes
        sample = sample_her_transitions(
            episodes, n, n * self.horizon, self.replay_rng, self.reward_fn, self.cfg.replay_k
        )
        clip = self.cfg.clip_obs
        self.o_norm.update(np.clip(sample.o, -clip, clip))
        self.g_norm.update(np.clip(sample.g, -clip, clip))

    def cycle(self) -> tuple[np.ndarray, float, float]:
        """Collect, store, train, update targets; returns training successes and the last losses."""
        cfg = self.cfg
        result = self.train_worker.generate(
            self.act, exploration=(cfg.random_eps, cfg.noise_eps, self.explore_rng)
        )
        self.buffer.store(result.episodes, self.replay_rng)
        self._update_normalizers(result.episodes)
        critic_loss = actor_loss = math.nan
        for _ in range(cfg.n_batches):
            batch = self.buffer.sample(
                cfg.workers * cfg.batch_size, self.replay_rng, self.reward_fn, cfg.replay_k
            )
            stats = self.agent.update(
                self._inputs(batch.o, batch.g), self._inputs(batch.o2, batch.g),
                torch.from_numpy(batch.u), torch.from_numpy(batch.r),
            )
            critic_loss, actor_loss = float(stats.critic_loss), float(stats.actor_loss)
        if not (math.isfinite(critic_loss) and math.isfinite(actor_loss)):
            raise Diverged(f"loss became non-finite (critic {critic_loss}, actor {actor_loss})")
        self.agent.update_targets()
        return result.success, critic_loss, actor_loss

    def fine_test(self) -> float:
        """The finer test (test_every_cycles): success rate of n_test_rollouts batches of episodes."""
        assert self.fine_test_worker is not None
        results = [self.fine_test_worker.generate(self.act).success for _ in range(self.cfg.n_test_rollouts)]
        return success_rate(np.concatenate(results))

    def test(self) -> tuple[float, float]:
        """Deterministic episodes: success rate and mean Q of the actions taken."""
        successes, q_sum, steps = [], 0.0, 0
        for _ in range(self.cfg.n_test_rollouts):
            result = self.test_worker.generate(self.act, q_value=self.q_value)
            successes.append(result.success)
            q_sum += result.q_sum
            steps += result.steps
        mean_q = q_sum / steps
        if not math.isfinite(mean_q):
            raise Diverged(f"test Q became non-finite ({mean_q})")
        return success_rate(np.concatenate(successes)), mean_q

    def pop_episode_stats(self) -> dict[str, list[dict[str, Any]]]:
        """Per-episode diagnostics of envs that keep them (DoorOpening), by split; empty otherwise."""
        workers = {"train": self.train_worker, "test": self.test_worker}
        if self.fine_test_worker is not None:  # popped too, so that its episodes do not pile up
            workers["fine_test"] = self.fine_test_worker
        return {
            split: [s for env in worker.envs for s in env.pop_episode_stats()]
            for split, worker in workers.items()
            if hasattr(worker.envs[0], "pop_episode_stats")
        }


FINE_TEST_COLUMNS = ("cycle", "env_steps", "test/success_rate")
EPISODE_STATS_COLUMNS = ("epoch", "split", "group", "episodes")
"""episode_stats.csv's leading columns; the env's numeric statistics (their means) follow."""


def summarise_episode_stats(epoch: int, split: str, stats: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows of episode_stats.csv for one epoch and split: the mean of each statistic, per group and overall.

    ``stats`` are the envs' ``pop_episode_stats()`` dicts: a string ``group`` (a start state, say)
    and numbers or booleans.
    """
    rows = []
    groups = sorted({s["group"] for s in stats})
    for group in (["all"] if len(groups) == 1 else ["all", *groups]):
        chosen = [s for s in stats if group in ("all", s["group"])]
        row: dict[str, Any] = {"epoch": epoch, "split": split, "group": group, "episodes": len(chosen)}
        for key in chosen[0]:
            if key != "group":
                row[key] = sum(float(s[key]) for s in chosen) / len(chosen)
        rows.append(row)
    return rows


def episode_stats_csv(rows: list[dict[str, Any]]) -> str:
    return _rows_csv(rows, list(rows[0]))


def fine_tests_csv(rows: list[tuple[int, int, float]]) -> str:
    lines = [",".join(FINE_TEST_COLUMNS), *(f"{c},{s},{r!r}" for c, s, r in rows)]
    return "\n".join(lines) + "\n"


def train(cfg: TrainConfig, out_dir: Path, log=print) -> RunRecord:
    """Run training, writing progress.csv each epoch and run.json at the end; returns run.json's record."""
    out_dir = Path(out_dir)
    check_writable(out_dir)
    record = RunRecord(config=cfg.to_dict(), stop_at=cfg.stop_at)
    rows: list[dict[str, Any]] = []
    start = time.perf_counter()
    try:
        # Inside the try: a failure here too leaves a run.json with status 'error'.
        torch.set_num_threads(cfg.threads)
        record.versions, record.git_commit = versions(), git_commit()
        env_version = get_task(cfg.task).env_version
        if env_version:
            record.versions["env"] = env_version
        trainer = Trainer(cfg)
        env_steps = episodes = updates = cycles = 0
        fine_rows: list[tuple[int, int, float]] = []
        stats_rows: list[dict[str, Any]] = []
        for epoch in range(1, cfg.epochs + 1):
            train_success, critic_loss, actor_loss = [], math.nan, math.nan
            for _ in range(cfg.cycles_per_epoch):
                success, critic_loss, actor_loss = trainer.cycle()
                train_success.append(success)
                env_steps += success.size * trainer.horizon
                episodes += success.size
                updates += cfg.n_batches
                cycles += 1
                if cfg.test_every_cycles is not None and cycles % cfg.test_every_cycles == 0:
                    fine_rows.append((cycles, env_steps, trainer.fine_test()))
                    write_text_atomic(out_dir / "fine_tests.csv", fine_tests_csv(fine_rows))
                    if record.fine_env_steps_to_threshold is None and fine_rows[-1][2] >= cfg.stop_at:
                        record.fine_env_steps_to_threshold = env_steps
            test_success, mean_q = trainer.test()
            rows.append({
                "epoch": epoch, "env_steps": env_steps, "episodes": episodes, "updates": updates,
                "wall_s": round(time.perf_counter() - start, 3), "test/success_rate": test_success,
                "train/success_rate": success_rate(np.concatenate(train_success)), "test/mean_Q": mean_q,
                "train/critic_loss": critic_loss, "train/actor_loss": actor_loss,
            })
            write_text_atomic(out_dir / "progress.csv", progress_csv(rows))
            episode_stats = trainer.pop_episode_stats()
            for split in ("train", "test"):
                if episode_stats.get(split):
                    stats_rows.extend(summarise_episode_stats(epoch, split, episode_stats[split]))
            if stats_rows:
                write_text_atomic(out_dir / "episode_stats.csv", episode_stats_csv(stats_rows))
            record.epochs_run = epoch
            record.final_test_success = test_success
            record.best_test_success = max(record.best_test_success or 0.0, test_success)
            log(f"[{cfg.task} seed {cfg.seed}] epoch {epoch}/{cfg.epochs}  test success {test_success:.3f}  "
                f"env steps {env_steps}  {rows[-1]['wall_s']:.1f} s")
            if record.epochs_to_threshold is None and test_success >= cfg.stop_at:
                record.epochs_to_threshold = epoch
                record.env_steps_to_threshold = env_steps
                if cfg.stop:
                    break
    except Diverged as err:
        record.status, record.message = "diverged", str(err)
        log(f"[{cfg.task} seed {cfg.seed}] diverged: {err}")
    except Exception as err:
        record.status = "error"
        record.message = "".join(traceback.format_exception_only(type(err), err)).strip()
        record.wall_s = round(time.perf_counter() - start, 3)
        record.write(out_dir)
        raise
    record.wall_s = round(time.perf_counter() - start, 3)
    record.write(out_dir)
    return record
