"""The figures, drawn from the aggregated tables only (matplotlib's Agg and PDF canvases, no pyplot).

Restyling a figure re-runs a plot rule and nothing upstream. Every figure states its task(s)
in the panel titles and the scale note and seed count in its title; files are written
atomically, with fixed metadata, so a re-run gives the same bytes.
"""

from __future__ import annotations

import io
import os
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from gaher.analysis.formatting import count_text, counted, fmt_number
from gaher.analysis.statistics import bootstrap_is_range, reached_share
from gaher.analysis.tables import METHOD_LABELS, NO_SCHEMES, method_label, search_name, variant_label
from gaher.atomic import write_bytes_atomic
from gaher.layout import ALL_SIX, POLYAK_GAMMA
from gaher.param_sets import ORIGINAL, PARAM_SETS

AXES: dict[str, str] = {"epochs": "epoch", "env_steps": "env_steps"}
"""Figure x axis -> summary column: epochs as in the paper, env steps to compare across setups."""

_XLABEL = {"epochs": "epoch", "env_steps": "env steps (all workers)"}
_METADATA = {"pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
             "png": {"Software": None}}
_ORIGINAL_STYLE = {"color": "black", "linestyle": "--"}
_LEGEND_ROW_IN = 0.16
"""Height in inches of one legend entry at fontsize 7, for legends placed below a panel."""


def save_figure(fig: Figure, paths: Sequence[str | os.PathLike[str]]) -> None:
    """Save ``fig`` to each path (format from the suffix), each atomically.

    The layout is solved once, at the first save, then frozen for the other formats.
    """
    for i, path in enumerate(map(Path, paths)):
        if i == 1:
            fig.set_layout_engine("none")
        fmt = path.suffix.lstrip(".").lower()
        buffer = io.BytesIO()
        fig.savefig(buffer, format=fmt, dpi=150, metadata=_METADATA.get(fmt))
        write_bytes_atomic(path, buffer.getvalue())


def _grid(n_rows: int, n_cols: int, legend_rows: int = 0) -> tuple[Figure, list[list[Axes]]]:
    """``legend_rows``: entries of a legend drawn below each panel row, which the figure grows by."""
    height = (3.4 + _LEGEND_ROW_IN * legend_rows) * max(n_rows, 1) + 0.8
    fig = Figure(figsize=(4.6 * n_cols, height), layout="constrained")
    axes = fig.subplots(max(n_rows, 1), n_cols, squeeze=False)
    return fig, [list(row) for row in axes]


