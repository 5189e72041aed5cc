"""Table 1 (parameters) and the epochs table: tidy CSV, and Markdown / LaTeX renderings of it.

Tables read the aggregated CSVs (never raw logs) and put the published numbers of
:mod:`gaher.published` in columns beside ours.
"""

from __future__ import annotations

import os
import textwrap
from collections.abc import Callable, Iterable, Mapping, Sequence
from types import MappingProxyType

import numpy as np
import pandas as pd

from gaher.analysis.formatting import NA, fmt_interval, fmt_number, fmt_steps, fmt_steps_interval, tex_escape
from gaher.analysis.logs import with_int_columns
from gaher.analysis.statistics import (
    median_interval,
    paired_permutation_test,
    threshold_intervals,
    two_sample_permutation_test,
)
from gaher.atomic import write_text_atomic
from gaher.config import SEARCHED_PARAMS
from gaher.layout import ALL_SIX, POLYAK_GAMMA, RANDOM_SEARCH
from gaher.param_sets import ORIGINAL, PAPER_TABLE1_SET
from gaher.published import BASELINES_REPORTS, FOLLOWUP_EPOCHS, FOLLOWUP_NOTES, PAPER_TABLE1, task_family

SEARCH_NAMES: dict[str, str] = {"generational": "GA", "steady_state": "GA", "random": "random search", "tpe": "TPE"}
"""GA scheme (gaher.ga.config.SCHEMES) -> the name of its search in every table, figure and report
label: the GA experiments run the same machinery with any scheme, so the label must say which."""
GA_NAME, RANDOM_SEARCH_NAME = SEARCH_NAMES["generational"], SEARCH_NAMES["random"]
NO_SCHEMES: Mapping[str, str] = MappingProxyType({})
"""``schemes`` (experiment -> scheme) where none is given: every experiment searched by its default."""

_SEARCH_LABELS: dict[str, str] = {
    POLYAK_GAMMA: "{search} over polyak, gamma",
    ALL_SIX: "{search} over all six",
    RANDOM_SEARCH: "{search}",
}
"""How the tables name a search experiment, ``{search}`` its search's name (search_name)."""


def search_name(experiment: str, schemes: Mapping[str, str] = NO_SCHEMES) -> str:
    """The name of the search that ran ``experiment``: its scheme's in ``schemes`` (experiment ->
    scheme); an experiment not there ran its default, random search for `random`, else the GA."""
    default = "random" if experiment == RANDOM_SEARCH else "generational"
    return SEARCH_NAMES[schemes.get(experiment, default)]


def searches_name(experiments: Iterable[str], schemes: Mapping[str, str] = NO_SCHEMES) -> str:
    """The one name for several searches at once, capitalised for Table 1's headers: theirs where
    they share one ('GA', 'TPE', 'Random search'), 'Search' where they differ (a GA beside random
    search), the paper's GA where there is none."""
    names = {search_name(experiment, schemes) for experiment in experiments} or {GA_NAME}
    name = names.pop() if len(names) == 1 else "search"
    return name[:1].upper() + name[1:]


def method_label(method: str, schemes: Mapping[str, str] = NO_SCHEMES) -> str:
    """A compare method as the tables, figures and report name it: a named parameter set, or a search
    experiment with the name of its search (``schemes``: experiment -> scheme, see search_name)."""
    template = _SEARCH_LABELS.get(method)
    return METHOD_LABELS.get(method, method) if template is None else template.format(
        search=search_name(method, schemes))


def variant_label(method: str, ga_seed: float, schemes: Mapping[str, str] = NO_SCHEMES) -> str:
    """A compare variant as the tables and figures name it: a named set (``ga_seed`` NaN), or its search
    experiment's label and the search run whose best it trained ('TPE over all six, run 0')."""
    label = method_label(method, schemes)
    return label if pd.isna(ga_seed) else f"{label}, run {int(ga_seed)}"


METHOD_LABELS: dict[str, str] = {
    ORIGINAL: "original (baselines)",
    PAPER_TABLE1_SET: "paper's Table 1 (GA-found)",
    **{method: method_label(method) for method in _SEARCH_LABELS},
}
"""The compare methods in their order: the named parameter sets, then the search experiments of
Figures 2-4 as labelled when searched by their default (the GA's, random search's)."""

