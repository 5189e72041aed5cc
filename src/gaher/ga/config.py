"""The GA's configuration: defaults, validation with messages that name the field, loading.

Every GA step reads the validated config embedded in its input population file, so a step never
depends on a config file that might have changed since ``gaher ga init``.
"""

from __future__ import annotations

import copy
import json
import math
import os
from pathlib import Path
from typing import Any

import yaml

from gaher.config import ORIGINAL_PARAMS, SEARCHED_PARAMS
from gaher.ga.operators import REGISTRY
from gaher.published import PAPER_TABLE1

SCHEMES: tuple[str, ...] = ("generational", "steady_state", "random", "tpe")
"""generational: the paper's Alg. 1; steady_state: the original code; random: random search, every
generation a fresh random population (no selection), the control a GA must beat; tpe: Optuna's
tree-structured Parzen estimator, asked for a generation's candidates at once (gaher.ga.tpe)."""
FITNESS: tuple[str, ...] = ("epochs", "env_steps", "mean_epochs")
"""epochs: the paper's 1 / epochs to the threshold; env_steps: 1 / env steps to it, from finer tests;
mean_epochs: 1 / the mean epochs over ``train_seeds``, a never-reached run counted at cap + 1."""
DECODINGS: tuple[str, ...] = ("paper", "original")
NEVER_REACHED: tuple[str, ...] = ("zero", "one_over_max")

PAPER_OPERATORS: dict[str, tuple[str, str, str]] = {
    "selection": ("linear_ranking", "pressure", "selection_pressure"),
    "crossover": ("uniform", "swap_prob", "crossover_swap_prob"),
    "mutation": ("flip", "rate", "mutation_rate"),
}
"""kind -> (the paper's operator, its parameter, the top-level field that sets it). A kind the
``operators`` option leaves out breeds with the paper's operator."""


def _paper_operator_default(kind: str) -> float:
    name, param, _ = PAPER_OPERATORS[kind]
    return REGISTRY[kind][name].params[param].default


PAPER_GA_PARAMS: dict[str, float] = {name: found for name, (_, found) in PAPER_TABLE1.items()}
"""The paper's Table 1 GA column: the default target of the synthetic fitness."""

DEFAULTS: dict[str, Any] = {
    "scheme": "generational",
    "population_size": 30,
    "generations": 30,
    "searched": list(SEARCHED_PARAMS),
    "bounds": {},  # filled per searched parameter with [0.0, 1.0]
    "fixed": {},  # filled per non-searched parameter with ORIGINAL_PARAMS
    "decoding": "paper",
    "selection_pressure": _paper_operator_default("selection"),
    "crossover_swap_prob": _paper_operator_default("crossover"),
    "mutation_rate": _paper_operator_default("mutation"),
    "elitism": 0,
    "pairs": 5,
    "never_reached": "zero",
    "seed": 0,
    "train_seed": 0,
    "train": {},
    "synthetic": {"target": {}, "scale": 10.0},  # target filled from PAPER_GA_PARAMS
}
"""Every GA config field and its default; see docs/ga.md for what each one means."""

OPTIONS: dict[str, Any] = {
    # Racing (ours, not the paper's): generation g's trainings are capped at
    # min(train.epochs, ceil(race_factor x E)), E the fewest epochs to the threshold so far in the run.
    "race_factor": None,
    # "env_steps": fitness 1 / env steps to the threshold, measured by tests every fine_test_cycles cycles.
    "fitness": "epochs",
    "fine_test_cycles": None,
    # An integer k: generation g draws from numpy.random.default_rng([seed, g, k]) instead of
    # default_rng([seed, g]), a stream that shares no draw with a GA of the same seed (random search
    # matched to a GA uses k = 1; docs/ga.md, "Random streams").
    "rng_stream": None,
    # A list of k training seeds: every candidate trains on each (fitness: mean_epochs), and its later
    # seeds are raced off once the earlier ones show it cannot beat the best so far (docs/ga.md).
    "train_seeds": None,
    # {kind: {name, parameters}} for kind in selection, crossover, mutation: breed with an operator of
    # gaher.ga.operators.REGISTRY instead of the paper's (PAPER_OPERATORS), e.g.
    # {selection: {name: tournament, size: 3}}; parameters left out take the registry's defaults.
    "operators": None,
}
"""Options beyond the paper. Each is off unless given, and a config that leaves them out validates to
exactly the fields of DEFAULTS (so the GA files of earlier runs stay byte-identical)."""


