"""`gaher status RESULTS_DIR`: how far a long study has got, from the files its runs write.

Reads only what the trainings and GA steps write (run.json, progress.csv after every epoch, the
GA's config.json, genNNN.json and genNNN.assessed.json, best.json, the training's lock file), so
it works while Snakemake runs, after it was stopped, and on committed raw logs. A training is
*running* while a process holds its run directory's lock (gaher.trainer), *stopped* when it has
epochs but neither a run.json nor a lock holder. A stopped training's rerun resumes after the epoch
its checkpoint holds (gaher.layout.checkpoint_file), or starts again without one: git ignores the
checkpoints, so a fresh clone or a rebuilt machine has none, and the report says which.
Nothing here imports torch, MuJoCo or Snakemake.
"""

from __future__ import annotations

import csv
import fcntl
import json
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gaher import checkpoint, layout
from gaher.ga.config import evaluations_in_generation, train_seeds, validate_ga_config
from gaher.records import ENV_STEPS, FINE_TESTS_CSV, PROGRESS_CSV, RUN_JSON, TEST_SUCCESS, TRAIN_LOCK, WALL_S
from gaher.tasks import get_task


@dataclass
class Training:
    """One run directory: its state, epochs so far, last test success, mean seconds per epoch, where a
    stopped one resumes and, once finished, what it spent (env steps trained and tested, run.json's
    wall time)."""

    path: Path
    state: str  # "done", "diverged", "error", "cached", "raced", "running", "stopped", "not started"
    epochs: int = 0
    last_success: float | None = None
    best_success: float | None = None
    seconds_per_epoch: float | None = None
    epochs_to_threshold: int | None = None
    env_steps: int = 0
    test_env_steps: int = 0
    wall_s: float = 0.0
    resumes_after: int = 0
    """Stopped: the epoch its checkpoint was taken after (0: none, or unreadable; it starts again)."""
    resume_note: str = ""


def _rows(path: Path) -> list[dict[str, str]]:
    try:
        with path.open(newline="") as handle:
            return list(csv.DictReader(handle))
    except OSError:
        return []


def _progress(run_dir: Path) -> tuple[dict[str, Any], int]:
    """(Training's fields read off progress.csv: epochs logged, last and best test success, mean wall
    seconds per epoch; env steps) of a run directory."""
    rows = _rows(run_dir / PROGRESS_CSV)
    if not rows:
        return {}, 0
    successes = [float(row[TEST_SUCCESS]) for row in rows]
    seen = {"epochs": len(rows), "last_success": successes[-1], "best_success": max(successes),
            "seconds_per_epoch": float(rows[-1][WALL_S]) / len(rows)}
    return seen, int(rows[-1][ENV_STEPS])


def test_env_steps(run_dir: Path, record: dict[str, Any]) -> int:
    """Env steps a finished training's tests ran, which progress.csv's env_steps leave out: one test per
    epoch and one per row of fine_tests.csv, each n_test_rollouts x workers x rollout_batch_size
    episodes of the task's horizon (gaher.trainer)."""
    config = record["config"]
    tests = record["epochs_run"] + len(_rows(run_dir / FINE_TESTS_CSV))
    episodes = config["n_test_rollouts"] * config["workers"] * config["rollout_batch_size"]
    return tests * episodes * get_task(config["task"]).horizon


