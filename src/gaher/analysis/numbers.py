"""The report's numbers as LaTeX macros (``\\newcommand``), so that paper/report.tex types none,
and the flags of the report's parts (``\\ifPartTauSweep``...), so that it shows only the sections of
the experiments its config has.

Every macro is defined for any config ('n/a' for what it did not run), so the report compiles for
any config; the per-task lines hold only the tasks and methods that were run.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping

import pandas as pd

from gaher.analysis.formatting import NA, count_text, fmt_interval, fmt_number, fmt_steps_interval, tex_escape
from gaher.analysis.tables import (
    GA_NAME,
    NO_SCHEMES,
    RANDOM_SEARCH_NAME,
    SEARCH_NAMES,
    method_label,
    search_name,
    searches_name,
)
from gaher.layout import GA_EXPERIMENTS
from gaher.param_sets import PARAM_SETS
from gaher.published import FOLLOWUP_CITATION, FOLLOWUP_EPOCHS, PAPER_CITATION, task_family

EXPERIMENTS: tuple[str, ...] = tuple(GA_EXPERIMENTS)
"""The GA experiments (gaher.layout): the paper's Figures 2-3 (polyak and gamma) and Figure 4 (all six)."""

METHOD_ORDER: tuple[str, ...] = (*PARAM_SETS, *EXPERIMENTS)
"""The order of the methods in a task's line: the named parameter sets, then the searches."""

REPORT_PARTS: tuple[str, ...] = ("tau_sweep", "polyak_gamma", "all_params", "compare", "search")
"""The report's optional parts: the polyak sweep, the two GA experiments' figures, the comparison on
the evaluation seeds, the search runs themselves (GA or random search). The workflow turns on those its config has
(common.smk, report_parts) and the report shows each part's sections only when its flag is true."""


def macro_name(*parts: str) -> str:
    """'epochs', 'polyak_gamma', 'FetchPush-v4' -> 'EpochsPolyakGammaFetchPush' (TeX names take letters only)."""
    words = [w for part in parts for w in re.split(r"[^A-Za-z]+", task_family(part)) if w]
    return "".join(w[0].upper() + w[1:] for w in words)


def _list_text(values: Iterable[object]) -> str:
    return tex_escape(", ".join(str(v) for v in values)) or NA


def part_flag(part: str) -> str:
    """'tau_sweep' -> 'PartTauSweep': the report's \\ifPartTauSweep ... \\fi."""
    return macro_name("part", part)


def _task_items(epochs: pd.DataFrame, schemes: Mapping[str, str]) -> str:
    """One \\item per task of the comparison: each method's epochs and env steps to the threshold
    (reached / runs), then the follow-up's means; only the tasks and methods that were run."""
    pooled = epochs[epochs["level"] == "method"]
    items = []
    for task in pooled["task"].unique():
        parts = []
        rows = sorted(pooled[pooled["task"] == task].itertuples(index=False), key=lambda rec: (
            METHOD_ORDER.index(rec.method) if rec.method in METHOD_ORDER else len(METHOD_ORDER), rec.method))
        for rec in rows:
            epochs_text = fmt_interval(rec.epochs_mean, rec.epochs_low, rec.epochs_high, 1)
            steps_text = fmt_steps_interval(rec.env_steps_mean, rec.env_steps_low, rec.env_steps_high)
            label = tex_escape(method_label(rec.method, schemes))
            if rec.reached:
                parts.append(f"{label} {epochs_text} epochs, {steps_text} steps ({rec.reached}/{rec.runs})")
            else:
                parts.append(f"{label} not reached ({rec.reached}/{rec.runs})")
        followup = FOLLOWUP_EPOCHS.get(task_family(task))
        tail = "" if followup is None else (f"; follow-up {fmt_number(followup[0], 1)} $\\to$ "
                                            f"{fmt_number(followup[1], 1)} epochs")
        items.append(f"\\item {tex_escape(task)}: " + "; ".join(parts) + tail + ".")
    return "\n".join(items) or f"\\item {NA}"


