"""Generations as data: building, assessing and breeding the population files.

Everything here is a pure function of its input dict (plus the GA seed inside it): the random
draws of generation g come from ``numpy.random.default_rng([seed, g])`` only, so re-running a
step gives the same dict and, through :func:`gaher.atomic.dumps_json`, the byte-identical file.
The layout of the files is described in docs/ga.md.
"""

from __future__ import annotations

import copy
import functools
import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np

from gaher.config import SEARCHED_PARAMS
from gaher.ga import operators as ops
from gaher.ga.config import operator_choice, race_factor, validate_ga_config
from gaher.ga.encoding import Encoding, genome_from_str, genome_to_str
from gaher.records import GA_FORMAT, RecordError, check_ga_file

FORMAT = GA_FORMAT

Outcome = dict[str, Any]
"""What one training (or synthetic evaluation) gave: status, fitness, epochs_to_threshold,
env_steps_to_threshold, run (the run directory, or None)."""

_RESULT_FIELDS = ("status", "fitness", "epochs_to_threshold", "env_steps_to_threshold", "run")
_SEEDS_FIELDS = ("mean_epochs", "seeds")
"""With ``train_seeds`` only: the mean epochs counted over the seeds, and one outcome per seed."""


class GAError(RuntimeError):
    """A GA step cannot go on (a failed or missing run, a mismatched file); the message says which."""


def individual_id(generation: int, index: int) -> str:
    """'g003-i07': generation and index, unique within one GA run."""
    return f"g{generation:03d}-i{index:02d}"


def cache_key(params: dict[str, float], searched: Iterable[str], train_seed: int | Sequence[int]) -> str:
    """'polyak=0.184,gamma=0.880|seed=0' ('|seeds=0,1,2' with train_seeds): what decides a
    candidate's result within one GA run."""
    values = ",".join(f"{name}={params[name]:.3f}" for name in searched)
    if isinstance(train_seed, int):
        return f"{values}|seed={train_seed}"
    return f"{values}|seeds={','.join(map(str, train_seed))}"


def params_of_key(key: str) -> dict[str, float]:
    """The searched parameters a cache key was made from (the inverse of :func:`cache_key`)."""
    values = key.split("|", 1)[0]
    return {name: float(value) for name, value in (item.split("=", 1) for item in values.split(","))}


def _key_seeds(config: dict[str, Any]) -> int | list[int]:
    seeds = config.get("train_seeds")
    return config["train_seed"] if seeds is None else list(seeds)


def all_params(encoding: Encoding, genome: np.ndarray, fixed: dict[str, float]) -> dict[str, float]:
    """All six parameters: the searched ones decoded from ``genome``, the others fixed."""
    decoded = encoding.decode(genome)
    return {name: decoded[name] if name in decoded else fixed[name] for name in SEARCHED_PARAMS}


def _individual(config: dict[str, Any], encoding: Encoding, generation: int, index: int,
                genome: np.ndarray, origin: str, parents: list[str]) -> dict[str, Any]:
    params = all_params(encoding, genome, config["fixed"])
    record: dict[str, Any] = {
        "id": individual_id(generation, index),
        "index": index,
        "bits": genome_to_str(genome),
        "params": params,
        "key": cache_key(params, config["searched"], _key_seeds(config)),
        "origin": origin,
        "parents": parents,
        "evaluation": None,
        "cached_from": None,
        "fitness_from": None,
    }
    record.update(dict.fromkeys(_RESULT_FIELDS))
    return record


def _mark_evaluations(individuals: list[dict[str, Any]], cache: dict[str, Any]) -> None:
    """Mark each individual 'train' or 'cache': the first occurrence of a key trains, later
    ones (in this generation or any later one) reuse its result."""
    first_seen: dict[str, str] = {}
    for ind in individuals:
        key = ind["key"]
        source = cache[key]["individual"] if key in cache else first_seen.get(key)
        if source is None:
            ind["evaluation"] = "train"
            first_seen[key] = ind["id"]
        else:
            ind["evaluation"] = "cache"
            ind["cached_from"] = source


def epoch_cap(config: dict[str, Any], cache: dict[str, Any]) -> int:
    """The training cap of the next generation: with racing, min(cap, ceil(factor x E)), E the fewest
    epochs to the threshold in the cache (every training of the run so far); otherwise the cap."""
    cap = config["train"]["epochs"]
    factor = race_factor(config)
    reached = [entry["epochs_to_threshold"] for entry in cache.values() if entry.get("epochs_to_threshold")]
    reached += [seed["epochs_to_threshold"] for entry in cache.values() for seed in entry.get("seeds", [])
                if seed.get("epochs_to_threshold")]
    if factor is None or not reached:
        return cap
    return min(cap, math.ceil(factor * min(reached)))


def _file(config: dict[str, Any], generation: int, individuals: list[dict[str, Any]],
          members: list[dict[str, Any]] | None, cache: dict[str, Any]) -> dict[str, Any]:
    _mark_evaluations(individuals, cache)
    extra = {"epoch_cap": epoch_cap(config, cache)} if race_factor(config) is not None else {}
    return {**extra,
        "format": FORMAT,
        "kind": "population",
        "generation": generation,
        "config": config,
        "individuals": individuals,
        "members": members,
        "population": None,
        "cache": cache,
        "summary": None,
    }