_ALLOWED = ", ".join(SEARCHED_PARAMS)


class GAConfigError(ValueError):
    """A GA config field has the wrong type or lies outside its allowed range; the message names it."""


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _int_field(cfg: dict[str, Any], name: str, lo: int, hi: int | None = None) -> None:
    value = cfg[name]
    allowed = f"in [{lo}, {hi})" if hi is not None else f">= {lo}"
    if not _is_int(value) or value < lo or (hi is not None and value >= hi):
        raise GAConfigError(f"{name} = {value!r} must be an integer {allowed}")


def _choice_field(cfg: dict[str, Any], name: str, choices: tuple[str, ...]) -> None:
    if cfg[name] not in choices:
        raise GAConfigError(f"{name} = {cfg[name]!r} must be one of: {', '.join(choices)}")


def _is_milli(value: float) -> bool:
    return abs(value * 1000 - round(value * 1000)) < 1e-9


def _searched(cfg: dict[str, Any]) -> list[str]:
    searched = cfg["searched"]
    if isinstance(searched, str):
        searched = [searched]
    if not isinstance(searched, list) or not searched:
        raise GAConfigError(f"searched = {searched!r} must be a non-empty list of: {_ALLOWED}")
    unknown = [name for name in searched if name not in SEARCHED_PARAMS]
    if unknown:
        raise GAConfigError(f"searched: unknown parameter(s) {unknown}; allowed: {_ALLOWED}")
    if len(set(searched)) != len(searched):
        raise GAConfigError(f"searched = {searched!r} lists a parameter twice")
    # The chromosome always follows the paper's order, whatever order the file lists them in.
    return [name for name in SEARCHED_PARAMS if name in searched]


def _bounds(cfg: dict[str, Any]) -> dict[str, list[float]]:
    given = cfg["bounds"]
    if not isinstance(given, dict):
        raise GAConfigError(f"bounds = {given!r} must be a mapping parameter -> [lo, hi]")
    extra = sorted(set(given) - set(cfg["searched"]))
    if extra:
        raise GAConfigError(f"bounds: {', '.join(extra)} not searched; bounds apply to searched ones only")
    bounds = {}
    for name in cfg["searched"]:
        pair = given.get(name, [0.0, 1.0])
        if (not isinstance(pair, (list, tuple)) or len(pair) != 2
                or not all(_is_number(v) for v in pair)):
            raise GAConfigError(f"bounds.{name} = {pair!r} must be a pair [lo, hi] of numbers")
        lo, hi = float(pair[0]), float(pair[1])
        if not 0.0 <= lo < hi <= 1.0:
            raise GAConfigError(f"bounds.{name} = {pair!r} must satisfy 0 <= lo < hi <= 1")
        if not (_is_milli(lo) and _is_milli(hi)):
            raise GAConfigError(f"bounds.{name} = {pair!r}: lo and hi must have at most three decimals")
        bounds[name] = [round(lo, 3), round(hi, 3)]
    return bounds


def _fixed(cfg: dict[str, Any]) -> dict[str, float]:
    given = cfg["fixed"]
    if not isinstance(given, dict):
        raise GAConfigError(f"fixed = {given!r} must be a mapping parameter -> value")
    unknown = sorted(set(given) - set(SEARCHED_PARAMS))
    if unknown:
        raise GAConfigError(f"fixed: unknown parameter(s) {unknown}; allowed: {_ALLOWED}")
    searched = sorted(set(given) & set(cfg["searched"]))
    if searched:
        raise GAConfigError(f"fixed: {', '.join(searched)} is searched; fix only parameters not searched")
    fixed = {}
    for name in SEARCHED_PARAMS:
        if name in cfg["searched"]:
            continue
        value = given.get(name, ORIGINAL_PARAMS[name])
        if not _is_number(value) or not 0.0 <= value <= 1.0:
            raise GAConfigError(f"fixed.{name} = {value!r} must be a number in [0, 1]")
        fixed[name] = float(value)
    return fixed


