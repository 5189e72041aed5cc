"""One DDPG+HER training run, epoch by epoch, as baselines HER runs it.

An epoch is n_cycles cycles; a cycle is one episode in each of W x rollout_batch_size environments,
n_batches updates on W x batch_size relabelled transitions (baselines' MpiAdam steps on the sum of
the W workers' gradients of their batch_size-sample means; we step on the same sum, computed on the
union of their batches), then one polyak update of the targets. Each epoch ends with deterministic
test episodes; its test success rate decides the stop rule (the paper's fitness counts epochs
until it first reaches the threshold).
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import fcntl
import io
import math
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

import gaher
from gaher import checkpoint as ckpt
from gaher.atomic import write_bytes_atomic, write_text_atomic
from gaher.checkpoint import generator_state, set_generator_state
from gaher.config import TrainConfig
from gaher.ddpg import DDPG
from gaher.her import ReplayBuffer, sample_her_transitions
from gaher.normalizer import Normalizer
from gaher.records import (
    ENV_STEPS,
    EPISODE_STATS_CSV,
    EPOCH,
    FINE_TESTS_CSV,
    PROGRESS_COLUMNS,
    PROGRESS_CSV,
    RUN_JSON,
    TEST_SUCCESS,
    TRAIN_LOCK,
    WALL_S,
    WEIGHTS_NPZ,
    RunRecord,
)
from gaher.rollout import RolloutWorker
from gaher.tasks import get_task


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

    def _workers(self) -> dict[str, RolloutWorker]:
        workers = {"train": self.train_worker, "test": self.test_worker}
        if self.fine_test_worker is not None:
            workers["fine_test"] = self.fine_test_worker
        return workers

    def state(self) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        """Everything later epochs depend on, as (JSON-able meta, arrays) for gaher.checkpoint.

        The torch generator is left out: it only draws the initial weights, which are in the arrays.
        """
        adam_steps, arrays = self.agent.state()
        meta: dict[str, Any] = {"adam_steps": adam_steps, "rng": {
            "explore": generator_state(self.explore_rng), "replay": generator_state(self.replay_rng)}}
        meta["workers"] = {name: worker.state() for name, worker in self._workers().items()}
        for name, part in (("o_norm", self.o_norm), ("g_norm", self.g_norm), ("buffer", self.buffer)):
            meta[f"{name}.count"], part_arrays = part.state()
            arrays.update({f"{name}.{key}": value for key, value in part_arrays.items()})
        return meta, arrays

    def load_state(self, meta: dict[str, Any], arrays: dict[str, np.ndarray]) -> None:
        """Restore what :meth:`state` returned into a Trainer freshly built from the same config."""
        self.agent.load_state(meta["adam_steps"], arrays)
        set_generator_state(self.explore_rng, meta["rng"]["explore"])
        set_generator_state(self.replay_rng, meta["rng"]["replay"])
        for name, worker in self._workers().items():
            worker.load_state(meta["workers"][name])
        for name, part in (("o_norm", self.o_norm), ("g_norm", self.g_norm), ("buffer", self.buffer)):
            prefix = f"{name}."
            part.load_state(meta[f"{name}.count"],
                            {k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)})

    def weights(self) -> dict[str, np.ndarray]:
        """The trained networks and the normalisers' statistics (weights.npz, `gaher train --save-weights`)."""
        _, arrays = self.agent.state()
        arrays = {k: v for k, v in arrays.items() if k.endswith(".flat")}
        for name, norm in (("o_norm", self.o_norm), ("g_norm", self.g_norm)):
            arrays[f"{name}.mean"], arrays[f"{name}.std"] = norm.mean.numpy(), norm.std.numpy()
        return arrays

    def pop_episode_stats(self) -> dict[str, list[dict[str, Any]]]:
        """Per-episode diagnostics of envs that keep them (DoorOpening), by split; empty otherwise."""
        # The finer tests' episodes are popped too, so that they do not pile up.
        return {
            split: [s for env in worker.envs for s in env.pop_episode_stats()]
            for split, worker in self._workers().items()
            if hasattr(worker.envs[0], "pop_episode_stats")
        }


FINE_TEST_COLUMNS = ("cycle", ENV_STEPS, TEST_SUCCESS)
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


RUN_FILES = (RUN_JSON, PROGRESS_CSV, FINE_TESTS_CSV, EPISODE_STATS_CSV, WEIGHTS_NPZ)
"""Every file a training writes in its run directory; a new run removes them all before it writes."""


