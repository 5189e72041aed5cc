"""Read raw logs (run directories, GA population files) into tidy pandas frames.

The analysis's one reader of the raw logs; the layout itself is gaher.layout's and the records'
formats gaher.records'. Where a run came from (its experiment variant, its GA run) is read from its
place in the layout; what it trained (task, seed, parameters) from its own run.json, which must
hold what the place names (the task, the seed, the polyak value or named parameter set).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from gaher import layout
from gaher.analysis.metrics import to_threshold
from gaher.config import SEARCHED_PARAMS
from gaher.layout import COMPARE, RUN_FAMILIES, TAU_SWEEP
from gaher.param_sets import PARAM_SETS
from gaher.records import (
    ENV_STEPS,
    EPOCH,
    PROGRESS_CSV,
    RUN_JSON,
    TEST_SUCCESS,
    TRAINED_STATUSES,
    RecordError,
    RunRecord,
    check_ga_file,
    read_json_object,
)

FAMILIES: tuple[str, ...] = RUN_FAMILIES
"""Run families (gaher.layout): the polyak sweep and the comparison."""


RUN_COLUMNS: tuple[str, ...] = (
    "family", "task", "variant", "method", "ga_seed", "seed", "status", "epochs_to_threshold",
    "env_steps_to_threshold", "epochs_run", "max_epochs", "stop_at", "workers", *SEARCHED_PARAMS, "run_dir",
)
CURVE_COLUMNS: tuple[str, ...] = ("family", "task", "variant", "method", "ga_seed", "seed", "polyak", "stop_at",
                                  "epoch", "env_steps", "success")
GA_PROGRESS_COLUMNS: tuple[str, ...] = (
    "experiment", "task", "ga_seed", "generation", "individuals", "trained", "cached", "env_steps_trained",
    "best_fitness", "mean_fitness", "population_mean_fitness", "population_best_fitness", "best_so_far",
)
GA_BEST_COLUMNS: tuple[str, ...] = (
    "experiment", "task", "ga_seed", "id", "generation", "fitness", "epochs_to_threshold",
    "env_steps_to_threshold", "train_runs", "train_reached", "trainings", "generations", "searched",
    *SEARCHED_PARAMS,
)
"""A best on several training seeds (``train_seeds``) has no one epochs_to_threshold (null, its
fitness is over the seeds): train_runs counts its training runs, train_reached those that reached
the threshold, so that bests of one seed and of several compare in one unit."""

INT_COLUMNS: tuple[str, ...] = (
    "ga_seed", "seed", "epochs_to_threshold", "env_steps_to_threshold", "epochs_run", "max_epochs", "workers",
    "generation", "generations", "trainings", "individuals", "trained", "cached", "train_runs", "train_reached",
)
"""Integer columns of the tidy tables; nullable (Int64), so a run that never reached the threshold
has an empty cell, not a float NaN that turns every other count into '6.0'."""



def with_int_columns(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with its INT_COLUMNS as nullable integers."""
    return frame.astype({c: "Int64" for c in INT_COLUMNS if c in frame.columns})


class LogError(ValueError):
    """A raw log is missing, unreadable or inconsistent; the message names the file."""


def run_dir(path: str | os.PathLike[str]) -> Path:
    """The run directory of ``path``, which may name the directory or its run.json."""
    path = Path(path)
    return path.parent if path.name == RUN_JSON else path


