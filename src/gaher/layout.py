"""The output layout under a results directory: every path pattern, how to format it and parse it.

The workflow (workflow/rules/common.smk) formats these patterns into its rules' outputs; the
analysis (gaher.analysis.logs) parses them back to know where a run came from. One definition of
each, so the two cannot drift apart. Patterns are relative to the results directory and use
Snakemake's wildcard syntax.
"""

from __future__ import annotations

import re
from pathlib import PurePosixPath

from gaher.config import SEARCHED_PARAMS

POLYAK_GAMMA = "polyak_gamma"
ALL_SIX = "all"
RANDOM_SEARCH = "random"
GA_EXPERIMENTS: dict[str, tuple[str, ...]] = {
    POLYAK_GAMMA: ("polyak", "gamma"), ALL_SIX: SEARCHED_PARAMS, RANDOM_SEARCH: SEARCHED_PARAMS}
"""GA experiment name (the `experiment` wildcard) -> the parameters its GA searches."""
GA_CONFIG_BLOCKS: dict[str, str] = {POLYAK_GAMMA: "ga_polyak_gamma", ALL_SIX: "ga_all", RANDOM_SEARCH: "random_search"}
"""GA experiment name -> its block in the workflow config. The random-search experiment runs the GA
machinery with scheme 'random' (fresh random genomes each generation, the GA's decoding, bounds,
training seed and cap)."""

TAU_SWEEP = "tau_sweep"
COMPARE = "compare"
RUN_FAMILIES: tuple[str, ...] = (TAU_SWEEP, COMPARE)
"""Families of plain trainings: the polyak sweep and the comparison of parameter sets."""

GA_RUN = "ga/{experiment}/{task}/ga{ga_seed}"
GA_TRAINING = "runs/gen{gen}/ind{ind}"
"""An individual's training directory, relative to its GA run directory."""
GA_SEED_TRAINING = "runs/gen{gen}/ind{ind}/seed{seed}"
"""With the GA's train_seeds: an individual's training on one of them."""
TAU_SWEEP_RUN = "runs/tau_sweep/{task}/polyak{polyak}/seed{seed}"
COMPARE_RUN = "runs/compare/{task}/{variant}/seed{seed}"
COMPARE_SET_RUN = "runs/compare/{task}/{param_set}/seed{seed}"
COMPARE_GA_RUN = "runs/compare/{task}/{experiment}-ga{ga_seed}/seed{seed}"
GA_VARIANT = "{experiment}-ga{ga_seed}"
"""A compare variant trained with a GA run's best parameters; a named parameter set is its own variant."""

TABLES = "tables"
"""The tables' directory under a results directory (aggregate.smk writes them; plots, report and
the cross-study commands read them), with these names:"""
GA_PROGRESS_TABLE = "ga_progress.csv"
GA_BEST_TABLE = "ga_best.csv"
FAMILY_TABLE = "{kind}_{family}.csv"
FAMILY_TABLE_KINDS: tuple[str, ...] = ("runs", "curves", "curve_summary")
"""Per run family: one row per run, test success per run and epoch, mean and interval per group and epoch."""
TABLE_PARAMS, TABLE_EPOCHS, TABLE_PAIRED, TABLE_SEARCH = "table_params", "table_epochs", "table_paired", "table_search"
REPORT_TABLES: tuple[str, ...] = (TABLE_PARAMS, TABLE_EPOCHS, TABLE_PAIRED, TABLE_SEARCH)
"""The tables of the report, each written as .csv, .md and .tex (REPORT_TABLE_FORMATS)."""
REPORT_TABLE_FORMATS: tuple[str, ...] = ("csv", "md", "tex")

STUDY = "study"
"""A study's table and figure across its arms: R/study.{csv,md} and R/study.{png,pdf}."""
STUDY_TABLE_INPUTS: tuple[str, ...] = (GA_PROGRESS_TABLE, GA_BEST_TABLE, f"{TABLE_EPOCHS}.csv")
STUDY_FIGURE_INPUTS: tuple[str, ...] = (GA_PROGRESS_TABLE, FAMILY_TABLE.format(kind="curve_summary", family=COMPARE))
STUDY_TESTS = "study_tests"
"""Each arm tested against the study's reference arm and the original: R/study_tests.{csv,md}."""
STUDY_TESTS_INPUTS: tuple[str, ...] = (FAMILY_TABLE.format(kind="runs", family=COMPARE),)
"""The tables of each arm (under its results directory's TABLES) that the study's table, figure and
tests read."""

GA_CONFIG_FILE = "config.json"
GA_POPULATION_FILE = "gen{gen}.json"
GA_ASSESSED_FILE = "gen{gen}.assessed.json"
GA_BEST_FILE = "best.json"
"""The files of a GA run directory: its GA config, each generation's population (bred, not yet
evaluated) and assessed file (with fitnesses), and the run's best individual."""