PARAM_LABELS: dict[str, tuple[str, str]] = {
    "gamma": ("gamma", r"$\gamma$"),
    "polyak": ("polyak (tau)", r"$\tau$ (polyak)"),
    "q_lr": ("Q_lr (critic)", r"$\alpha_{critic}$ (Q\_lr)"),
    "pi_lr": ("pi_lr (actor)", r"$\alpha_{actor}$ (pi\_lr)"),
    "random_eps": ("random_eps", r"$\epsilon$ (random\_eps)"),
    "noise_eps": ("noise_eps", r"$\eta$ (noise\_eps)"),
}
"""Parameter -> (Markdown label, LaTeX label), in the order of the paper's Table 1."""


PARAMS_COLUMNS = ["experiment", "task", "ga_seed", "parameter", "searched", "original", "ga", "fitness",
                  "paper_original", "paper_ga"]


def params_display_columns(search: str) -> list[str]:
    """Table 1's headers for reading, naming its experiments' search (searches_name); the paper's is a GA."""
    return [f"{search} experiment", "Task", "Parameter", "Original", f"{search} (best run)",
            f"{search} runs: median [min, max]", f"{search} runs", "Paper original", "Paper GA"]


EPOCHS_COLUMNS = ["task", "level", "group", "method", "ga_runs", "runs", "reached", "epochs_mean", "epochs_low",
                  "epochs_high", "env_steps_mean", "env_steps_low", "env_steps_high", "max_epochs", "stop_at",
                  "followup_epochs", "followup_note", "baselines_report"]
EPOCHS_DISPLAY_COLUMNS = ["Task", "Parameters", "Reached", "Epochs to threshold", "Env steps to threshold",
                          "Follow-up (epochs)", "baselines (Plappert et al. 2018)"]


def read_table(path: str | os.PathLike[str]) -> pd.DataFrame:
    """An aggregated CSV, with its integer columns as nullable integers (empty cells are NA)."""
    return with_int_columns(pd.read_csv(path))


def write_csv(frame: pd.DataFrame, path: str | os.PathLike[str]) -> None:
    """Write ``frame`` as CSV atomically; floats at 10 significant digits (no 0.6999999999999998),
    so the text is a pure function of the frame and stable across platforms."""
    write_text_atomic(path, frame.to_csv(index=False, lineterminator="\n", float_format="%.10g"))


def _unique_value(values: pd.Series, what: str) -> float:
    distinct = values.dropna().unique()
    if len(distinct) > 1:
        raise ValueError(f"{what} differs between runs: {sorted(distinct)}")
    return float(distinct[0]) if len(distinct) else float("nan")


def params_table(best: pd.DataFrame, runs: pd.DataFrame) -> pd.DataFrame:
    """Table 1, long: one row per GA run and parameter, ours beside the paper's.

    ``original`` is what the task's 'original' compare runs trained with, ``ga`` the best
    individual of the GA run (best.json); ``searched`` says whether the GA searched it.
    """
    rows = []
    for rec in best.itertuples(index=False):
        originals = runs[(runs["task"] == rec.task) & (runs["method"] == ORIGINAL)]
        searched = rec.searched.split(";")
        for name in PARAM_LABELS:
            rows.append({
                "experiment": rec.experiment, "task": rec.task, "ga_seed": rec.ga_seed, "parameter": name,
                "searched": name in searched,
                "original": _unique_value(originals[name], f"{rec.task} original {name}"),
                "ga": getattr(rec, name), "fitness": rec.fitness,
                "paper_original": PAPER_TABLE1[name][0], "paper_ga": PAPER_TABLE1[name][1],
            })
    return pd.DataFrame(rows, columns=PARAMS_COLUMNS)


def params_display(long: pd.DataFrame, tex: bool = False, schemes: Mapping[str, str] = NO_SCHEMES) -> pd.DataFrame:
    """Table 1 for reading: per experiment, task and searched parameter, the best GA run's value
    (highest fitness, ties to the lowest GA seed), the median and range over GA runs, the paper's;
    ``schemes`` (experiment -> scheme) names each experiment's search in its label and the headers."""
    columns = params_display_columns(searches_name(long["experiment"].unique(), schemes))
    if long.empty:
        # A config without GA runs (e.g. config/hard_tasks.yaml): a table that says so, not a crash.
        return pd.DataFrame([{c: ("no GA run in this config" if c == columns[0] else NA) for c in columns}],
                            columns=columns)
    rows = []
    for (experiment, task), frame in long[long["searched"].astype(bool)].groupby(["experiment", "task"], sort=True):
        best_seed = frame.sort_values(["fitness", "ga_seed"], ascending=[False, True])["ga_seed"].iloc[0]
        for name in PARAM_LABELS:
            values = frame[frame["parameter"] == name]
            if values.empty:
                continue
            ga = values["ga"]
            rows.append(dict(zip(columns, [
                method_label(experiment, schemes), task, PARAM_LABELS[name][1 if tex else 0],
                fmt_number(values["original"].iloc[0], 3),
                fmt_number(values.loc[values["ga_seed"] == best_seed, "ga"].iloc[0], 3),
                fmt_interval(ga.median(), ga.min(), ga.max(), 3), str(len(values)),
                fmt_number(values["paper_original"].iloc[0], 3), fmt_number(values["paper_ga"].iloc[0], 3),
            ], strict=True)))
    return pd.DataFrame(rows, columns=columns)