def _options(cfg: dict[str, Any]) -> None:
    """Check the options given (OPTIONS); those left out stay out."""
    if cfg.get("race_factor") is not None:
        factor = cfg["race_factor"]
        if not _is_number(factor) or factor < 1:
            raise GAConfigError(f"race_factor = {factor!r} must be a number >= 1 (or null: no racing)")
        if not _is_int(cfg["train"].get("epochs")):
            raise GAConfigError("race_factor needs train.epochs, the cap that racing lowers")
    stream = cfg.get("rng_stream")
    if stream is not None and (not _is_int(stream) or stream < 1):
        raise GAConfigError(f"rng_stream = {stream!r} must be an integer >= 1 (or null: the GA's own stream)")
    if "fitness" in cfg:
        _choice_field(cfg, "fitness", FITNESS)
    _train_seeds(cfg)
    cycles = cfg.get("fine_test_cycles")
    if cfg.get("fitness", "epochs") == "env_steps":
        if not _is_int(cycles) or cycles < 1:
            raise GAConfigError(f"fine_test_cycles = {cycles!r} must be an integer >= 1 when fitness is env_steps")
    elif cycles is not None:
        raise GAConfigError("fine_test_cycles applies to fitness: env_steps only")


def _train_seeds(cfg: dict[str, Any]) -> None:
    seeds = cfg.get("train_seeds")
    if seeds is None:
        if cfg.get("fitness") == "mean_epochs":
            raise GAConfigError("fitness: mean_epochs needs train_seeds, the seeds each candidate trains on")
        return
    if (not isinstance(seeds, list) or not seeds or not all(_is_int(s) and s >= 0 for s in seeds)
            or len(set(seeds)) != len(seeds)):
        raise GAConfigError(f"train_seeds = {seeds!r} must be a non-empty list of distinct integers >= 0")
    if cfg.get("fitness") != "mean_epochs":
        raise GAConfigError(f"train_seeds needs fitness: mean_epochs, not {cfg.get('fitness', 'epochs')!r}")
    if cfg["train_seed"] != DEFAULTS["train_seed"]:
        raise GAConfigError("train_seed and train_seeds: give one (train_seeds lists every training seed)")
    if not _is_int(cfg["train"].get("epochs")):
        raise GAConfigError("train_seeds needs train.epochs: a never-reached run counts at that cap + 1")


def _operators(cfg: dict[str, Any]) -> None:
    """Check the paper operators' fields and the ``operators`` option, filling its defaults."""
    for kind, (name, param, field) in PAPER_OPERATORS.items():
        spec = REGISTRY[kind][name].params[param]
        if not spec.admits(cfg[field]):
            raise GAConfigError(f"{field} = {cfg[field]!r} must be {spec.allowed()}")
        cfg[field] = float(cfg[field])
    given = cfg.get("operators")
    if given is None:
        return
    kinds = ", ".join(REGISTRY)
    if not isinstance(given, dict) or not given or set(given) - set(REGISTRY):
        raise GAConfigError(f"operators = {given!r} must map some of {kinds} to {{name: ..., parameter: value}}")
    if cfg["scheme"] not in ("generational", "steady_state"):
        raise GAConfigError(f"operators apply to the generational and steady_state schemes, not {cfg['scheme']}")
    chosen = {}
    for kind in REGISTRY:
        if kind not in given:
            continue
        choice = given[kind]
        if not isinstance(choice, dict) or "name" not in choice:
            raise GAConfigError(f"operators.{kind} = {choice!r} must be a mapping {{name: ..., parameter: value}}")
        name = choice["name"]
        if not isinstance(name, str) or name not in REGISTRY[kind]:
            raise GAConfigError(f"operators.{kind}.name = {name!r} must be one of: {', '.join(REGISTRY[kind])}")
        params = REGISTRY[kind][name].params
        extra = sorted(set(choice) - {"name"} - set(params))
        if extra:
            raise GAConfigError(f"operators.{kind}: {name} has no parameter {', '.join(extra)}; "
                                f"it takes: {', '.join(params) or 'none'}")
        chosen[kind] = {"name": name}
        for param, spec in params.items():
            value = choice.get(param, spec.default)
            if not spec.admits(value):
                raise GAConfigError(f"operators.{kind}.{param} = {value!r} must be {spec.allowed()}")
            chosen[kind][param] = int(value) if spec.integer else float(value)
        paper, _, field = PAPER_OPERATORS[kind]
        if cfg[field] != DEFAULTS[field]:
            raise GAConfigError(f"{field} sets the paper's {paper} {kind}; with operators.{kind}, "
                                "give that operator's parameters there")
    cfg["operators"] = chosen