@contextlib.contextmanager
def _exclusive(out_dir: Path) -> Iterator[None]:
    """Hold a lock on the run directory for the whole run: a second `gaher train --out DIR` is refused.

    flock is released by the kernel when the process dies, SIGKILL included, so no stale lock is left.
    """
    path = out_dir / TRAIN_LOCK
    handle = path.open("a")
    # A few tries over a second: `gaher status` probes the lock for an instant, and must not be
    # mistaken for a second training.
    for attempt in range(10):
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            break
        except BlockingIOError:
            if attempt == 9:
                handle.close()
                raise OutputError(f"{out_dir} is being written by another gaher train (it holds {path})") from None
            time.sleep(0.1)
    try:
        yield
    finally:
        path.unlink(missing_ok=True)
        handle.close()


@dataclass
class _Progress:
    """The run's counters and the rows written so far: with the Trainer's state, a checkpoint."""

    epoch: int = 0
    env_steps: int = 0
    episodes: int = 0
    updates: int = 0
    cycles: int = 0
    rows: list[dict[str, Any]] = field(default_factory=list)
    fine_rows: list[tuple[int, int, float]] = field(default_factory=list)
    stats_rows: list[dict[str, Any]] = field(default_factory=list)

    def write(self, out_dir: Path) -> None:
        write_text_atomic(out_dir / PROGRESS_CSV, progress_csv(self.rows))
        if self.fine_rows:
            write_text_atomic(out_dir / FINE_TESTS_CSV, fine_tests_csv(self.fine_rows))
        if self.stats_rows:
            write_text_atomic(out_dir / EPISODE_STATS_CSV, episode_stats_csv(self.stats_rows))


_RECORD_PROGRESS = ("epochs_to_threshold", "env_steps_to_threshold", "epochs_run", "final_test_success",
                    "best_test_success", "fine_env_steps_to_threshold")
"""The run.json fields that change while a run trains, saved in its checkpoint."""


def _save_checkpoint(path: Path, trainer: Trainer, progress: _Progress, record: RunRecord, elapsed: float) -> int:
    meta, arrays = trainer.state()
    return ckpt.save(path, {
        "config": record.config, "versions": record.versions, "git_commit": record.git_commit,
        "progress": dataclasses.asdict(progress), "record": {k: getattr(record, k) for k in _RECORD_PROGRESS},
        "elapsed_s": elapsed, "trainer": meta,
    }, arrays)


def _resume(trainer: Trainer, record: RunRecord, saved: ckpt.Checkpoint) -> tuple[_Progress, float]:
    """Load a matching checkpoint into a fresh trainer and record; returns the progress and elapsed seconds."""
    trainer.load_state(saved.meta["trainer"], saved.arrays)
    progress = _Progress(**saved.meta["progress"])
    progress.fine_rows = [tuple(row) for row in progress.fine_rows]  # type: ignore[misc]
    for key, value in saved.meta["record"].items():
        setattr(record, key, value)
    record.git_commit = saved.meta["git_commit"]  # the commit the run started under
    return progress, float(saved.meta["elapsed_s"])


def _existing_checkpoint(path: Path | None, expected: dict[str, Any], log) -> ckpt.Checkpoint | None:
    """The checkpoint to resume from, None to start at epoch 0; CheckpointError if it does not match.

    An unreadable file (truncated, damaged) is never taken: it is logged and replaced by the new run's.
    """
    if path is None or not path.exists():
        return None
    try:
        saved = ckpt.load(path)
    except ckpt.CheckpointError as err:
        log(f"ignoring the checkpoint: {err}; starting from epoch 0")
        return None
    ckpt.check_matches(path, saved, expected)
    return saved


def train(cfg: TrainConfig, out_dir: Path, log=print, checkpoint: Path | None = None, checkpoint_every: int = 1,
          save_weights: bool = False) -> RunRecord:
    """Run training, writing progress.csv each epoch and run.json at the end; returns run.json's record.

    With ``checkpoint`` a path, the run saves its state there every ``checkpoint_every`` epochs and
    resumes from it when it exists (gaher.checkpoint); the file is removed once the run has ended
    (status ok or diverged). A checkpoint written under other options raises CheckpointError
    before anything in ``out_dir`` is touched.
    """
    out_dir = Path(out_dir)
    check_writable(out_dir)
    if checkpoint_every < 1:
        raise ValueError(f"checkpoint_every = {checkpoint_every!r} must be >= 1")
    with _exclusive(out_dir):
        return _train(cfg, out_dir, log, checkpoint, checkpoint_every, save_weights)