def _epochs_row(task: str, level: str, group: str, method: str, frame: pd.DataFrame, seed: int,
                n_resamples: int, confidence: float, ga_found: frozenset[str]) -> dict:
    epochs, steps = threshold_intervals(frame, seed, (task, level, group), n_resamples, confidence)
    followup = FOLLOWUP_EPOCHS.get(task_family(task))
    followup_value = (followup[0] if method == ORIGINAL else followup[1] if method in ga_found else None) \
        if followup else None
    return {
        "task": task, "level": level, "group": group, "method": method,
        "ga_runs": int(frame["ga_seed"].nunique()), "runs": len(frame), "reached": epochs.n,
        "epochs_mean": epochs.mean, "epochs_low": epochs.low, "epochs_high": epochs.high,
        "env_steps_mean": steps.mean, "env_steps_low": steps.low, "env_steps_high": steps.high,
        "max_epochs": int(frame["max_epochs"].max()), "stop_at": _unique_value(frame["stop_at"], "stop_at"),
        "followup_epochs": followup_value,
        "followup_note": FOLLOWUP_NOTES.get(task_family(task), "") if followup_value is not None else "",
        "baselines_report": BASELINES_REPORTS.get(task_family(task), "") if method == ORIGINAL else "",
    }


def epochs_table(runs: pd.DataFrame, seed: int, n_resamples: int = 2000, confidence: float = 0.95,
                 schemes: Mapping[str, str] = NO_SCHEMES) -> pd.DataFrame:
    """Epochs and env steps to the threshold per task, for each compare variant (level 'variant')
    and each method pooled over its GA runs (level 'method').

    Means and bootstrap intervals are over the runs that reached the threshold (``reached`` of
    ``runs``); runs that never did are counted, not averaged. The follow-up's means stand beside
    the original, Table 1 and the all-parameter experiment where a GA ran it (``schemes``:
    experiment -> scheme, see search_name).
    """
    # The follow-up's GA-tuned mean stands beside both GA-found sets: ours, where a GA searched all six
    # (not TPE or random search), and the paper's Table 1.
    ga_found = frozenset({PAPER_TABLE1_SET, *([ALL_SIX] if search_name(ALL_SIX, schemes) == GA_NAME else [])})
    rows = []
    for (task, variant), frame in runs.groupby(["task", "variant"], sort=True):
        rows.append(_epochs_row(task, "variant", variant, frame["method"].iloc[0], frame, seed, n_resamples,
                                confidence, ga_found))
    for (task, method), frame in runs.groupby(["task", "method"], sort=True):
        rows.append(_epochs_row(task, "method", method, method, frame, seed, n_resamples, confidence, ga_found))
    return pd.DataFrame(rows, columns=EPOCHS_COLUMNS)


def _method_order(method: str) -> int:
    return list(METHOD_LABELS).index(method) if method in METHOD_LABELS else len(METHOD_LABELS)


def epochs_display(table: pd.DataFrame, schemes: Mapping[str, str] = NO_SCHEMES) -> pd.DataFrame:
    """The epochs table for reading: one row per task and method (GA runs pooled), each search named
    by its scheme (``schemes``: experiment -> scheme)."""
    frame = table[table["level"] == "method"].copy()
    frame["order"] = frame["method"].map(_method_order)
    rows = []
    for rec in frame.sort_values(["task", "order"]).itertuples(index=False):
        rows.append({
            "Task": rec.task, "Parameters": method_label(rec.method, schemes),
            "Reached": f"{rec.reached}/{rec.runs}",
            "Epochs to threshold": fmt_interval(rec.epochs_mean, rec.epochs_low, rec.epochs_high, 1),
            "Env steps to threshold": fmt_steps_interval(rec.env_steps_mean, rec.env_steps_low,
                                                         rec.env_steps_high),
            "Follow-up (epochs)": fmt_number(rec.followup_epochs, 1),
            "baselines (Plappert et al. 2018)": rec.baselines_report if isinstance(rec.baselines_report, str)
            and rec.baselines_report else NA,
        })
    return pd.DataFrame(rows, columns=EPOCHS_DISPLAY_COLUMNS)


