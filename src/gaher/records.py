"""The file formats that several stages read: a training's run.json and progress.csv, the GA's
generation files.

One definition of each, imported by the writer and by every reader (the trainer, the GA's fitness
step, the analysis, the tests' fixtures), so that a reader never re-wraps JSON errors of its own.
Nothing here imports torch, MuJoCo or the GA's operators.
"""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gaher.atomic import write_json_atomic

RUN_JSON = "run.json"
PROGRESS_CSV = "progress.csv"
FINE_TESTS_CSV = "fine_tests.csv"
"""The finer tests of ``test_every_cycles``: one row per test, beside progress.csv's epoch tests."""
EPISODE_STATS_CSV = "episode_stats.csv"
"""Per-epoch means of an env's own episode statistics (DoorOpening's door angle), where it keeps any."""
EPOCH, ENV_STEPS, WALL_S, TEST_SUCCESS = "epoch", "env_steps", "wall_s", "test/success_rate"
PROGRESS_COLUMNS: tuple[str, ...] = (
    EPOCH, ENV_STEPS, "episodes", "updates", WALL_S, TEST_SUCCESS, "train/success_rate",
    "test/mean_Q", "train/critic_loss", "train/actor_loss",
)
"""progress.csv's columns, one row per epoch (baselines' names): gaher.trainer writes them,
gaher.records, gaher.status and the analysis read them by these names."""
WALL_CLOCK_COLUMNS: tuple[str, ...] = (WALL_S,)
"""The columns that differ between two runs of the same seed."""
WEIGHTS_NPZ = "weights.npz"
"""The final networks and normaliser statistics, written by `gaher train --save-weights`."""
TRAIN_LOCK = ".gaher-train.lock"
"""The lock a running `gaher train` holds in its run directory (gaher.trainer; gaher.status reads it)."""
TRAINED_STATUSES = ("ok", "diverged")
"""Statuses of a training that finished: 'ok' (reached the cap or the threshold) or 'diverged'."""
GA_FORMAT = "gaher.ga/1"


class RecordError(ValueError):
    """A record file is missing, unreadable or malformed; the message names the file."""


def read_json_object(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON object in ``path``, or a RecordError naming the file."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RecordError(f"{path} does not exist") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise RecordError(f"cannot read {path}: {err}") from None
    if not isinstance(data, dict):
        raise RecordError(f"{path} does not hold a JSON object")
    return data


@dataclass
class RunRecord:
    """``run.json`` of one training: what it trained, how it ended, with what software.

    Written once, atomically, when the run ends (also when it fails: status 'error' and the
    message), so its presence means the run is over.
    """

    config: dict[str, Any]
    stop_at: float
    status: str = "ok"
    message: str = ""
    epochs_to_threshold: int | None = None
    env_steps_to_threshold: int | None = None
    epochs_run: int = 0
    final_test_success: float | None = None
    best_test_success: float | None = None
    versions: dict[str, str] = field(default_factory=dict)
    git_commit: str | None = None
    wall_s: float | None = None
    # Env steps at the first of the finer tests (config test_every_cycles) that reached stop_at.
    fine_env_steps_to_threshold: int | None = None

    def to_dict(self) -> dict[str, Any]:
        record = dataclasses.asdict(self)
        if "test_every_cycles" not in self.config:  # no finer tests: the key would only mislead
            del record["fine_env_steps_to_threshold"]
        return record

    def write(self, run_dir: str | os.PathLike[str]) -> None:
        write_json_atomic(Path(run_dir) / RUN_JSON, self.to_dict())

    @classmethod
    def read(cls, run_dir: str | os.PathLike[str]) -> RunRecord:
        """The record in ``run_dir/run.json``; a RecordError names the file if it is not one."""
        path = Path(run_dir) / RUN_JSON
        data = read_json_object(path)
        known = {f.name for f in dataclasses.fields(cls)}
        missing = sorted({"config", "stop_at", "status"} - set(data))
        if missing:
            raise RecordError(f"{path} is not a training record: no {', '.join(missing)}")
        if not isinstance(data["config"], dict):
            raise RecordError(f"{path}: config is not a mapping")
        return cls(**{k: v for k, v in data.items() if k in known})


def check_run_files(run_dir: str | os.PathLike[str]) -> None:
    """Refuse a finished training whose files disagree: a damaged run.json, or a progress.csv
    without one row per epoch that run.json says it ran (a truncated or replaced file).

    A directory with no run.json (a training not run yet) and a GA cache stub pass: there is
    nothing to compare. RecordError names the file.
    """
    path = Path(run_dir) / RUN_JSON
    if not path.exists():
        return
    data = read_json_object(path)
    if data.get("status") not in TRAINED_STATUSES:
        return
    epochs_run = data.get("epochs_run")
    progress = Path(run_dir) / PROGRESS_CSV
    if epochs_run == 0 and not progress.exists():
        return  # diverged in its first epoch: nothing was logged
    try:
        lines = progress.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise RecordError(f"cannot read {progress}: {err}") from None
    rows = len(lines) - 1 if lines else 0
    if rows != epochs_run:
        raise RecordError(f"{progress} has {rows} epoch row(s), {path} says the run ran {epochs_run}")


def check_ga_file(data: Any, kind: str, what: str) -> dict[str, Any]:
    """Refuse anything but a GA file of ``kind`` ('population' or 'assessed')."""
    if not isinstance(data, dict) or data.get("format") != GA_FORMAT:
        raise RecordError(f"{what} is not a GA file (format {GA_FORMAT!r} expected)")
    if data.get("kind") != kind:
        raise RecordError(f"{what} has kind {data.get('kind')!r}; this step needs kind {kind!r}")
    return data
