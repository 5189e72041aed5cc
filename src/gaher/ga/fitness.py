"""Fitness from a trainer's run.json, and the checks that make it trustworthy.

A run that cannot be read, failed, or was trained with other parameters stops the GA step with
an error naming the run directory: the original code silently reused the previous result when a
training crashed, and that must never happen here.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from gaher.ga.config import fitness_kind, train_seeds
from gaher.ga.population import GAError, Outcome
from gaher.records import RUN_JSON, RecordError, read_json_object


def _is_count(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 1


def _is_real(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if _is_real(a) and _is_real(b):
        return math.isclose(a, b, rel_tol=0.0, abs_tol=1e-9)
    return bool(a == b)


def read_run_json(run_dir: str | os.PathLike[str], individual_id: str) -> dict[str, Any]:
    """The parsed ``run_dir/run.json``, or a GAError that names the run and the individual."""
    path = Path(run_dir) / RUN_JSON
    if not path.exists():
        raise GAError(f"run {run_dir} (individual {individual_id}): no run.json; the training did not finish")
    try:
        return read_json_object(path)
    except RecordError as err:
        raise GAError(f"run {run_dir} (individual {individual_id}): {err}") from None


def fitness_of_run(record: dict[str, Any], never_reached: str, where: str, kind: str = "epochs",
                   cap: int | None = None) -> float:
    """The fitness of a finished training; 0 for a diverged run.

    kind 'epochs' (the paper): 1 / epochs_to_threshold; 'env_steps': 1 / the env steps at the first
    finer test that reached the threshold. A run that never reached it, or that racing stopped
    first, scores per ``never_reached``: 'zero' 0, 'one_over_max' 1 / ``cap`` (the GA's training
    cap, as the original code's 1/50; default the run's own epochs).
    """
    status = record.get("status")
    if status == "diverged":
        return 0.0
    if status != "ok":
        raise GAError(f"{where}: status {status!r}, expected 'ok' or 'diverged'")
    field = "epochs_to_threshold" if kind == "epochs" else "fine_env_steps_to_threshold"
    if kind != "epochs" and field not in record:
        raise GAError(f"{where}: no {field}: the run was trained without finer tests")
    value = record.get(field)
    if value is None:
        if never_reached == "zero":
            return 0.0
        max_epochs = cap if cap is not None else record.get("config", {}).get("epochs")
        if not _is_count(max_epochs):
            raise GAError(f"{where}: config.epochs = {max_epochs!r} is not a positive integer")
        return 1.0 / max_epochs
    if not _is_count(value):
        raise GAError(f"{where}: {field} = {value!r} is not a positive integer or null")
    return 1.0 / value


def run_outcome(run_dir: str | os.PathLike[str], individual: dict[str, Any], config: dict[str, Any],
                expected: dict[str, Any] | None = None) -> Outcome:
    """The outcome of a trained individual, after checking its run really trained its parameters."""
    ident = individual["id"]
    where = f"run {run_dir} (individual {ident})"
    record = read_run_json(run_dir, ident)
    status = record.get("status")
    if status == "error":
        raise GAError(f"{where} failed (status 'error'): {record.get('message') or 'no message'}")
    if status == "cached":
        raise GAError(f"{where}: run.json is a cache stub, but this individual had to be trained")
    run_config = record.get("config")
    if not isinstance(run_config, dict):
        raise GAError(f"{where}: run.json has no config")
    if expected is None:
        expected = {**config["train"], **individual["params"], "seed": config["train_seed"]}
    for name, value in expected.items():
        got = run_config.get(name, "<missing>")
        if not _same(got, value):
            raise GAError(f"{where}: the run was trained with {name} = {got!r}, "
                          f"but individual {ident} has {name} = {value!r}")
    # With train_seeds (mean_epochs) one seed's fitness is only informative: seed_outcomes scores the candidate.
    kind = "env_steps" if fitness_kind(config) == "env_steps" else "epochs"
    return {
        "status": status,
        "fitness": fitness_of_run(record, config["never_reached"], where, kind, config["train"].get("epochs")),
        "epochs_to_threshold": record.get("epochs_to_threshold"),
        "env_steps_to_threshold": record.get("env_steps_to_threshold"),
        "run": str(run_dir),
    }


def cached_stub(individual: dict[str, Any]) -> dict[str, Any]:
    """The run.json that ``gaher ga evaluate`` writes, instead of training, for a cached individual."""
    return {"status": "cached", "cached_from": individual["cached_from"], "individual": individual["id"]}


def check_cached_stub(run_dir: str | os.PathLike[str], individual: dict[str, Any]) -> None:
    """Refuse a cached individual's run directory unless it holds the stub written for it."""
    record = read_run_json(run_dir, individual["id"])
    if record.get("status") == "error":
        raise GAError(f"run {run_dir} (individual {individual['id']}) failed (status 'error'): "
                      f"{record.get('message') or 'no message'}")
    if record != cached_stub(individual):
        raise GAError(f"run {run_dir}: expected the cache stub {cached_stub(individual)}, found "
                      f"status {record.get('status')!r} for {record.get('individual')!r}")