GA_STUDY_COLUMNS = ["arm", "experiment", "task", "ga_runs", "trainings", "env_steps_trained",
                    "env_steps_per_ga_run", "best_fitness_mean", "best_fitness_min", "best_fitness_max",
                    "best_train_runs", "best_learners", "best_env_steps_mean", "best_env_steps_min",
                    "best_env_steps_max", "runs", "reached", "epochs_mean", "epochs_low", "epochs_high",
                    "env_steps_mean", "env_steps_low", "env_steps_high"]
_HELD_OUT_COLUMNS = GA_STUDY_COLUMNS[GA_STUDY_COLUMNS.index("runs"):]
GA_STUDY_DISPLAY_COLUMNS = ["Arm", "Search runs", "Trainings", "Env steps spent (per search run)",
                            "Best fitness: mean [min, max]", "Bests' training runs that reached the threshold",
                            "Best: env steps to threshold, training seed", "Held-out: reached",
                            "Held-out: epochs to threshold", "Held-out: env steps to threshold"]


def ga_study_table(arms: Sequence[tuple[str, str, pd.DataFrame, pd.DataFrame, pd.DataFrame]]) -> pd.DataFrame:
    """One row per arm of a GA study (docs/ga.md): what its GA runs spent and what their best gave.

    Each arm is (label, experiment, ga_progress, ga_best, epochs table) from its own results
    directory. Spent: trainings and env steps over all its GA runs (``env_steps_trained``). Found:
    the best fitness of each GA run, and, in a unit that arms with different fitnesses share, how
    many of the bests' training runs reached the threshold (one per best, or one per training seed
    of a best on several) and the env steps to it of the bests on one training seed. Held
    out: the epochs table's row of the experiment pooled over its GA runs (its best parameters
    trained on the evaluation seeds), mean and interval as there.
    """
    rows = []
    for label, experiment, progress, best, epochs in arms:
        progress = progress[progress["experiment"] == experiment]
        best = best[best["experiment"] == experiment]
        held_out = epochs[(epochs["level"] == "method") & (epochs["method"] == experiment)]
        if best.empty or len(held_out) != 1:
            raise ValueError(f"arm {label!r}: its tables hold no GA run of experiment {experiment!r} with "
                             "held-out runs (is the experiment enabled, and compare on, in its config?)")
        ga_runs, spent = len(best), int(progress["env_steps_trained"].sum())
        learners = best["env_steps_to_threshold"].dropna()
        rows.append({
            "arm": label, "experiment": experiment, "task": ";".join(sorted(best["task"].unique())),
            "ga_runs": ga_runs, "trainings": int(progress["trained"].sum()), "env_steps_trained": spent,
            "env_steps_per_ga_run": spent / ga_runs, "best_fitness_mean": float(best["fitness"].mean()),
            "best_fitness_min": float(best["fitness"].min()), "best_fitness_max": float(best["fitness"].max()),
            "best_train_runs": int(best["train_runs"].sum()), "best_learners": int(best["train_reached"].sum()),
            "best_env_steps_mean": learners.mean(),
            "best_env_steps_min": learners.min(), "best_env_steps_max": learners.max(),
            **{column: held_out[column].iloc[0] for column in _HELD_OUT_COLUMNS},
        })
    return pd.DataFrame(rows, columns=GA_STUDY_COLUMNS)


STUDY_TESTS_COLUMNS = ["arm", "experiment", "task", "ga_runs", "seeds", "max_epochs", "epochs_mean", "epochs_min",
                       "epochs_max", "reference", "reference_difference", "reference_p", "original_difference",
                       "original_faster", "original_slower", "original_p"]
STUDY_TESTS_DISPLAY_COLUMNS = ["Arm", "Search runs x held-out seeds", "Held-out epochs per search run: mean [min, max]",
                               "vs the reference arm: difference, p (exact, runs)",
                               "vs original: original - arm, faster / slower seeds, p (exact, paired over seeds)"]


