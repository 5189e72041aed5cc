"""A synthetic tree of raw logs, laid out exactly where the workflow's input functions look.

The paths come from the workflow itself: a throw-away Snakefile includes workflow/rules/common.smk
with the given config files and dumps what tau_sweep_runs(), every_ga_run(), ga_assessed_files(),
ga_best_file() and compare_runs() return. GA runs are real GA files (gaher.ga.run_synthetic with
each run's own GA config); run directories hold a progress.csv of a made-up, deterministic curve and
a run.json that agrees with it. Used by the tests only; never written under results/.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

from gaher.atomic import write_json_atomic, write_text_atomic
from gaher.config import ORIGINAL_PARAMS
from gaher.ga.synthetic import run_synthetic
from gaher.param_sets import PARAM_SETS
from gaher.records import RunRecord
from gaher.trainer import progress_csv

REPO = Path(__file__).resolve().parents[3]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))

_DUMP = """
from snakemake.utils import validate

validate(config, {schema!r})


include: {common!r}


import json

_ga = [[e, t, s, GA_CONFIGS[(e, t, s)], ga_assessed_files(e, t, s), ga_best_file(e, t, s),
        ga_config_file(e, t, s), ga_population_files(e, t, s), ga_run_files(e, t, s)]
       for e, t, s in every_ga_run()]
_compare = [[t, p] for t in compare_tasks() for p in compare_runs(t)]
with open({out!r}, "w") as _f:
    json.dump({{"results_dir": R, "tau_sweep": tau_sweep_runs(), "ga": _ga, "compare": _compare,
               "stop_at": config["train"]["stop_at"]}}, _f)


rule nothing:
    output:
        []
"""


def workflow_paths(configfiles: list[Path], tmp: Path, workdir: Path) -> dict[str, Any]:
    """What the workflow's input functions return for these config files (later ones override),
    with Snakemake running in ``workdir`` (a copy of the workflow: it writes .snakemake/ there)."""
    snakefile, out = workdir / "dump.smk", tmp / "paths.json"
    snakefile.write_text(_DUMP.format(schema=str(workdir / "workflow/schemas/config.schema.yaml"),
                                      common=str(workdir / "workflow/rules/common.smk"), out=str(out)))
    cmd = [SNAKEMAKE, "-s", str(snakefile), "-d", str(workdir), "-n", "--cores", "1", "--quiet", "all",
           "--configfile", *map(str, configfiles)]
    subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=60)
    return json.loads(out.read_text())


def curve(speed: float, epochs: int) -> list[float]:
    """A made-up success curve: 1 - exp(-speed * epoch), on the 0.1 grid of ten test episodes."""
    return [round(1.0 - math.exp(-speed * e), 1) for e in range(1, epochs + 1)]


def write_run(directory: Path, task: str, seed: int, params: dict[str, float], speed: float, epochs: int,
              stop_at: float, steps_per_epoch: int = 1000) -> None:
    """progress.csv and run.json of one run that trained every epoch (as the workflow's --no-stop)."""
    success = curve(speed, epochs)
    rows = [{"epoch": e, "env_steps": e * steps_per_epoch, "episodes": e * 20, "updates": e * 40, "wall_s": e * 1.5,
             "test/success_rate": s, "train/success_rate": s, "test/mean_Q": -1.0, "train/critic_loss": 0.1,
             "train/actor_loss": 0.2} for e, s in enumerate(success, start=1)]
    write_text_atomic(directory / "progress.csv", progress_csv(rows))
    reached = next((e for e, s in enumerate(success, start=1) if s >= stop_at), None)
    RunRecord(
        config={"task": task, "seed": seed, "epochs": epochs, "workers": 1, "stop_at": stop_at, **params},
        stop_at=stop_at, epochs_to_threshold=reached,
        env_steps_to_threshold=None if reached is None else reached * steps_per_epoch, epochs_run=epochs,
        final_test_success=success[-1], best_test_success=max(success),
    ).write(directory)


def _parts(run_json: str) -> tuple[str, str, int]:
    """(task, variant-or-polyak directory, seed) of .../{task}/{variant}/seed{seed}/run.json."""
    path = Path(run_json)
    return path.parents[2].name, path.parents[1].name, int(path.parent.name.removeprefix("seed"))


def write_fake_tree(paths: dict[str, Any], epochs: int = 8) -> None:
    """Every raw log the workflow's analysis reads, for the configs ``paths`` was dumped from."""
    stop_at = paths["stop_at"]
    for run_json in paths["tau_sweep"]:
        task, polyak_dir, seed = _parts(run_json)
        polyak = float(polyak_dir.removeprefix("polyak"))
        params = {**ORIGINAL_PARAMS, "polyak": polyak}
        write_run(Path(run_json).parent, task, seed, params, 0.1 + 0.5 * (1 - polyak) + 0.02 * seed, epochs,
                  stop_at)
    best = {}
    for experiment, task, ga_seed, config, assessed, best_file, config_file, populations, runs in paths["ga"]:
        ga_dir = Path(best_file).parent
        _, record = run_synthetic(config, "synthetic-distance", ga_dir)
        expected = {Path(p).name for p in [*assessed, *populations]} | {Path(best_file).name}
        written = {p.name for p in ga_dir.iterdir() if p.suffix == ".json"}
        assert expected <= written, f"the synthetic GA wrote {sorted(written)}, the workflow reads {sorted(expected)}"
        write_json_atomic(config_file, config)
        for run_json in runs:  # the analysis reads the assessed files; the runs need only exist
            write_json_atomic(run_json, {"status": "synthetic", "config": config["train"]})
        best[f"{experiment}-ga{ga_seed}", task] = record["params"]
    for task, run_json in paths["compare"]:
        _, variant, seed = _parts(run_json)
        if variant in PARAM_SETS:
            params, speed = PARAM_SETS[variant], 0.15 + 0.05 * list(PARAM_SETS).index(variant)
        else:
            params, speed = best[variant, task], 0.3 + 0.1 * int(variant.rsplit("-ga", 1)[1]) + 0.05 * (seed % 3)
        write_run(Path(run_json).parent, task, seed, dict(params), speed, epochs, stop_at)