def operator_choice(cfg: dict[str, Any], kind: str) -> tuple[str, dict[str, Any]]:
    """The ``kind`` operator a validated config breeds with, and its keyword parameters."""
    chosen = (cfg.get("operators") or {}).get(kind)
    if chosen is not None:
        return chosen["name"], {k: v for k, v in chosen.items() if k != "name"}
    name, param, field = PAPER_OPERATORS[kind]
    return name, {param: cfg[field]}


def race_factor(cfg: dict[str, Any]) -> float | None:
    return cfg.get("race_factor")


def fitness_kind(cfg: dict[str, Any]) -> str:
    return cfg.get("fitness", "epochs")


def train_seeds(cfg: dict[str, Any]) -> list[int]:
    """The seeds every candidate trains on: ``train_seeds``, or the one ``train_seed``."""
    seeds = cfg.get("train_seeds")
    return list(seeds) if seeds is not None else [cfg["train_seed"]]


def seeds_per_candidate(cfg: dict[str, Any]) -> int | None:
    """k with ``train_seeds`` (one training directory per seed), None for the single-seed layout."""
    seeds = cfg.get("train_seeds")
    return None if seeds is None else len(seeds)


def training_settings(cfg: dict[str, Any], generation_file: dict[str, Any], params: dict[str, float],
                      seed: int | None = None) -> dict[str, Any]:
    """The training options of one individual of a generation file: the run's ``train`` block, the
    individual's six parameters, the training seed (``seed``, one of ``train_seeds``, or
    ``train_seed``), the generation's racing cap and the finer tests."""
    settings = {**cfg["train"], **params, "seed": cfg["train_seed"] if seed is None else seed}
    if "epoch_cap" in generation_file:
        settings["epochs"] = generation_file["epoch_cap"]
    if fitness_kind(cfg) == "env_steps":
        settings["test_every_cycles"] = cfg["fine_test_cycles"]
    return settings


def _train(cfg: dict[str, Any]) -> dict[str, Any]:
    train = cfg["train"]
    if not isinstance(train, dict):
        raise GAConfigError(f"train = {train!r} must be a mapping of training options")
    clash = sorted(set(train) & ({"seed"} | set(SEARCHED_PARAMS)))
    if clash:
        raise GAConfigError(
            f"train: {', '.join(clash)} may not be set here: the GA sets the six parameters "
            "(searched ones decoded, others from `fixed`) and the seed (from `train_seed`)")
    # The training options themselves are the trainer's to check (`gaher train`, and the workflow
    # before any job): the GA only passes them on.
    return dict(train)


def _synthetic(cfg: dict[str, Any]) -> dict[str, Any]:
    given = cfg["synthetic"]
    if not isinstance(given, dict) or set(given) - {"target", "scale"}:
        raise GAConfigError(f"synthetic = {given!r} must be a mapping with keys target, scale")
    target = given.get("target", {})
    if not isinstance(target, dict) or set(target) - set(cfg["searched"]):
        raise GAConfigError(f"synthetic.target = {target!r} must map searched parameters to values")
    filled = {name: target.get(name, PAPER_GA_PARAMS[name]) for name in cfg["searched"]}
    for name, value in filled.items():
        if not _is_number(value):
            raise GAConfigError(f"synthetic.target.{name} = {value!r} must be a number")
    scale = given.get("scale", DEFAULTS["synthetic"]["scale"])
    if not _is_number(scale) or scale <= 0:
        raise GAConfigError(f"synthetic.scale = {scale!r} must be a number > 0")
    return {"target": {k: float(v) for k, v in filled.items()}, "scale": float(scale)}