def _task_panels(tasks: Sequence[object], legend_rows: int = 0) -> tuple[Figure, list[Axes]]:
    """A grid of up to three columns with one panel per task (in order); spare panels are blank."""
    n_cols = min(len(tasks), 3)
    fig, axes = _grid(-(-len(tasks) // n_cols), n_cols, legend_rows)
    flat = [ax for row in axes for ax in row]
    for ax in flat[len(tasks):]:
        ax.set_axis_off()
    return fig, flat[: len(tasks)]


def _empty(title: str, scale_note: str) -> Figure:
    fig, axes = _grid(1, 1)
    axes[0][0].text(0.5, 0.5, "no runs of this kind in this config", ha="center", va="center")
    axes[0][0].set_axis_off()
    _title(fig, title, scale_note)
    return fig


def _curve(ax: Axes, frame: pd.DataFrame, axis: str, label: str, **style: object) -> None:
    frame = frame.sort_values("epoch")
    x = frame[AXES[axis]]
    # A curve of one epoch (every seed reached the threshold in its first) is a point: mark it.
    marker = "o" if len(frame) == 1 else None
    (line,) = ax.plot(x, frame["mean"], label=label, linewidth=1.6, marker=marker, **style)
    ax.fill_between(x, frame["low"], frame["high"], color=line.get_color(), alpha=0.18, linewidth=0)


def _style_axes(ax: Axes, axis: str, title: str, threshold: float | None) -> None:
    if threshold is not None:
        ax.axhline(threshold, color="grey", linewidth=0.8, linestyle=":")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(_XLABEL[axis])
    if axis == "epochs":
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel("test success rate")
    ax.set_ylim(-0.03, 1.03)
    ax.grid(alpha=0.3)
    # 'best' places each legend where it covers the fewest points (a learning curve's lower right
    # is where a task that does not learn keeps its data).
    ax.legend(fontsize=7, loc="best")


def _title(fig: Figure, text: str, scale_note: str) -> None:
    """The figure's title above, its scale note in small type below the panels (a PNG shown on its
    own, as in the README, still says what it was run at; the report's captions repeat it)."""
    width = int(13 * fig.get_figwidth())
    fig.suptitle("\n".join(textwrap.wrap(text, width)), fontsize=10)
    fig.supxlabel("\n".join(textwrap.wrap(f"scale: {scale_note}", int(1.3 * width))), fontsize=7, color="0.35")


def _curves_title(fig: Figure, summary: pd.DataFrame, what: str, scale_note: str, axis: str,
                  per: str = "line") -> None:
    """Title of a curve figure: what, x axis, seeds per line (from ``summary``'s variant-level
    ``n``), the interval's coverage, the scale."""
    seeds = summary[summary["level"] == "variant"].groupby(["task", "group"])["n"].max()
    _title(fig, f"{what}: test success vs {_XLABEL[axis]}, mean over {counted(count_text(seeds), 'seed')} "
           f"per {per}, {_band_text(seeds, summary['confidence'])}", scale_note)


def _band_text(n: pd.Series, confidence: pd.Series) -> str:
    """What a curve's band is: the bootstrap interval's coverage, and that it is the seeds' range
    where every line has so few seeds that the bootstrap can give nothing else."""
    coverage = ", ".join(fmt_number(100 * c, 1) for c in sorted(confidence.unique()))
    is_range = all(bootstrap_is_range(int(k), c) for k in n.unique() for c in confidence.unique())
    return f"{coverage}% bootstrap interval" + (" (with so few seeds, their range)" if is_range else "")


def _threshold(summary: pd.DataFrame) -> float | None:
    values = summary["stop_at"].dropna().unique()
    return float(values[0]) if len(values) == 1 else None


def plot_tau_sweep(summary: pd.DataFrame, axis: str, scale_note: str) -> Figure:
    """The paper's Figure 1: one panel per task, one line per polyak value."""
    title = "Polyak (tau) sweep"
    if summary.empty:
        return _empty(title, scale_note)
    tasks = sorted(summary["task"].unique())
    fig, axes = _grid(1, len(tasks))
    for ax, task in zip(axes[0], tasks, strict=True):
        frame = summary[summary["task"] == task]
        for polyak, curve in frame.groupby("polyak", sort=True):
            _curve(ax, curve, axis, f"polyak {fmt_number(polyak, 3)}")
        _style_axes(ax, axis, task, _threshold(summary))
    _curves_title(fig, summary, title, scale_note, axis)
    return fig


def _compare_tasks(summary: pd.DataFrame, experiment: str) -> list[str]:
    return sorted(summary.loc[summary["method"] == experiment, "task"].unique())


def plot_polyak_gamma(summary: pd.DataFrame, axis: str, scale_note: str,
                      experiment: str = POLYAK_GAMMA, controls: Sequence[str] = (),
                      schemes: Mapping[str, str] = NO_SCHEMES) -> Figure:
    """The paper's Figures 2-3, one row per task and search: (a) each GA run's best parameters vs the
    original, (b) all GA runs pooled vs the original; then the same for each of ``controls``
    (random search matched to the GA, which searched polyak and gamma too). Each search is named by
    its scheme (``schemes``: experiment -> scheme)."""
    searches = [experiment, *controls]
    title = f"{search_name(experiment, schemes)} over polyak and gamma" + (
        " and random search matched to it" if controls else f" ({experiment})")
    rows = [(task, search) for task in _compare_tasks(summary, experiment) for search in searches
            if task in _compare_tasks(summary, search)]
    if not rows:
        return _empty(title, scale_note)
    fig, axes = _grid(len(rows), 2)
    first_of_task: dict[str, Axes] = {}
    for (ax_a, ax_b), (task, search) in zip(axes, rows, strict=True):
        # One x-axis per task, so that its GA and control rows read on the same epoch scale.
        shared = first_of_task.setdefault(task, ax_a)
        for ax in (ax_a, ax_b):
            if ax is not shared:
                ax.sharex(shared)
        frame = summary[summary["task"] == task]
        variants = frame[(frame["level"] == "variant") & (frame["method"] == search)]
        original = frame[(frame["level"] == "variant") & (frame["method"] == ORIGINAL)]
        who = search_name(search, schemes)  # the GA's (or TPE's), or its control's: random search
        for ga_seed, curve in variants.groupby("ga_seed", sort=True):
            _curve(ax_a, curve, axis, f"{who} run {ga_seed}")
        pooled = frame[(frame["level"] == "method") & (frame["method"] == search)]
        _curve(ax_b, pooled, axis, f"average of {counted(variants['ga_seed'].nunique(), who + ' run')}")
        for ax in (ax_a, ax_b):
            if not original.empty:
                _curve(ax, original, axis, "original", **_ORIGINAL_STYLE)
        _style_axes(ax_a, axis, f"(a) {task}: each {who} run's best vs original", _threshold(summary))
        _style_axes(ax_b, axis, f"(b) {task}: their average vs original", _threshold(summary))
    used = summary[summary["task"].isin([task for task, _ in rows]) & summary["method"].isin([*searches, ORIGINAL])]
    _curves_title(fig, used, title, scale_note, axis)
    return fig


def plot_all_params(summary: pd.DataFrame, axis: str, scale_note: str, experiment: str = ALL_SIX,
                    schemes: Mapping[str, str] = NO_SCHEMES) -> Figure:
    """The paper's Figure 4: one panel per task, the original vs the GA-found parameters (all GA
    runs of the task pooled), the search named by its scheme (``schemes``: experiment -> scheme)."""
    search = search_name(experiment, schemes)
    title = f"{search} over all six parameters ({experiment})"
    tasks = _compare_tasks(summary, experiment)
    if not tasks:
        return _empty(title, scale_note)
    n_cols = min(len(tasks), 3)
    fig, axes = _grid(-(-len(tasks) // n_cols), n_cols)
    flat = [ax for row in axes for ax in row]
    pooled = summary[summary["level"] == "method"]
    for ax, task in zip(flat, tasks, strict=False):
        frame = pooled[pooled["task"] == task]
        ga = frame[frame["method"] == experiment]
        n_runs = summary.loc[(summary["task"] == task) & (summary["level"] == "variant")
                             & (summary["method"] == experiment), "ga_seed"].nunique()
        _curve(ax, ga, axis, f"{search}-found ({counted(n_runs, f'{search} run')})")
        original = frame[frame["method"] == ORIGINAL]
        if not original.empty:
            _curve(ax, original, axis, "original", **_ORIGINAL_STYLE)
        _style_axes(ax, axis, task, _threshold(summary))
    for ax in flat[len(tasks):]:
        ax.set_axis_off()
    used = summary[summary["task"].isin(tasks) & summary["method"].isin([experiment, ORIGINAL])]
    per = f"parameter set ({search}-found: all {search} runs of a task pooled)"
    _curves_title(fig, used, title, scale_note, axis, per)
    return fig


def plot_param_sets(summary: pd.DataFrame, axis: str, scale_note: str,
                    schemes: Mapping[str, str] = NO_SCHEMES) -> Figure:
    """Beyond the paper: one panel per compared task, one line per compare method (each named
    parameter set, each GA experiment with its runs pooled, named by its scheme: ``schemes``).

    The mean and its interval are drawn solid over the epochs that every seed of the method logged;
    with compare.stop a run ends at the threshold, so later epochs average only the seeds still
    training (a biased mean, drawn dotted and without a band). A method with one seed is drawn as
    that run (its interval is a line).
    """
    title = "Parameter sets compared"
    pooled = summary[summary["level"] == "method"]
    tasks = sorted(pooled["task"].unique())
    if not tasks:
        return _empty(title, scale_note)
    fig, panels = _task_panels(tasks)
    order = [*PARAM_SETS, *(m for m in METHOD_LABELS if m not in PARAM_SETS)]
    variants = summary[summary["level"] == "variant"]
    for ax, task in zip(panels, tasks, strict=True):
        frame = pooled[pooled["task"] == task]
        methods = sorted(frame["method"].unique(), key=lambda m: order.index(m) if m in order else len(order))
        for i, method in enumerate(methods):
            curve = frame[frame["method"] == method]
            runs = int(curve["n"].max())
            complete = curve[curve["n"] == runs]
            label = f"{method_label(method, schemes)} ({_pooled_text(variants, task, method, runs)})"
            style = _ORIGINAL_STYLE if method == ORIGINAL else {"color": f"C{i % 10}"}
            _curve(ax, complete, axis, label, **style)
            later = curve[curve["epoch"] >= complete["epoch"].max()].sort_values("epoch")
            if len(later) > 1:  # after the first seed stopped: the seeds still training, dotted, no band
                ax.plot(later[AXES[axis]], later["mean"], color=style["color"], linestyle=":", linewidth=1.2,
                        alpha=0.8)
        _style_axes(ax, axis, task, _threshold(summary))
    _curves_title(fig, summary, title, scale_note, axis, "parameter set (dotted: after the first seed stopped)")
    return fig


def _pooled_text(variants: pd.DataFrame, task: str, method: str, runs: int) -> str:
    """What a pooled line averages: its seeds, or a search's bests times their seeds ('2 bests x 5
    seeds', not '10 seeds': the bests share the seeds)."""
    seeds = variants[(variants["task"] == task) & (variants["method"] == method)].groupby("group")["n"].max()
    if len(seeds) <= 1:
        return counted(runs, "seed")
    return f"{len(seeds)} bests x {counted(count_text(seeds), 'seed')}"


def plot_ga_progress(progress: pd.DataFrame, scale_note: str, schemes: Mapping[str, str] = NO_SCHEMES) -> Figure:
    """Beyond the paper: best-so-far and population-mean fitness per generation, one panel per
    GA experiment and task (named by its scheme: ``schemes``), one colour and marker per GA run.

    GA runs often share a best-so-far (every fitness 0, or the same epochs): each run's points sit
    slightly beside the generation, as in ``plot_ga_study``, so that equal lines stay apart, and
    the legend sits below its panel rather than on the lines.
    """
    title = "Search progress"  # GA and random-search runs alike
    if progress.empty:
        return _empty(title, scale_note)
    panels = sorted(progress.groupby(["experiment", "task"]).groups)
    runs_per_panel = int(progress.groupby(["experiment", "task"])["ga_seed"].nunique().max())
    fig, flat = _task_panels(panels, legend_rows=runs_per_panel)
    for ax, (experiment, task) in zip(flat, panels, strict=True):
        frame = progress[(progress["experiment"] == experiment) & (progress["task"] == task)]
        seeds = sorted(frame["ga_seed"].unique())
        bests, means = [], []
        for i, ga_seed in enumerate(seeds):
            run = frame[frame["ga_seed"] == ga_seed].sort_values("generation")
            x = run["generation"] + _beside(i, len(seeds), _GA_RUN_OFFSET)
            style = {"color": f"C{i % 10}", "marker": _GA_RUN_MARKERS[i % len(_GA_RUN_MARKERS)], "markersize": 4}
            bests += ax.plot(x, run["best_so_far"], label=f"run {ga_seed}: best so far", **style)
            means += ax.plot(x, run["population_mean_fitness"], linestyle=":",
                             label=f"run {ga_seed}: population mean", **style)
        ax.set_title(f"{task}: {method_label(experiment, schemes)}", fontsize=10)
        ax.set_xlabel("generation")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        if frame["generation"].nunique() == 1:  # random search: one generation, not a fraction-ticked axis
            only = int(frame["generation"].iloc[0])
            ax.set_xlim(only - 0.5, only + 0.5)
            ax.set_xticks([only])
        # Per ga.fitness: 1 / epochs (the paper), 1 / env steps or 1 / mean epochs to the threshold.
        ax.set_ylabel("fitness (1 / time to threshold)")
        # A fixed number of ticks: with 'auto', a panel squeezed by the legend below it got other
        # (wider) tick labels after the layout was made, and the y label fell off the figure.
        ax.yaxis.set_major_locator(MaxNLocator(nbins=6))
        ax.grid(alpha=0.3)
        # Columns fill first: the best-so-far lines in the left one, the population means in the right.
        ax.legend(handles=bests + means, fontsize=7, ncols=2, loc="upper center", bbox_to_anchor=(0.5, -0.2))
    runs = count_text(progress.groupby(["experiment", "task"])["ga_seed"].nunique())
    # No count of training seeds here: it differs between arms (the scale note names the study).
    _title(fig, f"{title}: fitness per generation, {counted(runs, 'search run')} per panel "
           "(each run's points set slightly apart)", scale_note)
    return fig


def _beside(i: int, n: int, step: float) -> float:
    """Offset of the i-th of n points drawn side by side, ``step`` apart and centred on 0."""
    return step * (i - (n - 1) / 2)


_GA_RUN_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
_GA_RUN_OFFSET = 0.06
"""Generations between neighbouring GA runs' points in ``plot_ga_progress``."""


_ARM_LINESTYLES = ("-", (0, (5, 3)), (0, (1, 2)), "-.")


def plot_ga_study(spent: pd.DataFrame, held_out: pd.DataFrame, scale_note: str) -> Figure:
    """A study of search arms (docs/ga.md), one figure: (a) env steps each search run of each arm
    spent, (b) each arm's bests on the held-out seeds (pooled over its runs) beside the original.

    ``spent``: ``tables.ga_study_spent``. ``held_out``: curve summaries at the method level, with an
    ``arm`` column (the original parameters' line taken from the first arm that has it).
    """
    fig, axes = _grid(1, 2)
    ax_spent, ax_held = axes[0]
    arms = list(dict.fromkeys(spent["arm"]))
    for i, arm in enumerate(arms):
        runs = spent[spent["arm"] == arm]
        # Side by side rather than on top of each other: GA runs that spent the same show as many dots.
        offsets = [_beside(j, len(runs), 0.08) for j in range(len(runs))]
        ax_spent.scatter([i + o for o in offsets], runs["env_steps_trained"], color=f"C{i % 10}", zorder=3)
        ax_spent.hlines(runs["env_steps_trained"].mean(), i - 0.3, i + 0.3, color=f"C{i % 10}")
    ax_spent.set_xticks(range(len(arms)), arms)
    ax_spent.set_ylim(bottom=0)
    ax_spent.set_ylabel("env steps spent per search run (dot), mean (bar)")
    ax_spent.set_title("(a) compute spent by each search run", fontsize=10)
    ax_spent.grid(alpha=0.3, axis="y")

    original = held_out[held_out["group"] == ORIGINAL]
    if not original.empty:
        first = original[original["arm"] == original["arm"].iloc[0]]
        _curve(ax_held, first, "epochs", METHOD_LABELS[ORIGINAL], **_ORIGINAL_STYLE)
    for i, arm in enumerate(arms):
        experiment = spent.loc[spent["arm"] == arm, "experiment"].iloc[0]
        line = held_out[(held_out["arm"] == arm) & (held_out["group"] == experiment)]
        # A line style per arm too: arms whose GA runs found the same bests draw the same curve.
        _curve(ax_held, line, "epochs", f"{arm}: the best of each run", color=f"C{i % 10}",
               linestyle=_ARM_LINESTYLES[i % len(_ARM_LINESTYLES)])
    _style_axes(ax_held, "epochs", "(b) the bests on the held-out seeds", _threshold(held_out))
    ax_held.legend(fontsize=7, loc="upper left")
    trainings = held_out.groupby(["arm", "group"])["n"].max()
    _title(fig, f"Search arms: compute spent per arm; held-out test success vs epoch, mean over "
           f"{counted(count_text(trainings), 'training')} per line, {_band_text(trainings, held_out['confidence'])}",
           scale_note)
    return fig


def plot_reached_share(runs: pd.DataFrame, scale_note: str, schemes: Mapping[str, str] = NO_SCHEMES) -> Figure:
    """The share of each compare variant's seeds that had reached the threshold by each epoch,
    one panel per task: a survival view in which a run that never reached it within its cap
    counts as not reached (a mean over the runs that reached it would leave it out). Searches are
    named by their scheme (``schemes``: experiment -> scheme)."""
    title = "Share of seeds that reached the threshold by each epoch"
    tasks = sorted(runs["task"].unique())
    if not tasks:
        return _empty(title, scale_note)
    fig, panels = _task_panels(tasks, legend_rows=int(runs.groupby("task")["variant"].nunique().max()))
    for ax, task in zip(panels, tasks, strict=True):
        frame = runs[runs["task"] == task]
        cap = int(frame["max_epochs"].max())
        variants = sorted(frame["variant"].unique(), key=lambda v: (v != ORIGINAL, v))
        for i, variant in enumerate(variants):
            these = frame[frame["variant"] == variant]
            label = variant_label(these["method"].iloc[0], these["ga_seed"].iloc[0], schemes)
            share = reached_share(these["epochs_to_threshold"].to_numpy(dtype=float, na_value=float("nan")), cap)
            style = _ORIGINAL_STYLE if variant == ORIGINAL else {"color": f"C{i % 10}"}
            ax.step(range(1, cap + 1), share, where="post", linewidth=1.6,
                    label=f"{label} ({counted(len(these), 'seed')})", **style)
        ax.set_title(task, fontsize=10)
        ax.set_xlabel("epoch")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylabel("share of seeds reached")
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
        # Below the panel: steps run along the bottom, the top and up the middle, so no corner is free.
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2))
    _title(fig, title, scale_note)
    return fig