def study_tests(arms: Sequence[tuple[str, str, pd.DataFrame]], reference: str) -> pd.DataFrame:
    """Each arm of a study tested against the reference arm and against the original parameters,
    from each arm's runs_compare table: (label, experiment, runs) in, one row per arm out.

    A held-out run counts its epochs to the threshold, or max_epochs + 1 where it never reached it
    (the least it could be). Against the reference arm, the unit is the GA run (its best's mean over
    the held-out seeds): an exact two-sample permutation test of the arms' means over their GA runs.
    Against the original, the unit is the seed: per seed, the arm's mean over its GA runs' bests
    against the original's run, an exact paired sign-flip test. Every arm must share the held-out seeds.
    """
    counted: dict[str, pd.DataFrame] = {}
    originals: dict[str, pd.Series] = {}
    for label, experiment, runs in arms:
        bests = runs[runs["method"] == experiment]
        original = runs[runs["method"] == ORIGINAL]
        if bests.empty or original.empty:
            raise ValueError(f"arm {label!r}: its runs table holds no held-out runs of experiment "
                             f"{experiment!r} and of the original parameters")
        cap = int(max(bests["max_epochs"].max(), original["max_epochs"].max()))
        value = bests["epochs_to_threshold"].astype(float).fillna(cap + 1)
        counted[label] = bests.assign(counted=value).pivot_table(index="ga_seed", columns="seed", values="counted")
        originals[label] = original.set_index("seed")["epochs_to_threshold"].astype(float).fillna(cap + 1)
    seeds = {label: tuple(frame.columns) for label, frame in counted.items()}
    if len(set(seeds.values())) != 1 or counted[reference].isna().to_numpy().any():
        raise ValueError(f"the arms' held-out seeds differ: {seeds}; a test needs the same seeds for every best")
    ref_runs = counted[reference].mean(axis=1).to_numpy()
    rows = []
    for label, experiment, runs in arms:
        per_run = counted[label].mean(axis=1).to_numpy()
        per_seed = counted[label].mean(axis=0)
        cap = int(runs["max_epochs"].max())
        against = two_sample_permutation_test(per_run, ref_runs) if label != reference else None
        paired = paired_permutation_test(originals[label].loc[per_seed.index].to_numpy(), per_seed.to_numpy(),
                                         censored_at=cap + 1)
        rows.append({
            "arm": label, "experiment": experiment, "task": ";".join(sorted(runs["task"].unique())),
            "ga_runs": len(per_run), "seeds": len(per_seed), "max_epochs": cap,
            "epochs_mean": float(per_run.mean()), "epochs_min": float(per_run.min()),
            "epochs_max": float(per_run.max()), "reference": reference,
            "reference_difference": against.mean_difference if against else np.nan,
            "reference_p": against.p_value if against else np.nan,
            "original_difference": paired.mean_difference, "original_faster": paired.faster,
            "original_slower": paired.slower, "original_p": paired.p_value,
        })
    return pd.DataFrame(rows, columns=STUDY_TESTS_COLUMNS)


def study_tests_display(table: pd.DataFrame) -> pd.DataFrame:
    reference_runs = dict(zip(table["arm"], table["ga_runs"], strict=True))
    rows = []
    for rec in table.itertuples(index=False):
        vs_reference = f"(the reference, {rec.arm})" if pd.isna(rec.reference_p) else \
            f"{fmt_number(rec.reference_difference, 2)}, p = {fmt_number(rec.reference_p, 3)} " \
            f"(n = {rec.ga_runs} vs {reference_runs[rec.reference]})"
        rows.append({
            "Arm": rec.arm, "Search runs x held-out seeds": f"{rec.ga_runs} x {rec.seeds}",
            "Held-out epochs per search run: mean [min, max]": fmt_interval(rec.epochs_mean, rec.epochs_min,
                                                                        rec.epochs_max, 2),
            "vs the reference arm: difference, p (exact, runs)": vs_reference,
            "vs original: original - arm, faster / slower seeds, p (exact, paired over seeds)":
                f"{fmt_number(rec.original_difference, 2)}, {rec.original_faster} / {rec.original_slower}, "
                f"p = {fmt_number(rec.original_p, 3)} (n = {rec.seeds})",
        })
    return pd.DataFrame(rows, columns=STUDY_TESTS_DISPLAY_COLUMNS)


def ga_study_spent(arms: Sequence[tuple[str, str, pd.DataFrame]]) -> pd.DataFrame:
    """Trainings and env steps each GA run of each arm spent: (label, experiment, ga_progress) in,
    one row per arm and GA run out (the dots of the study figure)."""
    frames = []
    for label, experiment, progress in arms:
        runs = progress[progress["experiment"] == experiment]
        if runs.empty:
            raise ValueError(f"arm {label!r}: its ga_progress holds no GA run of experiment {experiment!r}")
        spent = runs.groupby("ga_seed", sort=True)[["trained", "env_steps_trained"]].sum().reset_index()
        frames.append(spent.assign(arm=label, experiment=experiment))
    return pd.concat(frames, ignore_index=True)[["arm", "experiment", "ga_seed", "trained", "env_steps_trained"]]


