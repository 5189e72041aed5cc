"""A workflow config checked in one place, before any job: by the Snakefile and by ``gaher config``.

First against its JSON schema, with one line that names the field (Snakemake's validate() reports
an unknown key with a dump of the whole schema, and JSON schema counts 2.0 as an integer, so
``epochs: 2.0`` would fail only inside the jobs): unknown keys (with the nearest known one), wrong
types, integral floats where an integer is meant, out-of-range values. Then, with the schema's
defaults filled, what no schema can say (``plan_workflow``): tasks that exist, parameter sets
that exist, GA configs the GA (and its trainings TrainConfig) accept, held-out seeds no GA trained
on. ``plan_workflow`` also returns the GA runs it checked, which common.smk's input functions read,
so the Snakefile and ``gaher config`` accept and refuse the same configs. ``gaher config FILE...``
also names the file and line of a YAML error, which Snakemake's own message does not.
"""

from __future__ import annotations

import difflib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from gaher.config import ORIGINAL_PARAMS, ConfigError, TrainConfig
from gaher.ga import GAConfigError, evaluations_in_generation, load_ga_config, planned_trainings
from gaher.ga.config import train_seeds
from gaher.layout import GA_CONFIG_BLOCKS, GA_EXPERIMENTS, RANDOM_SEARCH
from gaher.param_sets import param_set
from gaher.tasks import TASKS


class ConfigFileError(ValueError):
    """A config file or value is unusable; the message names the file or the field."""


class WorkflowConfigError(ConfigFileError):
    """The config passed the schema but is still unusable; the message names the field."""


def load_yaml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A YAML mapping from ``path``, or a ConfigFileError naming the file (and line)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise ConfigFileError(f"{path}: cannot read: {err.strerror or err}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}:" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err)
        raise ConfigFileError(f"{path}: not valid YAML:{where} {problem}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigFileError(f"{path}: a config file holds a mapping of keys, not a {type(data).__name__}")
    return data


def _strict_validator(schema: dict[str, Any]) -> jsonschema.protocols.Validator:
    base = jsonschema.Draft202012Validator
    # JSON schema's integer includes 2.0; a training option must be written 2.
    checker = base.TYPE_CHECKER.redefine(
        "integer", lambda _, value: isinstance(value, int) and not isinstance(value, bool))
    return jsonschema.validators.extend(base, type_checker=checker)(schema)


def _field(path: Any) -> str:
    parts = [f"[{p}]" if isinstance(p, int) else f".{p}" for p in path]
    return "".join(parts).lstrip(".") or "(top level)"


def _message(error: jsonschema.ValidationError) -> str:
    field = _field(error.absolute_path)
    if error.validator == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(known))
        close = {u: difflib.get_close_matches(u, known, n=1) for u in unknown}
        hints = ", ".join(f"{u!r}" + (f" (did you mean {c[0]!r}?)" if c else "") for u, c in close.items())
        where = ": unknown top-level key" if field == "(top level)" else f" {field}: unknown key"
        return f"{where.lstrip()} {hints}; known: {', '.join(known)}"
    if error.validator == "type" and isinstance(error.instance, float) and "integer" in str(error.validator_value):
        return f"{field} = {error.instance!r} must be an integer (write {int(error.instance)}, not {error.instance})" \
            if float(error.instance).is_integer() else f"{field} = {error.instance!r} must be an integer"
    return f"{field} = {error.instance!r}: {error.message}"


def check_config(config: dict[str, Any], schema_path: str | os.PathLike[str]) -> None:
    """Raise ConfigFileError with one line for the first problem of ``config`` (None when valid)."""
    schema = load_yaml(schema_path)
    errors = sorted(_strict_validator(schema).iter_errors(config), key=lambda e: len(e.absolute_path))
    if errors:
        message = _message(errors[0])
        raise ConfigFileError(f"config{'' if message.startswith(':') else ' '}{message}")
    results_dir = config.get("results_dir")
    if isinstance(results_dir, str) and os.path.exists(results_dir) and not os.path.isdir(results_dir):
        raise ConfigFileError(f"config results_dir = {results_dir!r}: exists and is not a directory; "
                              "name a directory (it is created if missing)")


def merged(paths: list[str | os.PathLike[str]]) -> dict[str, Any]:
    """The config files merged as Snakemake merges --configfile: mappings key by key, the rest replaced."""
    def update(base: dict[str, Any], new: dict[str, Any]) -> None:
        for key, value in new.items():
            if isinstance(value, dict) and isinstance(base.get(key), dict):
                update(base[key], value)
            else:
                base[key] = value

    config: dict[str, Any] = {}
    for path in paths:
        update(config, load_yaml(path))
    return config


# ---------------------------------------------------------------- beyond the schema (defaults filled)