def generation_rng(config: dict[str, Any], generation: int) -> np.random.Generator:
    """The one Generator that makes generation ``generation``: GA seed and generation number, and
    the config's ``rng_stream`` where it has one (a stream of its own, e.g. random search's)."""
    stream = config.get("rng_stream")
    return np.random.default_rng([config["seed"], generation] + ([] if stream is None else [stream]))


def initial_population(config: dict[str, Any]) -> dict[str, Any]:
    """Generation 0: ``population_size`` random genomes, all to evaluate."""
    cfg = validate_ga_config(config)
    encoding = Encoding.from_config(cfg)
    genomes = ops.random_genomes(cfg["population_size"], encoding.length, generation_rng(cfg, 0))
    individuals = [_individual(cfg, encoding, 0, i, g, "random", []) for i, g in enumerate(genomes)]
    return _file(cfg, 0, individuals, None, {})


def check_file(data: Any, kind: str, what: str) -> dict[str, Any]:
    """Refuse a file that is not a GA file of ``kind`` ('population' or 'assessed'), or one whose
    individuals' params or cache keys do not follow from their bits (a hand-edited file)."""
    try:
        check_ga_file(data, kind, what)
    except RecordError as err:
        raise GAError(str(err)) from None
    config = data.get("config")
    try:
        encoding = Encoding.from_config(config)
        for ind in data["individuals"]:
            params = all_params(encoding, genome_from_str(ind["bits"]), config["fixed"])
            if params != ind["params"]:
                raise GAError(f"{what}: individual {ind['id']}: params {ind['params']} are not what its bits "
                              f"decode to ({params}); a generation file must not be edited by hand")
            key = cache_key(params, config["searched"], _key_seeds(config))
            if key != ind["key"]:
                raise GAError(f"{what}: individual {ind['id']}: cache key {ind['key']!r} should be {key!r}")
    except (KeyError, TypeError, ValueError) as err:
        raise GAError(f"{what}: malformed GA file ({type(err).__name__}: {err})") from None
    return data


def _member(ind: dict[str, Any]) -> dict[str, Any]:
    return {"id": ind["id"], "bits": ind["bits"], "fitness": ind["fitness"]}


def assess(population: dict[str, Any], outcomes: Sequence[Outcome | None]) -> dict[str, Any]:
    """Fill in fitness: ``outcomes[i]`` for each 'train' individual (ignored for 'cache' ones,
    which take the result of the individual they are cached from).

    Then settle the population breeding will select from: the generation itself (no
    ``members``, i.e. generational, and steady_state's generation 0), or, in steady_state, the
    ``members`` after each child in turn replaced the current worst if strictly fitter.
    """
    data = copy.deepcopy(check_file(population, "population", "the population"))
    individuals, cache = data["individuals"], data["cache"]
    if len(outcomes) != len(individuals):
        raise GAError(f"{len(outcomes)} outcomes given for {len(individuals)} individuals")
    for ind, outcome in zip(individuals, outcomes, strict=True):
        if ind["evaluation"] != "train":
            continue
        if outcome is None or not math.isfinite(outcome["fitness"]) or outcome["fitness"] < 0:
            raise GAError(f"individual {ind['id']}: no valid fitness in outcome {outcome!r}")
        fields = _RESULT_FIELDS + tuple(f for f in _SEEDS_FIELDS if f in outcome)
        ind.update({field: outcome[field] for field in fields})
        ind["fitness_from"] = ind["id"]
        cache[ind["key"]] = {"individual": ind["id"], **{f: outcome[f] for f in fields}}
    for ind in individuals:
        if ind["evaluation"] != "cache":
            continue
        entry = cache.get(ind["key"])
        if entry is None or entry["individual"] != ind["cached_from"]:
            raise GAError(f"individual {ind['id']} is cached from {ind['cached_from']}, "
                          f"but the cache holds {entry and entry['individual']} for {ind['key']}")
        ind.update({field: entry[field] for field in _RESULT_FIELDS + _SEEDS_FIELDS if field in entry})
        ind["fitness_from"] = entry["individual"]
    if data["members"] is None:
        data["population"] = [_member(ind) for ind in individuals]
    else:
        members = [dict(m) for m in data["members"]]
        for ind in individuals:
            # np.argmin takes the first of equally bad members, as the original code did.
            worst = int(np.argmin([m["fitness"] for m in members]))
            if ind["fitness"] > members[worst]["fitness"]:
                ind["replaced"] = members[worst]["id"]
                members[worst] = _member(ind)
            else:
                ind["replaced"] = None
        data["population"] = members
    data["kind"] = "assessed"
    data["summary"] = {
        "trained": sum(ind["evaluation"] == "train" for ind in individuals),
        "cached": sum(ind["evaluation"] == "cache" for ind in individuals),
        "best_fitness": max(ind["fitness"] for ind in individuals),
        "population_best_fitness": max(m["fitness"] for m in data["population"]),
    }
    if data["config"].get("train_seeds") is not None:
        data["summary"]["trainings"] = sum(
            seed["status"] != "raced" for ind in individuals if ind["evaluation"] == "train" for seed in ind["seeds"])
    return data