def search_kinds(experiments: Iterable[str], schemes: Mapping[str, str] = NO_SCHEMES) -> str:
    """What a search run of the report may be: 'GA or random search', with any other search that
    ran ``experiments`` ('GA, TPE or random search')."""
    ran = {search_name(experiment, schemes) for experiment in experiments}
    others = [name for name in dict.fromkeys(SEARCH_NAMES.values()) if name in ran
              and name not in (GA_NAME, RANDOM_SEARCH_NAME)]
    return ", ".join([GA_NAME, *others]) + f" or {RANDOM_SEARCH_NAME}"


def report_numbers(tau_runs: pd.DataFrame, compare_runs: pd.DataFrame, ga_best: pd.DataFrame,
                   ga_progress: pd.DataFrame, epochs: pd.DataFrame, scale_note: str, n_resamples: int,
                   confidence: float, schemes: Mapping[str, str] = NO_SCHEMES) -> dict[str, str]:
    """Macro name -> LaTeX text, from the aggregated tables and the workflow's settings; ``schemes``
    (experiment -> scheme) names each experiment's search in the text (\\SearchAll: GA or TPE)."""
    runs = pd.concat([tau_runs, compare_runs], ignore_index=True)
    thresholds = sorted(runs["stop_at"].dropna().unique())
    numbers = {
        "ScaleNote": tex_escape(scale_note),
        "Threshold": ", ".join(fmt_number(t, 3) for t in thresholds) or NA,
        "BootstrapResamples": str(n_resamples),
        "ConfidencePercent": fmt_number(100 * confidence, 1),
        "PaperCitation": tex_escape(PAPER_CITATION),
        "FollowupCitation": tex_escape(FOLLOWUP_CITATION),
        "TauSweepTasks": _list_text(sorted(tau_runs["task"].unique())),
        "TauSweepValues": _list_text(fmt_number(p, 3) for p in sorted(tau_runs["polyak"].unique())),
        "TauSweepSeeds": count_text(tau_runs.groupby(["task", "variant"])["seed"].nunique()),
        "TauSweepRuns": str(len(tau_runs)),
        "CompareTasks": _list_text(sorted(compare_runs["task"].unique())),
        "CompareSeeds": count_text(compare_runs.groupby(["task", "variant"])["seed"].nunique()),
        "CompareRuns": str(len(compare_runs)),
        "GARunsTotal": str(len(ga_best)),
        "GAGenerations": count_text(ga_best["generations"]),
        "GATrainings": str(int(ga_best["trainings"].sum())),
        "GAIndividuals": str(int(ga_progress["individuals"].sum())),
        "CompareTaskItems": _task_items(epochs, schemes),
        "SearchesName": tex_escape(searches_name(ga_best["experiment"].unique(), schemes)),
        "SearchKinds": tex_escape(search_kinds(ga_best["experiment"].unique(), schemes)),
    }
    for experiment in EXPERIMENTS:
        best = ga_best[ga_best["experiment"] == experiment]
        numbers[macro_name("GA runs", experiment)] = count_text(best.groupby("task")["ga_seed"].nunique())
        numbers[macro_name("GA tasks", experiment)] = _list_text(sorted(best["task"].unique()))
        numbers[macro_name("search", experiment)] = tex_escape(search_name(experiment, schemes))
    return numbers


def numbers_tex(numbers: dict[str, str], parts: Iterable[str] = ()) -> str:
    """The macro file: a flag per report part (true for ``parts``), then one ``\\newcommand`` per
    number, sorted by name."""
    parts = set(parts)
    unknown = sorted(parts - set(REPORT_PARTS))
    if unknown:
        raise ValueError(f"unknown report part(s) {', '.join(unknown)}; choose from: {', '.join(REPORT_PARTS)}")
    lines = ["% Generated by `gaher analysis numbers` from the aggregated tables; do not edit."]
    for part in REPORT_PARTS:
        flag = part_flag(part)
        lines.append(f"\\newif\\if{flag}\\{flag}{'true' if part in parts else 'false'}")
    for name in sorted(numbers):
        if not re.fullmatch(r"[A-Za-z]+", name):
            raise ValueError(f"{name!r} is not a valid LaTeX macro name (letters only)")
        lines.append(f"\\newcommand{{\\{name}}}{{{numbers[name]}}}")
    return "\n".join(lines) + "\n"