def ga_study_display(table: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for rec in table.itertuples(index=False):
        rows.append({
            "Arm": rec.arm, "Search runs": str(rec.ga_runs), "Trainings": str(rec.trainings),
            "Env steps spent (per search run)":
                f"{fmt_steps(rec.env_steps_trained)} ({fmt_steps(rec.env_steps_per_ga_run)})",
            "Best fitness: mean [min, max]": fmt_interval(rec.best_fitness_mean, rec.best_fitness_min,
                                                          rec.best_fitness_max, 3),
            "Bests' training runs that reached the threshold": f"{rec.best_learners}/{rec.best_train_runs}",
            "Best: env steps to threshold, training seed": fmt_steps_interval(rec.best_env_steps_mean,
                                                                              rec.best_env_steps_min,
                                                                              rec.best_env_steps_max),
            "Held-out: reached": f"{rec.reached}/{rec.runs}",
            "Held-out: epochs to threshold": fmt_interval(rec.epochs_mean, rec.epochs_low, rec.epochs_high, 1),
            "Held-out: env steps to threshold": fmt_steps_interval(rec.env_steps_mean, rec.env_steps_low,
                                                                   rec.env_steps_high),
        })
    return pd.DataFrame(rows, columns=GA_STUDY_DISPLAY_COLUMNS)


def render_markdown(frame: pd.DataFrame) -> str:
    """A GitHub-flavoured Markdown table of the string cells of ``frame``."""
    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    lines = [line(frame.columns), line(["---"] * len(frame.columns))]
    lines.extend(line(row) for row in frame.itertuples(index=False))
    return "\n".join(lines) + "\n"


LATEX_HEADER_WIDTH = 12
"""Characters per line of a LaTeX table's header cell: a longer header ('Original: median epochs
[interval]') stacks its words on lines of at most this many, so that it no longer sets its column's
width and the report's wide tables shrink less to fit the page."""


def _latex_header(text: str) -> str:
    """``text`` escaped, its words on lines of at most LATEX_HEADER_WIDTH characters in a one-column
    tabular aligned at its bottom line. Each line ends in a row end and an empty group: a bare row
    end would read a next line opening with '[' ('[interval]') as its optional length."""
    lines = textwrap.wrap(text, LATEX_HEADER_WIDTH, break_long_words=False, break_on_hyphens=False)
    if len(lines) < 2:
        return tex_escape(text)
    return r"\begin{tabular}[b]{@{}l@{}}" + r" \\{} ".join(tex_escape(line) for line in lines) \
        + r"\end{tabular}"


def render_latex(frame: pd.DataFrame, raw_columns: Sequence[str] = ()) -> str:
    """A booktabs ``tabular`` of ``frame``, long headers stacked (_latex_header); cells of
    ``raw_columns`` are LaTeX already, the rest escaped."""
    def cell(column: str, value: object) -> str:
        return str(value) if column in raw_columns else tex_escape(value)

    lines = [r"\begin{tabular}{" + "l" * len(frame.columns) + "}", r"\toprule",
             " & ".join(_latex_header(c) for c in frame.columns) + r" \\", r"\midrule"]
    lines.extend(" & ".join(cell(c, v) for c, v in zip(frame.columns, row, strict=True)) + r" \\"
                 for row in frame.itertuples(index=False))
    lines += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


PAIRED_COLUMNS = ["task", "variant", "method", "ga_seed", "baseline", "pairs", "max_epochs", "baseline_reached",
                  "reached", "baseline_median", "baseline_median_low", "baseline_median_high", "median",
                  "median_low", "median_high", "median_coverage", "mean_difference", "faster", "slower", "p_value"]
PAIRED_DISPLAY_COLUMNS = ["Task", "Parameters", "Seeds (paired)", "Reached", "Median epochs [interval]",
                          "Interval coverage", "Original: reached", "Original: median epochs [interval]",
                          "Original - these (epochs, mean)", "Faster / slower on", "p (exact, two-sided)"]


def paired_table(runs: pd.DataFrame, baseline: str = ORIGINAL, confidence: float = 0.95) -> pd.DataFrame:
    """Each compare variant against ``baseline`` on the seeds both trained, per task.

    A run that never reached the threshold within ``max_epochs`` is censored: it counts as never in
    the medians (distribution-free order-statistic intervals, gaher.analysis.statistics.median_interval)
    and at max_epochs + 1 in the paired exact sign-flip test of the mean difference (baseline minus
    variant: positive when the variant is faster).
    """
    rows = []
    for task, frame in runs.groupby("task", sort=True):
        base = frame[frame["variant"] == baseline].set_index("seed")
        for variant, other in frame[frame["variant"] != baseline].groupby("variant", sort=True):
            other = other.set_index("seed")
            seeds = sorted(set(base.index) & set(other.index))
            if not seeds:
                continue
            cap = int(max(base.loc[seeds, "max_epochs"].max(), other.loc[seeds, "max_epochs"].max()))
            a = base.loc[seeds, "epochs_to_threshold"].to_numpy(dtype=float, na_value=np.nan)
            b = other.loc[seeds, "epochs_to_threshold"].to_numpy(dtype=float, na_value=np.nan)
            test = paired_permutation_test(a, b, censored_at=cap + 1)
            ma, mb = median_interval(a, confidence), median_interval(b, confidence)
            rows.append({
                "task": task, "variant": variant, "method": other["method"].iloc[0],
                "ga_seed": other["ga_seed"].iloc[0], "baseline": baseline,
                "pairs": test.n, "max_epochs": cap, "baseline_reached": int(np.isfinite(a).sum()),
                "reached": int(np.isfinite(b).sum()), "baseline_median": ma.median, "baseline_median_low": ma.low,
                "baseline_median_high": ma.high, "median": mb.median, "median_low": mb.low,
                "median_high": mb.high, "median_coverage": mb.coverage, "mean_difference": test.mean_difference,
                "faster": test.faster, "slower": test.slower, "p_value": test.p_value,
            })
    return pd.DataFrame(rows, columns=PAIRED_COLUMNS)


def _median_text(median: float, low: float, high: float, beyond: str,
                 fmt: Callable[[float], str] = lambda value: fmt_number(value, 1)) -> str:
    """'10 [9, 11]'; ``beyond`` ('> 50', 'never') for a bound beyond every run that reached the
    threshold; 'n/a (at most half reached)' without a median."""
    def bound(value: float) -> str:
        return beyond if np.isinf(value) else fmt(value)

    if pd.isna(median):
        return f"{NA} (at most half reached) [{bound(low)}, {bound(high)}]"
    return f"{bound(median)} [{bound(low)}, {bound(high)}]"


def paired_display(table: pd.DataFrame, schemes: Mapping[str, str] = NO_SCHEMES) -> pd.DataFrame:
    """The paired comparison for reading, each variant named by variant_label (``schemes``: see
    search_name); an interval from fewer than 6 seeds is their range."""
    rows = []
    for rec in table.itertuples(index=False):
        beyond = f"> {rec.max_epochs}"
        rows.append({
            "Task": rec.task, "Parameters": variant_label(rec.method, rec.ga_seed, schemes),
            "Seeds (paired)": str(rec.pairs), "Reached": f"{rec.reached}/{rec.pairs}",
            "Median epochs [interval]": _median_text(rec.median, rec.median_low, rec.median_high, beyond),
            "Interval coverage": f"{rec.median_coverage:.0%}" + (" (the range)" if rec.pairs < 6 else ""),
            "Original: reached": f"{rec.baseline_reached}/{rec.pairs}",
            "Original: median epochs [interval]": _median_text(rec.baseline_median, rec.baseline_median_low,
                                                               rec.baseline_median_high, beyond),
            "Original - these (epochs, mean)": fmt_number(rec.mean_difference, 1),
            "Faster / slower on": f"{rec.faster} / {rec.slower} of {rec.pairs}",
            "p (exact, two-sided)": fmt_number(rec.p_value, 3),
        })
    return pd.DataFrame(rows, columns=PAIRED_DISPLAY_COLUMNS)


SEARCH_COLUMNS = ["task", "level", "method", "ga_seed", "trainings", "env_steps_trained", "searched",
                  *SEARCHED_PARAMS, "runs", "reached", "max_epochs", "epochs_median", "epochs_low", "epochs_high",
                  "coverage", "env_steps_median", "env_steps_low", "env_steps_high"]
SEARCH_DISPLAY_COLUMNS = ["Task", "Search", "Run", "Trainings", "Env steps spent", "Best's parameters",
                          "Held-out: reached", "Median epochs [interval]", "Median env steps [interval]",
                          "Interval coverage"]


def _held_out(frame: pd.DataFrame, confidence: float) -> dict:
    epochs = median_interval(frame["epochs_to_threshold"].to_numpy(dtype=float, na_value=np.nan), confidence)
    steps = median_interval(frame["env_steps_to_threshold"].to_numpy(dtype=float, na_value=np.nan), confidence)
    return {"runs": len(frame), "reached": int(frame["epochs_to_threshold"].notna().sum()),
            "max_epochs": int(frame["max_epochs"].max()), "epochs_median": epochs.median,
            "epochs_low": epochs.low, "epochs_high": epochs.high, "coverage": epochs.coverage,
            "env_steps_median": steps.median, "env_steps_low": steps.low, "env_steps_high": steps.high}


def search_table(progress: pd.DataFrame, best: pd.DataFrame, runs: pd.DataFrame,
                 confidence: float = 0.95) -> pd.DataFrame:
    """Per task, what each search run spent and what its best gave on the held-out seeds: one row per
    compare variant (level 'variant': each GA or random-search run's best, and each named parameter
    set) and one per search method pooled over its runs (level 'method'), the levels of the epochs
    table (a named set is one variant: no pooled row). Held out: reached k/n and the median epochs and env steps
    to the threshold with their order-statistic interval, a never-reached run counting as beyond
    every bound (gaher.analysis.statistics.median_interval), so censored runs are not averaged away."""
    rows = []
    for task, frame in runs.groupby("task", sort=True):
        for method, held in frame[frame["ga_seed"].isna()].groupby("method", sort=True):
            params = held.iloc[0]
            rows.append({"task": task, "level": "variant", "method": method, "searched": "",
                         **{name: params[name] for name in SEARCHED_PARAMS}, **_held_out(held, confidence)})
        searches = frame[frame["ga_seed"].notna()]
        for method, held_all in searches.groupby("method", sort=True):
            spent = progress[(progress["experiment"] == method) & (progress["task"] == task)]
            bests = best[(best["experiment"] == method) & (best["task"] == task)]
            for ga_seed, held in held_all.groupby("ga_seed", sort=True):
                run_spent = spent[spent["ga_seed"] == ga_seed]
                run_best = bests[bests["ga_seed"] == ga_seed]
                if run_best.empty:
                    raise ValueError(f"{task} {method} GA run {ga_seed}: held-out runs but no best in ga_best")
                rows.append({"task": task, "level": "variant", "method": method, "ga_seed": int(ga_seed),
                             "trainings": int(run_spent["trained"].sum()),
                             "env_steps_trained": int(run_spent["env_steps_trained"].sum()),
                             "searched": run_best["searched"].iloc[0],
                             **{name: run_best[name].iloc[0] for name in SEARCHED_PARAMS},
                             **_held_out(held, confidence)})
            rows.append({"task": task, "level": "method", "method": method,
                         "trainings": int(spent["trained"].sum()),
                         "env_steps_trained": int(spent["env_steps_trained"].sum()),
                         "searched": bests["searched"].iloc[0] if len(bests) else "",
                         **_held_out(held_all, confidence)})
    return with_int_columns(pd.DataFrame(rows, columns=SEARCH_COLUMNS))


def search_display(table: pd.DataFrame, schemes: Mapping[str, str] = NO_SCHEMES) -> pd.DataFrame:
    """The search table for reading: the named parameter sets first, then each search's runs and
    their pool, each search named by its scheme (``schemes``: experiment -> scheme); the best's
    parameters are the ones its search searched (the sets show those too)."""
    rows = []
    for task, frame in table.groupby("task", sort=True):
        searched = [name for name in SEARCHED_PARAMS
                    if any(name in str(s).split(";") for s in frame["searched"] if isinstance(s, str))]
        shown = searched or list(SEARCHED_PARAMS)
        for rec in frame.itertuples(index=False):
            cap = f"> {rec.max_epochs}"
            label = method_label(rec.method, schemes)
            if rec.method == RANDOM_SEARCH and isinstance(rec.searched, str) and rec.searched:
                names = rec.searched.split(";")  # random search searches what its config (or match) says
                label = f"{label} over {', '.join(names) if len(names) < len(SEARCHED_PARAMS) else 'all six'}"
            params = (", ".join(f"{name} {fmt_number(getattr(rec, name), 3)}" for name in shown)
                      if rec.level != "method" else NA)
            rows.append({
                "Task": task, "Search": label,
                "Run": "all runs" if rec.level == "method" else NA if pd.isna(rec.ga_seed) else f"run {rec.ga_seed}",
                "Trainings": NA if pd.isna(rec.trainings) else str(rec.trainings),
                "Env steps spent": fmt_steps(rec.env_steps_trained), "Best's parameters": params,
                "Held-out: reached": f"{rec.reached}/{rec.runs}",
                "Median epochs [interval]": _median_text(rec.epochs_median, rec.epochs_low, rec.epochs_high, cap),
                "Median env steps [interval]": _median_text(rec.env_steps_median, rec.env_steps_low,
                                                            rec.env_steps_high, "never", fmt_steps),
                "Interval coverage": f"{rec.coverage:.0%}" + (" (the range)" if rec.runs < 6 else ""),
            })
    return pd.DataFrame(rows, columns=SEARCH_DISPLAY_COLUMNS)