def validate_ga_config(raw: dict[str, Any]) -> dict[str, Any]:
    """Return a full, validated copy of ``raw`` with defaults filled; raise GAConfigError."""
    if not isinstance(raw, dict):
        raise GAConfigError(f"the GA config must be a mapping, not {type(raw).__name__}")
    unknown = sorted(set(raw) - set(DEFAULTS) - set(OPTIONS))
    if unknown:
        raise GAConfigError(f"unknown GA config field(s): {', '.join(unknown)}; "
                            f"allowed: {', '.join([*DEFAULTS, *OPTIONS])}")
    cfg = copy.deepcopy(DEFAULTS)
    cfg.update(copy.deepcopy(raw))
    _choice_field(cfg, "scheme", SCHEMES)
    _choice_field(cfg, "decoding", DECODINGS)
    _choice_field(cfg, "never_reached", NEVER_REACHED)
    _int_field(cfg, "population_size", 2)
    _int_field(cfg, "generations", 1, 1000)  # genNNN: three digits
    _int_field(cfg, "elitism", 0, cfg["population_size"])
    _int_field(cfg, "pairs", 1)
    _int_field(cfg, "seed", 0)
    _int_field(cfg, "train_seed", 0)
    if cfg["scheme"] != "generational" and cfg["elitism"]:
        raise GAConfigError(f"elitism applies to the generational scheme only, not {cfg['scheme']} (set elitism: 0)")
    _options(cfg)
    _operators(cfg)
    cfg["searched"] = _searched(cfg)
    cfg["bounds"] = _bounds(cfg)
    cfg["fixed"] = _fixed(cfg)
    cfg["train"] = _train(cfg)
    cfg["synthetic"] = _synthetic(cfg)
    return cfg


def load_ga_config(path_or_dict: str | os.PathLike[str] | dict[str, Any]) -> dict[str, Any]:
    """Read a GA config (a mapping, or a .json / .yaml / .yml file) and validate it, defaults filled."""
    if isinstance(path_or_dict, dict):
        return validate_ga_config(path_or_dict)
    path = Path(path_or_dict)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise GAConfigError(f"cannot read GA config {path}: {err.strerror}") from None
    try:
        raw = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    except (json.JSONDecodeError, yaml.YAMLError) as err:
        kind = "JSON" if path.suffix == ".json" else "YAML"
        raise GAConfigError(f"GA config {path} is not valid {kind}: {err}") from None
    try:
        return validate_ga_config(raw if raw is not None else {})
    except GAConfigError as err:
        raise GAConfigError(f"{path}: {err}") from None


def evaluations_in_generation(config: dict[str, Any], generation: int) -> int:
    """How many ``gaher ga evaluate`` jobs generation ``generation`` has (cache hits included).

    Generations are numbered 0 .. generations-1; generation 0 is the random initial population.
    """
    cfg = validate_ga_config(config)
    if not _is_int(generation) or not 0 <= generation < cfg["generations"]:
        raise GAConfigError(f"generation = {generation!r} must be an integer in [0, {cfg['generations']})")
    if cfg["scheme"] == "steady_state" and generation > 0:
        return 2 * cfg["pairs"]
    return cfg["population_size"]


def planned_trainings(config: dict[str, Any]) -> int:
    """The trainings a GA run plans: every evaluation but the elites, which the fitness cache serves.

    A child identical to an earlier genome is a cache hit too, and racing across ``train_seeds`` skips
    seeds, so a run may train fewer; this is the budget a control (random search) is matched to, one
    training per seed.
    """
    cfg = validate_ga_config(config)
    elites = cfg["elitism"] if cfg["scheme"] == "generational" else 0
    candidates = sum(evaluations_in_generation(cfg, g) - (elites if g > 0 else 0) for g in range(cfg["generations"]))
    return candidates * len(train_seeds(cfg))