GARunKey = tuple[str, str, int]
"""(experiment, task, ga_seed) of one GA run."""


@dataclass(frozen=True)
class WorkflowPlan:
    """The GA runs of the enabled experiments, each checked by the GA's and TrainConfig's own rules:
    the DAG's shape is fixed from these before any job runs."""

    ga_runs: dict[str, list[tuple[str, int]]] = field(default_factory=dict)
    """experiment -> [(task, ga_seed)]"""
    ga_configs: dict[GARunKey, dict[str, Any]] = field(default_factory=dict)
    """the GA config that `gaher ga init` reads for the run"""
    ga_evaluations: dict[GARunKey, list[int]] = field(default_factory=dict)
    """the run's evaluate jobs per generation"""
    ga_train_seeds: dict[GARunKey, list[int] | None] = field(default_factory=dict)
    """the run's train_seeds, or None (one training per individual)"""


def train_settings(config: dict[str, Any], *blocks: dict[str, Any]) -> dict[str, Any]:
    """Top-level `train`, overridden by each block in turn; a null (n_cycles) means the task's default."""
    settings = dict(config["train"])
    for block in blocks:
        settings.update(block)
    return {k: v for k, v in settings.items() if v is not None}


def compare_settings(config: dict[str, Any], task: str) -> dict[str, Any]:
    """The comparison's training options for ``task``: `train`, `compare.train`, then the task's own."""
    own = config["compare"]["per_task"].get(task, {}).get("train", {})
    return train_settings(config, config["compare"]["train"], own)


def ga_run_config(config: dict[str, Any], experiment: str, task: str, ga_seed: int) -> dict[str, Any]:
    """The GA config that `gaher ga init` reads for one GA run: shared `ga`, then the experiment's `ga`."""
    if experiment == RANDOM_SEARCH and config["random_search"]["match"] is not None:
        return _matched_random_search(config, task, ga_seed)
    shared, override = config["ga"], config[GA_CONFIG_BLOCKS[experiment]]["ga"]
    cfg = {k: v for k, v in shared.items() if k != "train"}
    cfg.update({k: v for k, v in override.items() if k != "train"})
    cfg["searched"] = list(GA_EXPERIMENTS[experiment])
    if experiment == RANDOM_SEARCH:  # the GA's budget and decoding, without selection or breeding
        _as_random_search(cfg)
    cfg["seed"] = int(ga_seed)
    cfg["train"] = {**train_settings(config, shared["train"], override.get("train", {})), "task": task}
    return cfg


def _matched_random_search(config: dict[str, Any], task: str, ga_seed: int) -> dict[str, Any]:
    """Random search as the control of the GA experiment random_search.match: that GA's parameters,
    bounds, cap and training seed, as many trainings as one of its runs plans (gaher.ga.planned_trainings),
    all in one generation (nothing to race against) and from a stream of its own (rng_stream 1)."""
    if config["random_search"]["ga"]:
        raise WorkflowConfigError("config random_search.ga must be {} with random_search.match: the matched "
                                  "experiment's settings are the control's")
    cfg = ga_run_config(config, config["random_search"]["match"], task, ga_seed)
    cfg.pop("race_factor", None)
    try:
        trainings = planned_trainings(cfg)
    except GAConfigError as err:
        raise WorkflowConfigError(f"config random_search.match: {err}") from None
    _as_random_search(cfg)
    cfg.update(rng_stream=1, population_size=trainings, generations=1)
    return cfg


def _as_random_search(cfg: dict[str, Any]) -> None:
    """A GA config turned random search: fresh random genomes every generation, no elites, and no
    breeding operators (it breeds nothing)."""
    cfg.pop("operators", None)
    cfg.update(scheme="random", elitism=0)


def _check_task(field_name: str, task: str) -> None:
    if task not in TASKS:
        raise WorkflowConfigError(f"config {field_name} = {task!r}: unknown task; choose one of: {', '.join(TASKS)}")


def _train_seed_field(config: dict[str, Any], experiment: str) -> str:
    block = GA_CONFIG_BLOCKS[experiment]
    own = config[block]["ga"]
    name = "train_seeds" if "train_seeds" in {**config["ga"], **own} else "train_seed"
    return f"{block}.ga.{name}" if name in own else f"ga.{name}"