def _train(cfg: TrainConfig, out_dir: Path, log, checkpoint: Path | None, checkpoint_every: int,
           save_weights: bool) -> RunRecord:
    record = RunRecord(config=cfg.to_dict(), stop_at=cfg.stop_at)
    record.versions, record.git_commit = versions(), git_commit()
    env_version = get_task(cfg.task).env_version
    if env_version:
        record.versions["env"] = env_version
    saved = _existing_checkpoint(checkpoint, {"config": record.config, "versions": record.versions}, log)
    name = f"[{cfg.task} seed {cfg.seed}]"
    if (out_dir / RUN_JSON).exists():
        log(f"{name} {out_dir} holds an earlier run: its files are removed before this one writes")
    for file_name in RUN_FILES:  # a run directory never mixes two runs
        (out_dir / file_name).unlink(missing_ok=True)
    progress, elapsed = _Progress(), 0.0
    start = time.perf_counter()
    try:
        # Inside the try: a failure here too leaves a run.json with status 'error'.
        torch.set_num_threads(cfg.threads)
        trainer = Trainer(cfg)
        if saved is not None:
            now = record.git_commit
            progress, elapsed = _resume(trainer, record, saved)
            progress.write(out_dir)
            commit_note = "" if record.git_commit == now else (
                f"; it was written at commit {record.git_commit}, this is {now}")
            log(f"{name} resumed from {checkpoint} after epoch {progress.epoch} of {cfg.epochs}{commit_note}")
        start -= elapsed
        announced = False
        for epoch in range(progress.epoch + 1, cfg.epochs + 1):
            train_success, critic_loss, actor_loss = [], math.nan, math.nan
            for _ in range(cfg.cycles_per_epoch):
                success, critic_loss, actor_loss = trainer.cycle()
                train_success.append(success)
                progress.env_steps += success.size * trainer.horizon
                progress.episodes += success.size
                progress.updates += cfg.n_batches
                progress.cycles += 1
                if cfg.test_every_cycles is not None and progress.cycles % cfg.test_every_cycles == 0:
                    progress.fine_rows.append((progress.cycles, progress.env_steps, trainer.fine_test()))
                    write_text_atomic(out_dir / FINE_TESTS_CSV, fine_tests_csv(progress.fine_rows))
                    if record.fine_env_steps_to_threshold is None and progress.fine_rows[-1][2] >= cfg.stop_at:
                        record.fine_env_steps_to_threshold = progress.env_steps
            test_success, mean_q = trainer.test()
            progress.epoch = epoch
            progress.rows.append({
                EPOCH: epoch, ENV_STEPS: progress.env_steps, "episodes": progress.episodes,
                "updates": progress.updates, WALL_S: round(time.perf_counter() - start, 3),
                TEST_SUCCESS: test_success,
                "train/success_rate": success_rate(np.concatenate(train_success)), "test/mean_Q": mean_q,
                "train/critic_loss": critic_loss, "train/actor_loss": actor_loss,
            })
            episode_stats = trainer.pop_episode_stats()
            for split in ("train", "test"):
                if episode_stats.get(split):
                    progress.stats_rows.extend(summarise_episode_stats(epoch, split, episode_stats[split]))
            progress.write(out_dir)
            record.epochs_run = epoch
            record.final_test_success = test_success
            record.best_test_success = max(record.best_test_success or 0.0, test_success)
            log(f"{name} epoch {epoch}/{cfg.epochs}  test success {test_success:.3f}  "
                f"env steps {progress.env_steps}  {progress.rows[-1][WALL_S]:.1f} s")
            if record.epochs_to_threshold is None and test_success >= cfg.stop_at:
                record.epochs_to_threshold = epoch
                record.env_steps_to_threshold = progress.env_steps
                if cfg.stop:
                    break
            if checkpoint is not None and epoch % checkpoint_every == 0 and epoch < cfg.epochs:
                size = _save_checkpoint(checkpoint, trainer, progress, record, time.perf_counter() - start)
                if not announced:
                    log(f"{name} checkpoint {checkpoint}: {size / 1e6:.1f} MB after epoch {epoch}, "
                        f"every {checkpoint_every} epoch(s)")
                    announced = True
        if save_weights:
            write_bytes_atomic(out_dir / WEIGHTS_NPZ, _npz_bytes(trainer.weights()))
    except Diverged as err:
        record.status, record.message = "diverged", str(err)
        log(f"{name} diverged: {err}")
    except Exception as err:
        # The checkpoint stays: a rerun after the cause is fixed continues from it.
        record.status = "error"
        record.message = "".join(traceback.format_exception_only(type(err), err)).strip()
        record.wall_s = round(time.perf_counter() - start, 3)
        record.write(out_dir)
        raise
    record.wall_s = round(time.perf_counter() - start, 3)
    record.write(out_dir)
    if checkpoint is not None:
        checkpoint.unlink(missing_ok=True)
    return record


def _npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()