# ---------------------------------------------------------------- train_seeds: k seeds per candidate


def counted_epochs(record: dict[str, Any] | Outcome, cap: int) -> int:
    """What one seed's training counts in the mean: its epochs to the threshold, or ``cap + 1`` when
    it never reached it or diverged (a lower bound on its true epochs, so a never-learner is worse
    than any learner and its cost is not hidden)."""
    value = record.get("epochs_to_threshold") if record.get("status") == "ok" else None
    return value if _is_count(value) else cap + 1


def fitness_bound(counted: list[int], k: int) -> float:
    """The most a candidate can still score with ``counted`` epochs on its first seeds: 1 / the mean
    with each remaining seed at 1 epoch (its exact fitness once all k have trained)."""
    return k / (sum(counted) + (k - len(counted)))


def best_so_far(cache: dict[str, Any]) -> float | None:
    """The best fitness the generation's seeds race against: the cache's (every earlier generation)."""
    return max((entry["fitness"] for entry in cache.values()), default=None)


def raced_off(counted: list[int], k: int, best: float | None) -> bool:
    """Racing across seeds: skip the next seed once even its best case cannot beat ``best``.

    A raced candidate scores :func:`fitness_bound`, at most ``best``, and ties go to the earlier
    candidate, so racing never changes which candidate is a run's best; it only stops paying for
    the seeds of candidates that cannot be."""
    return best is not None and len(counted) < k and fitness_bound(counted, k) <= best


def seed_race(earlier: list[dict[str, Any]], k: int, cap: int, best: float | None) -> tuple[list[int], bool]:
    """The counted epochs of a candidate's earlier seeds that trained, and whether its next seed is
    raced off (an earlier one was, or :func:`raced_off`). ``earlier``: those seeds' run.json records
    or outcomes, in order. The one rule ``gaher ga evaluate`` applies and ``gaher ga assess`` checks."""
    counted = [counted_epochs(record, cap) for record in earlier if record.get("status") != "raced"]
    return counted, any(record.get("status") == "raced" for record in earlier) or raced_off(counted, k, best)


def raced_stub(individual: dict[str, Any], seed: int, counted: list[int], k: int, best: float) -> dict[str, Any]:
    """The run.json ``gaher ga evaluate`` writes, instead of training, for a raced-off seed."""
    return {"status": "raced", "individual": individual["id"], "seed": seed, "counted_epochs": counted,
            "fitness_bound": fitness_bound(counted, k), "best_so_far": best}


def seed_outcomes(run_dirs: list[str], individual: dict[str, Any], population: dict[str, Any],
                  settings: list[dict[str, Any]]) -> Outcome:
    """A candidate's outcome over its ``train_seeds``: each seed's run checked (its parameters and
    seed, or the raced stub racing must have written, exactly where racing stops), then fitness
    1 / mean counted epochs, or the bound of a raced candidate."""
    config = population["config"]
    seeds, cap = train_seeds(config), config["train"]["epochs"]
    k, best = len(seeds), best_so_far(population["cache"])
    if len(run_dirs) != k:
        raise GAError(f"individual {individual['id']}: {len(run_dirs)} run directories for its {k} train_seeds")
    per_seed: list[dict[str, Any]] = []
    for seed, run_dir, expected in zip(seeds, run_dirs, settings, strict=True):
        where = f"run {run_dir} (individual {individual['id']}, seed {seed})"
        counted, stop = seed_race(per_seed, k, cap, best)
        if stop:
            stub = read_run_json(run_dir, individual["id"])
            if stub != raced_stub(individual, seed, counted, k, best):
                raise GAError(f"{where}: racing stops this seed (bound {fitness_bound(counted, k):.6g} <= best "
                              f"{best:.6g}), but run.json is not its raced stub (status {stub.get('status')!r})")
            per_seed.append({"seed": seed, "status": "raced", "epochs_to_threshold": None,
                             "env_steps_to_threshold": None, "run": str(run_dir)})
            continue
        outcome = run_outcome(run_dir, individual, config, expected)
        per_seed.append({"seed": seed, **{f: outcome[f] for f in ("status", "epochs_to_threshold",
                                                                   "env_steps_to_threshold", "run")}})
    counted, _ = seed_race(per_seed, k, cap, best)
    raced = len(counted) < k
    return {
        "status": "raced" if raced else "ok",
        "fitness": fitness_bound(counted, k),
        "epochs_to_threshold": None,
        "env_steps_to_threshold": None,
        "run": str(Path(run_dirs[0]).parent),
        "mean_epochs": None if raced else sum(counted) / k,
        "seeds": per_seed,
    }