def _check_names(config: dict[str, Any]) -> None:
    for i, task in enumerate(config["tau_sweep"]["tasks"]):
        _check_task(f"tau_sweep.tasks[{i}]", task)
    for i, task in enumerate(config["compare"]["tasks"]):
        _check_task(f"compare.tasks[{i}]", task)
    for task in config["compare"]["per_task"]:
        _check_task(f"compare.per_task key {task!r}", task)
    for task in config["resources"]["train_per_task"]:
        _check_task(f"resources.train_per_task key {task!r}", task)
    for i, name in enumerate(config["compare"]["param_sets"]):
        try:
            param_set(name)
        except ValueError as err:
            raise WorkflowConfigError(f"config compare.param_sets[{i}]: {err}") from None
    labels = [arm["label"] for arm in config["study"]["arms"]]
    for i, label in enumerate(labels):
        if label in labels[:i]:
            raise WorkflowConfigError(f"config study.arms[{i}].label = {label!r} is used twice; give each arm its own")
    own = os.path.abspath(config["results_dir"])
    for i, arm in enumerate(config["study"]["arms"]):
        # The study's rules would own the arm's tables too, and rebuild them from this config's runs.
        if os.path.abspath(arm["results_dir"]) == own:
            raise WorkflowConfigError(f"config study.arms[{i}].results_dir = {arm['results_dir']!r} is the study's "
                                      "own results_dir; give the study a results_dir of its own")
    reference = config["study"]["reference"]
    if reference is not None and reference not in labels:
        raise WorkflowConfigError(f"config study.reference = {reference!r}: not an arm's label; choose one of: "
                                  f"{', '.join(labels) or '(no arms)'}")
    for polyak in config["tau_sweep"]["polyaks"]:
        # Directory names carry two decimals (the paper's sweep); a third would silently round.
        if abs(round(polyak, 2) - polyak) > 1e-9:
            raise WorkflowConfigError(f"config tau_sweep.polyaks: {polyak!r} has more than two decimals")


def plan_workflow(config: dict[str, Any]) -> WorkflowPlan:
    """Check what the schema cannot and return the GA runs; a WorkflowConfigError names the field.

    ``config`` is the merged config with the schema's defaults filled (Snakemake's validate())."""
    _check_names(config)
    plan = WorkflowPlan()
    trained_on: dict[GARunKey, list[int]] = {}  # each GA run's training seeds, for the held-out check
    for experiment, block in GA_CONFIG_BLOCKS.items():
        seen = set()
        for i, run in enumerate(config[block]["runs"]):
            _check_task(f"{block}.runs[{i}].task", run["task"])
            if run["task"] in seen:
                raise WorkflowConfigError(f"config {block}.runs[{i}].task = {run['task']!r} is listed twice; "
                                          "give all its GA seeds in one entry")
            seen.add(run["task"])
        if not config[block]["enabled"]:
            continue
        plan.ga_runs[experiment] = [(r["task"], s) for r in config[block]["runs"] for s in r["ga_seeds"]]
        for task, ga_seed in plan.ga_runs[experiment]:
            where = f"GA run {experiment} {task} ga{ga_seed}"
            cfg = ga_run_config(config, experiment, task, ga_seed)
            try:
                full = load_ga_config(cfg)
            except GAConfigError as err:
                raise WorkflowConfigError(f"config ga / {block}.ga ({where}): {err}") from None
            try:  # the trainings' options, as the first evaluation will build them
                TrainConfig.from_dict({**cfg["train"], **ORIGINAL_PARAMS, "seed": full["train_seed"]})
            except ConfigError as err:
                raise WorkflowConfigError(f"config train / ga.train / {block}.ga.train ({where}): {err}") from None
            key = (experiment, task, int(ga_seed))
            plan.ga_configs[key] = cfg
            plan.ga_evaluations[key] = [evaluations_in_generation(full, g) for g in range(full["generations"])]
            plan.ga_train_seeds[key] = full.get("train_seeds")
            trained_on[key] = train_seeds(full)
    if config["compare"]["enabled"]:
        _check_held_out_seeds(config, trained_on)
    return plan


def _check_held_out_seeds(config: dict[str, Any], trained_on: dict[GARunKey, list[int]]) -> None:
    """The comparison's seeds must miss every seed a GA run (random search included) trained on."""
    compare = config["compare"]
    seed_fields = [("compare.seeds", compare["seeds"])] + [
        (f"compare.per_task.{t}.seeds", o["seeds"]) for t, o in compare["per_task"].items() if "seeds" in o]
    for (experiment, _task, _ga_seed), run_seeds in trained_on.items():
        for name, seeds in seed_fields:
            for seed in run_seeds:
                if seed in seeds:
                    raise WorkflowConfigError(
                        f"config {name} and {_train_seed_field(config, experiment)} must be disjoint: seed {seed} "
                        "is in both (the comparison must train on seeds the GA never trained on)")


def check_workflow(config: dict[str, Any], schema_path: str | os.PathLike[str]) -> WorkflowPlan:
    """What the Snakefile does before any job, outside Snakemake (``gaher config``): the schema check,
    the schema's defaults filled by Snakemake's own validate(), then plan_workflow."""
    from snakemake.utils import validate

    check_config(config, schema_path)
    validate(config, str(Path(schema_path).resolve()))
    return plan_workflow(config)