CHECKPOINTS = "checkpoints"
"""Where a training's checkpoint lives: CHECKPOINTS/<run directory>.npz under the results directory,
outside the run directory (which the rule clears and Snakemake deletes after a failure), so a
killed training's rerun resumes from it; git ignores it (docs/workflow.md)."""


def checkpoint_file(run_dir: str) -> str:
    """The checkpoint of the training in ``run_dir`` (relative to the results directory)."""
    return f"{CHECKPOINTS}/{PurePosixPath(run_dir)}.npz"


class LayoutError(ValueError):
    """A path is not where the layout puts that kind of output; the message names it."""


def ga_variant(experiment: str, ga_seed: int) -> str:
    return GA_VARIANT.format(experiment=experiment, ga_seed=ga_seed)


def family_table(kind: str, family: str) -> str:
    """FAMILY_TABLE of one kind (FAMILY_TABLE_KINDS) and family (or a wildcard)."""
    return FAMILY_TABLE.format(kind=kind, family=family)


def ga_population_file(generation: int) -> str:
    """GA_POPULATION_FILE as the workflow writes it (three digits)."""
    return GA_POPULATION_FILE.format(gen=f"{generation:03d}")


def ga_assessed_file(generation: int) -> str:
    """GA_ASSESSED_FILE as the workflow writes it (three digits)."""
    return GA_ASSESSED_FILE.format(gen=f"{generation:03d}")


def ga_training_dir(generation: int, index: int) -> str:
    """GA_TRAINING with the generation and index as the workflow writes them (three digits)."""
    return GA_TRAINING.format(gen=f"{generation:03d}", ind=f"{index:03d}")


def ga_seed_training_dir(generation: int, index: int, seed: int) -> str:
    """GA_SEED_TRAINING as the workflow writes it."""
    return GA_SEED_TRAINING.format(gen=f"{generation:03d}", ind=f"{index:03d}", seed=seed)


def ga_individual_dirs(generation: int, index: int, seeds: list[int] | None) -> list[str]:
    """An individual's training directories: one (``seeds`` None), or one per train_seed."""
    if seeds is None:
        return [ga_training_dir(generation, index)]
    return [ga_seed_training_dir(generation, index, seed) for seed in seeds]


def polyak_dir(polyak: float) -> str:
    """The sweep's directory value: two decimals, as the paper's sweep ('0.95')."""
    return f"{polyak:.2f}"


def _regex(pattern: str, tail: bool = False) -> re.Pattern[str]:
    """The pattern as a regex with one named group per wildcard (a group stops at '/')."""
    parts = re.split(r"\{(\w+)\}", pattern)
    body = "".join(re.escape(p) if i % 2 == 0 else f"(?P<{p}>[^/]+?)" for i, p in enumerate(parts))
    return re.compile(rf"(?:^|/){body}$" if tail else rf"{body}")


_GA_RUN_RE = _regex(GA_RUN, tail=True)
_GA_VARIANT_RE = _regex(GA_VARIANT)
_RUN_RE = {TAU_SWEEP: _regex(TAU_SWEEP_RUN, tail=True), COMPARE: _regex(COMPARE_RUN, tail=True)}


def parse_ga_run(directory: str | PurePosixPath) -> tuple[str, str, int]:
    """(experiment, task, ga_seed) of a GA run directory .../ga/{experiment}/{task}/ga{ga_seed}."""
    match = _GA_RUN_RE.search(PurePosixPath(directory).as_posix())
    if match is None or not match["ga_seed"].isdigit():
        raise LayoutError(f"{directory} is not a GA run directory .../{GA_RUN}")
    return match["experiment"], match["task"], int(match["ga_seed"])


def parse_run(directory: str | PurePosixPath, family: str) -> dict[str, str]:
    """The wildcards of a training's run directory of ``family`` (task, seed, and polyak or variant)."""
    if family not in _RUN_RE:
        raise LayoutError(f"unknown run family {family!r}; choose one of {RUN_FAMILIES}")
    match = _RUN_RE[family].search(PurePosixPath(directory).as_posix())
    if match is None:
        pattern = TAU_SWEEP_RUN if family == TAU_SWEEP else COMPARE_RUN
        raise LayoutError(f"{directory} is not a {family} run directory .../{pattern}")
    return match.groupdict()


def parse_variant(variant: str, param_sets: tuple[str, ...]) -> tuple[str, int | None]:
    """A named parameter set -> (its name, None); '{experiment}-ga{seed}' -> (experiment, seed)."""
    if variant in param_sets:
        return variant, None
    match = _GA_VARIANT_RE.fullmatch(variant)
    if match is None or not match["ga_seed"].isdigit():
        raise LayoutError(f"compare variant {variant!r} is neither a parameter set ({', '.join(param_sets)}) "
                          f"nor '{GA_VARIANT}'")
    return match["experiment"], int(match["ga_seed"])