def read_json(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A JSON object from ``path``, or a LogError naming the file."""
    try:
        return read_json_object(path)
    except RecordError as err:
        raise LogError(str(err)) from None


def parse_variant(variant: str) -> tuple[str, int | None]:
    """A named parameter set -> (its name, None), e.g. 'original'; 'polyak_gamma-ga3' -> ('polyak_gamma', 3)."""
    try:
        return layout.parse_variant(variant, tuple(PARAM_SETS))
    except layout.LayoutError as err:
        raise LogError(str(err)) from None


def _read_progress(directory: Path, epochs_run: int) -> pd.DataFrame:
    path = directory / PROGRESS_CSV
    if epochs_run == 0 and not path.exists():
        # A run that diverged in its first epoch logged no epoch at all.
        return pd.DataFrame({"epoch": [], "env_steps": [], "success": []})
    try:
        frame = pd.read_csv(path, usecols=[EPOCH, ENV_STEPS, TEST_SUCCESS])
    except (OSError, ValueError) as err:
        raise LogError(f"cannot read {path}: {err}") from None
    return frame.rename(columns={TEST_SUCCESS: "success"})


def _check_directory_agrees(directory: Path, where: dict[str, str], config: dict[str, Any], variant: str) -> None:
    """The run's directory (task, seed, polyak or parameter set) names what its run.json's config holds:
    a run copied or renamed into another run's place is refused, not read under the wrong label."""
    expected: dict[str, Any] = {"task": where["task"], "seed": int(where["seed"])}
    rounded = set()  # a sweep directory names its polyak with two decimals (gaher.layout)
    if "polyak" in where:
        expected["polyak"] = float(where["polyak"])
        rounded.add("polyak")
    expected.update(PARAM_SETS.get(variant, {}))
    for name, value in expected.items():
        held = config.get(name)
        if (round(float(held), 2) if name in rounded else held) != value:
            raise LogError(f"{directory}: its directory names {name} = {value!r}, its run.json's config holds {held!r}")


def _run_row(directory: Path, family: str) -> tuple[dict[str, Any], pd.DataFrame]:
    try:
        run = RunRecord.read(directory)
    except RecordError as err:
        raise LogError(str(err)) from None
    if run.status not in TRAINED_STATUSES:
        raise LogError(f"{directory}: status {run.status!r}; a {family} run must be one of {TRAINED_STATUSES}")
    config = run.config
    try:
        where = layout.parse_run(directory, family)
    except layout.LayoutError as err:
        raise LogError(str(err)) from None
    variant = where.get("variant", f"polyak{where.get('polyak')}")
    _check_directory_agrees(directory, where, config, variant)
    method, ga_seed = parse_variant(variant) if family == COMPARE else (TAU_SWEEP, None)
    progress = _read_progress(directory, run.epochs_run)
    stop_at = float(run.stop_at)
    epoch, steps = to_threshold(progress["epoch"], progress["env_steps"], progress["success"], stop_at)
    if (epoch, steps) != (run.epochs_to_threshold, run.env_steps_to_threshold):
        raise LogError(f"{directory}: progress.csv first reaches {stop_at} at epoch {epoch} ({steps} steps), "
                       f"run.json says {run.epochs_to_threshold} ({run.env_steps_to_threshold} steps)")
    row = {
        "family": family, "task": config["task"], "variant": variant, "method": method, "ga_seed": ga_seed,
        "seed": config["seed"], "status": run.status, "epochs_to_threshold": epoch, "env_steps_to_threshold": steps,
        "epochs_run": len(progress), "max_epochs": config.get("epochs"), "stop_at": stop_at,
        "workers": config.get("workers"), **{name: config[name] for name in SEARCHED_PARAMS},
        "run_dir": directory.as_posix(),
    }
    curve = progress.assign(**{k: row[k] for k in CURVE_COLUMNS if k in row})
    return row, curve


def load_runs(paths: Iterable[str | os.PathLike[str]], family: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(runs, curves) of the training runs at ``paths`` (run dirs or their run.json).

    runs: one row per run, RUN_COLUMNS; epochs and env steps to the threshold are recomputed from
    progress.csv and must agree with run.json. curves: one row per run and epoch, CURVE_COLUMNS.
    """
    if family not in FAMILIES:
        raise LogError(f"unknown run family {family!r}; choose one of {FAMILIES}")
    rows, curves = [], []
    for path in paths:
        row, curve = _run_row(run_dir(path), family)
        rows.append(row)
        curves.append(curve)
    runs = pd.DataFrame(rows, columns=list(RUN_COLUMNS))
    curve_frame = pd.concat(curves, ignore_index=True) if curves else pd.DataFrame(columns=list(CURVE_COLUMNS))
    order = ["task", "variant", "seed"]
    runs = with_int_columns(runs).sort_values(order, kind="stable", ignore_index=True)
    curve_frame = with_int_columns(curve_frame[list(CURVE_COLUMNS)])
    return runs, curve_frame.sort_values([*order, "epoch"], kind="stable", ignore_index=True)


def _ga_location(directory: Path) -> tuple[str, str, int]:
    try:
        return layout.parse_ga_run(directory)
    except layout.LayoutError as err:
        raise LogError(str(err)) from None


def _read_assessed(path: Path) -> dict[str, Any]:
    try:
        return check_ga_file(read_json(path), "assessed", str(path))
    except RecordError as err:
        raise LogError(str(err)) from None


def _env_steps_trained(ga_dir: Path, data: dict[str, Any]) -> int:
    """Env steps the generation's trainings ran, each its progress.csv's last row. Cache hits,
    raced-off seeds and synthetic fitness train nothing; a run that diverged before its first epoch ended has no rows
    (its partial epoch is not counted)."""
    total = 0
    seeds = data["config"].get("train_seeds")
    for ind in data["individuals"]:
        if ind["evaluation"] != "train" or ind["status"] == "synthetic":
            continue
        statuses = [s["status"] for s in ind["seeds"]] if seeds is not None else [ind["status"]]
        for status, run_dir in zip(statuses, layout.ga_individual_dirs(data["generation"], ind["index"], seeds),
                                   strict=True):
            progress = ga_dir / run_dir / PROGRESS_CSV
            if status == "raced" or (status == "diverged" and not progress.exists()):
                continue
            try:
                steps = pd.read_csv(progress, usecols=[ENV_STEPS])[ENV_STEPS]
            except (OSError, ValueError) as err:
                raise LogError(f"cannot read the env steps of {progress}: {err}") from None
            total += int(steps.iloc[-1]) if len(steps) else 0
    return total


def _ga_progress_rows(experiment: str, task: str, ga_seed: int, ga_dir: Path,
                      files: list[dict[str, Any]]) -> list[dict]:
    rows, best_so_far = [], -np.inf
    for data in sorted(files, key=lambda f: f["generation"]):
        fitness = np.array([ind["fitness"] for ind in data["individuals"]], dtype=float)
        members = np.array([m["fitness"] for m in data["population"]], dtype=float)
        best_so_far = max(best_so_far, float(fitness.max()))
        rows.append({
            "experiment": experiment, "task": task, "ga_seed": ga_seed, "generation": data["generation"],
            "individuals": int(fitness.size), "trained": data["summary"].get("trainings", data["summary"]["trained"]),
            "cached": data["summary"]["cached"], "env_steps_trained": _env_steps_trained(ga_dir, data),
            "best_fitness": float(fitness.max()),
            "mean_fitness": float(fitness.mean()), "population_mean_fitness": float(members.mean()),
            "population_best_fitness": float(members.max()), "best_so_far": best_so_far,
        })
    return rows


def _train_runs(best: dict[str, Any]) -> dict[str, int]:
    """train_runs and train_reached of a best.json: its per-seed runs (``seeds``), else its one run."""
    seeds = best.get("seeds") or [best]
    return {"train_runs": len(seeds),
            "train_reached": sum(seed.get("epochs_to_threshold") is not None for seed in seeds)}


def load_ga(assessed: Iterable[str | os.PathLike[str]],
            best: Iterable[str | os.PathLike[str]]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(progress, best) of the GA runs whose genNNN.assessed.json and best.json files are given.

    progress: one row per GA run and generation, GA_PROGRESS_COLUMNS (fitness of the generation's
    individuals, of the population after assessment, and the best so far; the env steps its
    trainings ran, read from their progress.csv beside the assessed file). best: one row per GA
    run, GA_BEST_COLUMNS, with the six parameters of its best individual and which were searched.
    """
    by_dir: dict[Path, list[dict[str, Any]]] = {}
    for path in map(Path, assessed):
        by_dir.setdefault(path.parent, []).append(_read_assessed(path))
    progress, best_rows = [], []
    for path in map(Path, best):
        if path.parent not in by_dir:
            raise LogError(f"{path}: no genNNN.assessed.json of its GA run was given")
        files = by_dir.pop(path.parent)
        experiment, path_task, ga_seed = _ga_location(path.parent)
        config = files[0]["config"]
        task = config["train"].get("task", path_task)
        record = read_json(path)
        progress.extend(_ga_progress_rows(experiment, task, ga_seed, path.parent, files))
        best_rows.append({
            "experiment": experiment, "task": task, "ga_seed": ga_seed, "id": record["id"],
            "generation": record["generation"], "fitness": record["fitness"],
            "epochs_to_threshold": record.get("epochs_to_threshold"),
            "env_steps_to_threshold": record.get("env_steps_to_threshold"), **_train_runs(record),
            "trainings": record.get("trainings"),
            "generations": len(files), "searched": ";".join(config["searched"]),
            **{name: record["params"][name] for name in SEARCHED_PARAMS},
        })
    if by_dir:
        raise LogError(f"assessed files without a best.json: {', '.join(sorted(map(str, by_dir)))}")
    keys = ["experiment", "task", "ga_seed"]
    progress_frame = pd.DataFrame(progress, columns=list(GA_PROGRESS_COLUMNS))
    best_frame = pd.DataFrame(best_rows, columns=list(GA_BEST_COLUMNS))
    return (with_int_columns(progress_frame).sort_values([*keys, "generation"], ignore_index=True),
            with_int_columns(best_frame).sort_values(keys, ignore_index=True))