def _locked(run_dir: Path) -> bool:
    """Whether a process holds the run directory's training lock right now."""
    path = run_dir / TRAIN_LOCK
    if not path.exists():
        return False
    with path.open("a") as handle:
        try:
            # Shared and released at once; a training starting this instant retries (gaher.trainer).
            fcntl.flock(handle, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        fcntl.flock(handle, fcntl.LOCK_UN)
    return False


def _resume_point(path: Path | None) -> tuple[int, str]:
    """(epoch the checkpoint at ``path`` resumes after, a note saying so) for a stopped training."""
    if path is None or not path.exists():
        return 0, "no checkpoint: starts again at epoch 1"
    try:
        epoch = int(checkpoint.read_meta(path)["progress"]["epoch"])
    except (checkpoint.CheckpointError, KeyError, TypeError, ValueError) as err:
        # gaher.trainer ignores such a file and starts at epoch 0.
        return 0, f"its checkpoint is unreadable ({err}): starts again at epoch 1"
    return epoch, f"resumes after epoch {epoch} from {path.name}"


def training(run_dir: Path, checkpoint_path: Path | None = None) -> Training:
    """The state of one training from its directory's files and, if stopped, its checkpoint's."""
    seen, env_steps = _progress(run_dir)
    record_path = run_dir / RUN_JSON
    if record_path.exists():
        try:
            record: dict[str, Any] = json.loads(record_path.read_text())
        except (OSError, json.JSONDecodeError):
            return Training(run_dir, "error", **seen)
        status = record.get("status")
        state = {"ok": "done", "diverged": "diverged", "cached": "cached", "raced": "raced"}.get(status, "error")
        if state not in ("done", "diverged"):
            return Training(run_dir, state, **seen)
        try:
            return Training(run_dir, state, **seen, epochs_to_threshold=record.get("epochs_to_threshold"),
                            env_steps=env_steps, test_env_steps=test_env_steps(run_dir, record),
                            wall_s=record[WALL_S])
        except (KeyError, TypeError):  # not a run.json gaher.trainer wrote
            return Training(run_dir, "error", **seen)
    if _locked(run_dir):
        return Training(run_dir, "running", **seen)
    if not seen:
        return Training(run_dir, "not started")
    resumes_after, note = _resume_point(checkpoint_path)
    return Training(run_dir, "stopped", **seen, resumes_after=resumes_after, resume_note=note)


def _checkpoint(results_dir: Path, run_dir: Path) -> Path:
    return results_dir / layout.checkpoint_file(run_dir.relative_to(results_dir).as_posix())


@dataclass
class GARun:
    directory: Path
    generations_planned: int
    generations_assessed: int
    trainings: list[Training]
    trainings_left: int
    best: dict[str, Any] | None
    cap: int
    searched: list[str]


def _trained_dirs(directory: Path, config: dict[str, Any]) -> Iterator[tuple[int, dict[str, Any], str, int | None]]:
    """(generation, individual, run directory, train seed or None) of every training that the bred
    generations of a GA run ask for, in generation, index and seed order; individuals the fitness
    cache serves have none, generations not bred yet are skipped."""
    seeds = config.get("train_seeds")
    for g in range(config["generations"]):
        population = directory / layout.ga_population_file(g)
        if not population.exists():
            continue
        for ind in json.loads(population.read_text())["individuals"]:
            if ind["evaluation"] == "train":
                run_dirs = layout.ga_individual_dirs(g, ind["index"], seeds)
                for seed, run_dir in zip(seeds or [None], run_dirs, strict=True):
                    yield g, ind, run_dir, seed


def ga_run(directory: Path, results_dir: Path) -> GARun:
    """A GA run (under ``results_dir``) from its config.json, generation files, training directories,
    checkpoints and best.json."""
    config = validate_ga_config(json.loads((directory / layout.GA_CONFIG_FILE).read_text()))
    planned = config["generations"]
    assessed = sum((directory / layout.ga_assessed_file(g)).exists() for g in range(planned))
    trainings: list[Training] = []
    left = 0
    best = None
    for g in range(planned):
        if not (directory / layout.ga_population_file(g)).exists():
            # Not bred yet: at most every evaluation trains on every seed (the cache may serve some,
            # racing may stop some).
            left += evaluations_in_generation(config, g) * len(train_seeds(config))
    for _, _, run_dir, _ in _trained_dirs(directory, config):
        state = training(directory / run_dir, _checkpoint(results_dir, directory / run_dir))
        trainings.append(state)
        left += state.state in ("not started", "stopped", "running")
    for g in range(planned - 1, -1, -1):
        path = directory / layout.ga_assessed_file(g)
        if path.exists():
            candidates = [ind for f in range(g + 1) for ind in
                          json.loads((directory / layout.ga_assessed_file(f)).read_text())["individuals"]]
            best = max(candidates, key=lambda ind: ind["fitness"])
            break
    if (directory / layout.GA_BEST_FILE).exists():
        best = json.loads((directory / layout.GA_BEST_FILE).read_text())
    return GARun(directory, planned, assessed, trainings, left, best, int(config["train"].get("epochs", 50)),
                 list(config["searched"]))


def _ga_dirs(results_dir: Path) -> list[Path]:
    """GA run directories (those holding a config.json) under results_dir/ga, in path order."""
    return sorted(p.parent for p in (results_dir / "ga").glob(f"*/*/ga*/{layout.GA_CONFIG_FILE}"))


def _runs_under(root: Path) -> list[Path]:
    """Training directories (seed<k>) under root/runs."""
    return sorted(p for p in (root / "runs").glob("*/*/*/seed*") if p.is_dir())


def _fmt(value: float | None, text: str = "{:.3f}") -> str:
    return "-" if value is None or (isinstance(value, float) and math.isnan(value)) else text.format(value)


def _hours(seconds: float) -> str:
    return f"{seconds / 3600:.1f} h"


def _unfinished_line(t: Training, results_dir: Path) -> str:
    """A running or stopped training: how far it got and, stopped, where its rerun starts."""
    line = (f"  {t.state} {t.path.relative_to(results_dir)}: epoch {t.epochs}, last test success "
            f"{_fmt(t.last_success)}, {_fmt(t.seconds_per_epoch, '{:.0f}')} s/epoch")
    return f"{line}; {t.resume_note}" if t.state == "stopped" else line


def trainings_table(results_dir: Path) -> str:
    """A Markdown table of every training of every GA run under ``results_dir`` (per GA run, in
    generation, index and train-seed order): its searched parameters, parents (or its origin, such as
    ``random`` or ``tpe``), state, epochs, the epoch it reached the threshold at, best and last test
    success and mean seconds per epoch, so that a study's notes quote the files rather than copy
    numbers by hand. Individuals the fitness cache served have no training and no row."""
    ga_dirs = _ga_dirs(results_dir)
    header = ["GA run", "generation", "individual", "searched", "parents", "state", "epochs", "reached at",
              "best / last test success", "mean s/epoch"]
    rows = [header, ["---"] * len(header)]
    for directory in ga_dirs:
        experiment, task, ga_seed = layout.parse_ga_run(directory)
        config = validate_ga_config(json.loads((directory / layout.GA_CONFIG_FILE).read_text()))
        for g, ind, run_dir, seed in _trained_dirs(directory, config):
            t = training(directory / run_dir)
            individual = str(ind["index"]) if seed is None else f"{ind['index']} seed {seed}"
            rows.append([f"{experiment} {task} ga{ga_seed}", str(g), individual,
                         ", ".join(f"{k} {ind['params'][k]}" for k in config["searched"]),
                         " x ".join(ind["parents"]) or ind["origin"], t.state, str(t.epochs),
                         _fmt(t.epochs_to_threshold, "{}"),
                         f"{_fmt(t.best_success, '{:.4f}')} / {_fmt(t.last_success, '{:.4f}')}",
                         _fmt(t.seconds_per_epoch, "{:.0f}")])
    if len(rows) == 2:
        return f"no GA run under {results_dir}"
    return "\n".join("| " + " | ".join(row) + " |" for row in rows)


def report(results_dir: Path) -> str:
    """The status text of a results directory (empty or missing: says so)."""
    lines: list[str] = [f"gaher status {results_dir}"]
    if not results_dir.is_dir():
        return "\n".join([*lines, "  no such directory: nothing has run"])
    rates = [t.seconds_per_epoch for p in _runs_under(results_dir)
             if (t := training(p)).seconds_per_epoch is not None]
    ga_dirs = _ga_dirs(results_dir)
    seconds_left = 0.0
    known_rate = False
    for directory in ga_dirs:
        run = ga_run(directory, results_dir)
        experiment, task, seed = layout.parse_ga_run(directory)
        done = [t for t in run.trainings if t.state in ("done", "diverged")]
        running = [t for t in run.trainings if t.state == "running"]
        stopped = [t for t in run.trainings if t.state == "stopped"]
        unstarted = run.trainings_left - len(running) - len(stopped)
        rates += [t.seconds_per_epoch for t in run.trainings if t.seconds_per_epoch is not None]
        raced = sum(t.state == "raced" for t in run.trainings)
        lines.append(f"GA {experiment} {task} ga{seed}: generations {run.generations_assessed}/"
                     f"{run.generations_planned} assessed; trainings {len(done)} done, {len(running)} running, "
                     + (f"{len(stopped)} stopped, " if stopped else "")
                     + f"{unstarted} not started" + (f", {raced} raced off" if raced else ""))
        if done:
            lines.append(f"  spent: {len(done)} training{'s' * (len(done) != 1)} finished "
                         f"({sum(t.epochs_to_threshold is not None for t in done)} reached the threshold), "
                         f"{sum(t.env_steps for t in done):,} env steps trained, "
                         f"{sum(t.test_env_steps for t in done):,} in tests, "
                         f"{sum(t.wall_s for t in done):,.0f} s of training wall time")
        if run.best is not None:
            params = ", ".join(f"{k} {run.best['params'][k]}" for k in run.searched)
            lines.append(f"  best so far: {run.best['id']} ({params}), epochs to threshold "
                         f"{_fmt(run.best.get('epochs_to_threshold'), '{}')}")
        for t in [*running, *stopped]:
            lines.append(_unfinished_line(t, results_dir))
        if rates:
            known_rate = True
            rate = sum(rates) / len(rates)
            started = sum(max(run.cap - (t.epochs if t.state == "running" else t.resumes_after), 0)
                          for t in [*running, *stopped])
            seconds_left += rate * (started + unstarted * run.cap)
    compare = [training(p, _checkpoint(results_dir, p)) for p in _runs_under(results_dir)]
    if compare:
        by_state: dict[str, int] = {}
        for t in compare:
            by_state[t.state] = by_state.get(t.state, 0) + 1
        lines.append("trainings under runs/: " + ", ".join(f"{n} {s}" for s, n in sorted(by_state.items())))
        for t in compare:
            if t.state in ("running", "stopped"):
                lines.append(_unfinished_line(t, results_dir))
    if not ga_dirs and not compare:
        lines.append("  nothing has run yet")
    if known_rate:
        rate = sum(rates) / len(rates)
        # Only runs with a config.json are known here: a run the config names but not yet drawn
        # (and the held-out trainings under runs/) would add to this.
        begun = f"{len(ga_dirs)} GA run{'s' * (len(ga_dirs) != 1)} begun"
        lines.append(f"time left for the {begun}, at most (every training to its cap, {rate:.0f} s per epoch "
                     f"measured): {_hours(seconds_left)} of one core")
    return "\n".join(lines)