def _operator(cfg: dict[str, Any], kind: str) -> Callable[..., Any]:
    """The config's ``kind`` operator (gaher.ga.operators.REGISTRY) with its parameters bound."""
    name, params = operator_choice(cfg, kind)
    return functools.partial(ops.REGISTRY[kind][name].function, **params)


def breed(assessed: dict[str, Any]) -> dict[str, Any]:
    """The next generation's file, bred from the assessed population.

    generational: ``elitism`` best members copied unchanged (origin 'elite'), the rest
    children. steady_state: ``2 * pairs`` children, and ``members`` = the current population
    they will compete against at the next assess. Children: selection of all parents at once
    (``2 * ceil(children / 2)`` draws), then per pair crossover, mutation of child 1, of child 2;
    an odd last child is dropped. The operators are the paper's (linear ranking, uniform, flip)
    unless the config's ``operators`` names others.
    """
    data = check_file(assessed, "assessed", "the assessed population")
    cfg = validate_ga_config(data["config"])
    generation = data["generation"] + 1
    if generation >= cfg["generations"]:
        raise GAError(f"generation {data['generation']} is the last of {cfg['generations']} "
                      "(generations are numbered from 0); there is nothing to breed")
    encoding = Encoding.from_config(cfg)
    rng = generation_rng(cfg, generation)
    members = data["population"]
    fitness = np.array([m["fitness"] for m in members], dtype=float)
    genomes = [genome_from_str(m["bits"]) for m in members]
    individuals: list[dict[str, Any]] = []
    if cfg["scheme"] in ("random", "tpe"):
        if cfg["scheme"] == "random":
            genomes_now = ops.random_genomes(cfg["population_size"], encoding.length, rng)
        else:
            from gaher.ga.tpe import tpe_genomes  # Optuna only where TPE is asked for

            trained = [(params_of_key(key), entry["fitness"]) for key, entry in data["cache"].items()]
            genomes_now = tpe_genomes(cfg, encoding, trained, rng)
        individuals = [_individual(cfg, encoding, generation, i, g, cfg["scheme"], [])
                       for i, g in enumerate(genomes_now)]
        return _file(cfg, generation, individuals, None, copy.deepcopy(data["cache"]))
    if cfg["scheme"] == "generational":
        for i in ops.best_indices(fitness, cfg["elitism"]):
            individuals.append(_individual(cfg, encoding, generation, len(individuals), genomes[i],
                                           "elite", [members[i]["id"]]))
        n_children = cfg["population_size"] - cfg["elitism"]
    else:
        n_children = 2 * cfg["pairs"]
    n_pairs = -(-n_children // 2)
    select, crossover, mutate = (_operator(cfg, kind) for kind in ("selection", "crossover", "mutation"))
    parents = select(fitness, 2 * n_pairs, rng)
    children: list[tuple[np.ndarray, list[str]]] = []
    for a, b in zip(parents[0::2], parents[1::2], strict=True):
        pair = crossover(genomes[a], genomes[b], rng)
        ids = [members[a]["id"], members[b]["id"]]
        children.extend((mutate(child, rng), ids) for child in pair)
    for genome, ids in children[:n_children]:
        individuals.append(_individual(cfg, encoding, generation, len(individuals), genome,
                                       "crossover+mutation", ids))
    next_members = [dict(m) for m in members] if cfg["scheme"] == "steady_state" else None
    return _file(cfg, generation, individuals, next_members, copy.deepcopy(data["cache"]))


def best_individual(assessed_files: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The fittest individual over a whole GA run; ties go to the earliest generation, then index."""
    if not assessed_files:
        raise GAError("no assessed files given")
    files = [check_file(f, "assessed", f"assessed file {i}") for i, f in enumerate(assessed_files)]
    config = files[0]["config"]
    generations = [f["generation"] for f in files]
    if any(f["config"] != config for f in files):
        raise GAError("the assessed files come from different GA runs (their configs differ)")
    if len(set(generations)) != len(generations):
        raise GAError(f"a generation is given twice: {sorted(generations)}")
    candidates = [(f["generation"], ind) for f in files for ind in f["individuals"]]
    generation, ind = min(candidates, key=lambda c: (-c[1]["fitness"], c[0], c[1]["index"]))
    return {
        "id": ind["id"],
        "generation": generation,
        "index": ind["index"],
        "bits": ind["bits"],
        "params": ind["params"],
        "fitness_from": ind["fitness_from"],
        **{field: ind[field] for field in _RESULT_FIELDS + _SEEDS_FIELDS if field in ind},
        "generations_assessed": len(files),
        "individuals_assessed": len(candidates),
        "trainings": sum(f["summary"].get("trainings", f["summary"]["trained"]) for f in files),
    }
