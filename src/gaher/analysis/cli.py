"""``gaher analysis ...``: the steps the aggregate, plot and paper rules call, one process each.

Aggregation commands read raw logs and write tidy CSVs; table, numbers and plot commands read
only those CSVs. Every output is written atomically; ``--out`` may be given several times (the
format follows the suffix: .csv/.md/.tex for tables, .pdf/.png for figures).
Exit codes: 0 success, 2 a usage error or an unreadable or inconsistent input (message on stderr).
"""

from __future__ import annotations

import argparse
import functools
import sys
from collections.abc import Callable
from pathlib import Path

import pandas as pd

from gaher import layout
from gaher.analysis import logs, tables
from gaher.analysis.logs import COMPARE, FAMILIES, LogError
from gaher.analysis.statistics import curve_intervals
from gaher.atomic import write_text_atomic

CURVE_KEYS = ["task", "level", "group", "method", "ga_seed", "polyak", "stop_at"]
"""The groups of a curve summary: one line of a figure each."""


def _aggregate_runs(args: argparse.Namespace) -> int:
    runs, curves = logs.load_runs(args.runs, args.family)
    tables.write_csv(runs, args.runs_out)
    tables.write_csv(curves, args.curves_out)
    return 0


def _aggregate_ga(args: argparse.Namespace) -> int:
    progress, best = logs.load_ga(args.assessed, args.best)
    tables.write_csv(progress, args.progress_out)
    tables.write_csv(best, args.best_out)
    return 0


def summarise_curves(curves: pd.DataFrame, family: str, seed: int, n_resamples: int,
                     confidence: float) -> pd.DataFrame:
    """Mean curves with intervals per variant (level 'variant'); for compare runs also per method,
    pooled over its GA runs (level 'method', as in the paper's Figures 2b, 3b and 4)."""
    curves = curves.astype({"ga_seed": "Int64", "polyak": float})
    levels = [curves.assign(level="variant", group=curves["variant"])]
    if family == COMPARE:
        # Typed like the variant level, so that the all-NA columns do not decide the concat's dtypes.
        levels.append(curves.assign(level="method", group=curves["method"],
                                    ga_seed=pd.array([pd.NA] * len(curves), dtype="Int64"), polyak=float("nan")))
    frame = pd.concat(levels, ignore_index=True)
    return curve_intervals(frame, CURVE_KEYS, seed, n_resamples, confidence)


def _summarise(args: argparse.Namespace) -> int:
    summary = summarise_curves(tables.read_table(args.curves), args.family, args.seed, args.resamples,
                               args.confidence)
    tables.write_csv(summary, args.out)
    return 0


def _scheme(spec: str) -> tuple[str, str]:
    """``--scheme EXPERIMENT=SCHEME`` -> (experiment, scheme): the search that ran an experiment,
    which its labels name (gaher.analysis.tables.search_name)."""
    experiment, sep, scheme = spec.partition("=")
    if not sep or experiment not in layout.GA_CONFIG_BLOCKS or scheme not in tables.SEARCH_NAMES:
        raise argparse.ArgumentTypeError(
            f"{spec!r}: expected EXPERIMENT=SCHEME, EXPERIMENT one of {', '.join(layout.GA_CONFIG_BLOCKS)} "
            f"and SCHEME one of {', '.join(tables.SEARCH_NAMES)}")
    return experiment, scheme


def _scheme_arg(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scheme", dest="schemes", type=_scheme, action="append", default=[],
                        metavar="EXPERIMENT=SCHEME", help="the GA scheme that ran a search experiment, e.g. all=tpe, "
                        "so that its labels name its search (TPE); once per experiment, default the GA "
                        "(random search for random)")


def _write_table(long: pd.DataFrame, display: Callable[..., pd.DataFrame], outs: list[Path],
                 raw_columns: tuple[str, ...] = ()) -> None:
    writers = {
        ".csv": lambda path: tables.write_csv(long, path),
        ".md": lambda path: write_text_atomic(path, tables.render_markdown(display(long))),
        ".tex": lambda path: write_text_atomic(path, tables.render_latex(display(long, tex=True), raw_columns)),
    }
    for path in outs:
        if path.suffix not in writers:
            raise LogError(f"--out {path}: a table is written as .csv, .md or .tex")
        writers[path.suffix](path)


def _table_params(args: argparse.Namespace) -> int:
    long = tables.params_table(tables.read_table(args.best), tables.read_table(args.runs))
    _write_table(long, functools.partial(tables.params_display, schemes=dict(args.schemes)), args.out,
                 raw_columns=("Parameter",))
    return 0


def _table_epochs(args: argparse.Namespace) -> int:
    schemes = dict(args.schemes)
    long = tables.epochs_table(tables.read_table(args.runs), args.seed, args.resamples, args.confidence, schemes)

    def display(frame: pd.DataFrame, tex: bool = False) -> pd.DataFrame:
        return tables.epochs_display(frame, schemes)

    _write_table(long, display, args.out)
    return 0


def _table_paired(args: argparse.Namespace) -> int:
    long = tables.paired_table(tables.read_table(args.runs), confidence=args.confidence)

    def display(frame: pd.DataFrame, tex: bool = False) -> pd.DataFrame:
        return tables.paired_display(frame, dict(args.schemes))

    _write_table(long, display, args.out)
    return 0


def _table_search(args: argparse.Namespace) -> int:
    long = tables.search_table(tables.read_table(args.progress), tables.read_table(args.best),
                               tables.read_table(args.runs), confidence=args.confidence)

    def display(frame: pd.DataFrame, tex: bool = False) -> pd.DataFrame:
        return tables.search_display(frame, dict(args.schemes))

    _write_table(long, display, args.out)
    return 0


def _plot_reached(args: argparse.Namespace) -> int:
    from gaher.analysis import plots  # matplotlib only for the plot commands

    _check_figure_paths(args.out)
    plots.save_figure(plots.plot_reached_share(tables.read_table(args.runs), args.scale_note, dict(args.schemes)),
                      args.out)
    return 0


def _study_arms(specs: list[str]) -> list[tuple[str, str, Path]]:
    """``--arm LABEL=RESULTS_DIR:EXPERIMENT`` -> (label, experiment, the arm's tables directory)."""
    arms = []
    for spec in specs:
        label, sep, rest = spec.partition("=")
        directory, sep2, experiment = rest.rpartition(":")
        if not (sep and sep2 and label and directory and experiment):
            raise LogError(f"--arm {spec!r}: expected LABEL=RESULTS_DIR:EXPERIMENT")
        arms.append((label, experiment, Path(directory) / layout.TABLES))
    return arms


def _table_ga_study(args: argparse.Namespace) -> int:
    arms = [(label, experiment, *(tables.read_table(tables_dir / name) for name in layout.STUDY_TABLE_INPUTS))
            for label, experiment, tables_dir in _study_arms(args.arm)]

    def display(frame: pd.DataFrame, tex: bool = False) -> pd.DataFrame:
        return tables.ga_study_display(frame)

    _write_table(tables.ga_study_table(arms), display, args.out)
    return 0


def _table_study_tests(args: argparse.Namespace) -> int:
    arms = [(label, experiment, tables.read_table(tables_dir / layout.STUDY_TESTS_INPUTS[0]))
            for label, experiment, tables_dir in _study_arms(args.arm)]
    labels = [label for label, _, _ in arms]
    if args.reference not in labels:
        raise LogError(f"--reference {args.reference!r}: not an arm; choose one of: {', '.join(labels)}")

    def display(frame: pd.DataFrame, tex: bool = False) -> pd.DataFrame:
        return tables.study_tests_display(frame)

    try:
        table = tables.study_tests(arms, args.reference)
    except ValueError as err:
        raise LogError(str(err)) from None
    _write_table(table, display, args.out)
    return 0


def _check_figure_paths(paths: list[Path]) -> None:
    for path in paths:
        if path.suffix not in (".pdf", ".png"):
            raise LogError(f"{path}: a figure is written as .pdf or .png")


def _plot_ga_study(args: argparse.Namespace) -> int:
    from gaher.analysis import plots

    _check_figure_paths(args.out)
    arms = _study_arms(args.arm)
    progress_table, summary_table = layout.STUDY_FIGURE_INPUTS
    spent = tables.ga_study_spent([(label, experiment, tables.read_table(tables_dir / progress_table))
                                   for label, experiment, tables_dir in arms])
    summaries = [(label, tables.read_table(tables_dir / summary_table)) for label, _, tables_dir in arms]
    held_out = pd.concat([summary[summary["level"] == "method"].assign(arm=label) for label, summary in summaries],
                         ignore_index=True)
    plots.save_figure(plots.plot_ga_study(spent, held_out, args.scale_note), args.out)
    return 0


def _numbers(args: argparse.Namespace) -> int:
    from gaher.analysis.numbers import numbers_tex, report_numbers

    numbers = report_numbers(
        tables.read_table(args.tau_runs), tables.read_table(args.compare_runs), tables.read_table(args.ga_best),
        tables.read_table(args.ga_progress), tables.read_table(args.epochs), args.scale_note, args.resamples,
        args.confidence, dict(args.schemes))
    try:
        text = numbers_tex(numbers, args.parts)
    except ValueError as err:
        raise LogError(f"--parts: {err}") from None
    write_text_atomic(args.out, text)
    return 0


def _plot(args: argparse.Namespace) -> int:
    from gaher.analysis import plots

    _check_figure_paths([*args.out, *getattr(args, "env_steps_out", [])])
    table = tables.read_table(args.table)
    if args.command == "plot-ga-progress":
        plots.save_figure(plots.plot_ga_progress(table, args.scale_note, dict(args.schemes)), args.out)
        return 0
    draw = {"plot-tau-sweep": plots.plot_tau_sweep, "plot-polyak-gamma": plots.plot_polyak_gamma,
            "plot-all-params": plots.plot_all_params, "plot-param-sets": plots.plot_param_sets}[args.command]
    extra = {} if args.command == "plot-tau-sweep" else {"schemes": dict(args.schemes)}
    if args.command == "plot-polyak-gamma":
        extra["controls"] = args.controls
    for axis, outs in (("epochs", args.out), ("env_steps", args.env_steps_out)):
        if outs:
            plots.save_figure(draw(table, axis, args.scale_note, **extra), outs)
    return 0


def _bootstrap_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--resamples", type=int, default=2000, help="bootstrap resamples")
    parser.add_argument("--seed", type=int, default=0, help="seed of the bootstrap Generators")
    parser.add_argument("--confidence", type=float, default=0.95, help="interval coverage")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="gaher analysis", description="Tables and figures from raw logs "
                                     "(docs/analysis.md).")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("aggregate-runs", help="run directories -> per-run table and per-epoch curves")
    p.add_argument("--family", required=True, choices=FAMILIES)
    p.add_argument("--runs", nargs="*", default=[], help="run directories or their run.json")
    p.add_argument("--runs-out", required=True, type=Path, help="runs CSV to write")
    p.add_argument("--curves-out", required=True, type=Path, help="curves CSV to write")
    p.set_defaults(func=_aggregate_runs)

    p = sub.add_parser("aggregate-ga", help="GA population files -> per-generation progress and best table")
    p.add_argument("--assessed", nargs="*", default=[], help="every genNNN.assessed.json of the GA runs")
    p.add_argument("--best", nargs="*", default=[], help="the best.json of each GA run")
    p.add_argument("--progress-out", required=True, type=Path)
    p.add_argument("--best-out", required=True, type=Path)
    p.set_defaults(func=_aggregate_ga)

    p = sub.add_parser("summarise-curves", help="curves CSV -> mean and bootstrap interval per line and epoch")
    p.add_argument("--curves", required=True, type=Path)
    p.add_argument("--family", required=True, choices=FAMILIES)
    _bootstrap_args(p)
    p.add_argument("--out", required=True, type=Path)
    p.set_defaults(func=_summarise)

    p = sub.add_parser("table-params", help="Table 1: original vs GA-found parameters, beside the paper's")
    p.add_argument("--best", required=True, type=Path, help="GA best CSV (aggregate-ga)")
    p.add_argument("--runs", required=True, type=Path, help="compare runs CSV (aggregate-runs)")
    _scheme_arg(p)
    p.add_argument("--out", required=True, type=Path, action="append", help=".csv, .md or .tex")
    p.set_defaults(func=_table_params)

    p = sub.add_parser("table-epochs", help="epochs and env steps to the threshold, beside the follow-up's")
    p.add_argument("--runs", required=True, type=Path, help="compare runs CSV (aggregate-runs)")
    _bootstrap_args(p)
    _scheme_arg(p)
    p.add_argument("--out", required=True, type=Path, action="append", help=".csv, .md or .tex")
    p.set_defaults(func=_table_epochs)

    p = sub.add_parser("table-paired", help="each compare variant against the original parameters on the seeds "
                       "both trained: medians with distribution-free intervals, an exact paired test")
    p.add_argument("--runs", required=True, type=Path, help="compare runs CSV (aggregate-runs)")
    p.add_argument("--confidence", type=float, default=0.95, help="coverage asked of the medians' intervals")
    _scheme_arg(p)
    p.add_argument("--out", required=True, type=Path, action="append", help=".csv, .md or .tex")
    p.set_defaults(func=_table_paired)

    p = sub.add_parser("table-search", help="each search run's spend and best, held out, beside the named "
                       "parameter sets")
    p.add_argument("--progress", required=True, type=Path, help="ga_progress.csv (aggregate-ga)")
    p.add_argument("--best", required=True, type=Path, help="ga_best.csv (aggregate-ga)")
    p.add_argument("--runs", required=True, type=Path, help="compare runs CSV (aggregate-runs)")
    p.add_argument("--confidence", type=float, default=0.95, help="coverage of the median's interval")
    _scheme_arg(p)
    p.add_argument("--out", required=True, type=Path, action="append", help=".csv, .md or .tex")
    p.set_defaults(func=_table_search)

    p = sub.add_parser("plot-reached", help="share of each compare variant's seeds that reached the threshold "
                       "by each epoch, a panel per task")
    p.add_argument("--runs", required=True, type=Path, help="compare runs CSV (aggregate-runs)")
    p.add_argument("--scale-note", required=True)
    _scheme_arg(p)
    p.add_argument("--out", required=True, type=Path, action="append", help=".pdf or .png")
    p.set_defaults(func=_plot_reached)

    p = sub.add_parser("table-ga-study", help="a GA study's arms side by side: compute spent, best found, held out")
    p.add_argument("--arm", required=True, action="append",
                   help="LABEL=RESULTS_DIR:EXPERIMENT, e.g. race=results/ga_study/race:all (once per arm)")
    p.add_argument("--out", required=True, type=Path, action="append", help=".csv, .md or .tex")
    p.set_defaults(func=_table_ga_study)

    p = sub.add_parser("table-study-tests", help="each arm of a study against its reference arm (exact permutation "
                       "test over GA runs) and the original parameters (exact sign-flip test over held-out seeds)")
    p.add_argument("--arm", required=True, action="append", help="as table-ga-study's")
    p.add_argument("--reference", required=True, help="the LABEL of the arm the others are tested against")
    p.add_argument("--out", required=True, type=Path, action="append", help=".csv, .md or .tex")
    p.set_defaults(func=_table_study_tests)

    p = sub.add_parser("plot-ga-study", help="a GA study's arms: env steps spent per GA run, the bests held out")
    p.add_argument("--arm", required=True, action="append", help="as table-ga-study's")
    p.add_argument("--scale-note", required=True, help="the arms' scale_note, shown in the title")
    p.add_argument("--out", required=True, type=Path, action="append", help=".pdf or .png")
    p.set_defaults(func=_plot_ga_study)

    p = sub.add_parser("numbers", help="the report's numbers as LaTeX macros")
    for name in ("tau-runs", "compare-runs", "ga-best", "ga-progress", "epochs"):
        p.add_argument(f"--{name}", required=True, type=Path)
    p.add_argument("--scale-note", required=True)
    p.add_argument("--resamples", type=int, required=True, help="as given to the table and summary steps")
    p.add_argument("--confidence", type=float, required=True, help="as given to the table and summary steps")
    p.add_argument("--parts", nargs="*", default=[], metavar="PART",
                   help="the report parts the config has, whose sections the report shows "
                        "(gaher.analysis.numbers.REPORT_PARTS)")
    _scheme_arg(p)
    p.add_argument("--out", required=True, type=Path, help="numbers.tex to write")
    p.set_defaults(func=_numbers)

    for name, table, text in (("plot-tau-sweep", "summary", "Figure 1: success per polyak value"),
                              ("plot-polyak-gamma", "summary", "Figures 2-3: GA over polyak and gamma"),
                              ("plot-all-params", "summary", "Figure 4: GA over all six parameters"),
                              ("plot-param-sets", "summary", "every compare method per task: named sets and GA"),
                              ("plot-ga-progress", "progress", "fitness per generation of each GA run")):
        p = sub.add_parser(name, help=text)
        p.add_argument(f"--{table}", dest="table", required=True, type=Path, help=f"{table} CSV")
        p.add_argument("--scale-note", required=True, help="the config's scale_note, shown in the title")
        p.add_argument("--out", type=Path, action="append", default=[], help=".pdf or .png"
                       + (" against epochs, as in the paper" if table == "summary" else ""))
        if table == "summary":
            p.add_argument("--env-steps-out", type=Path, action="append", default=[],
                           help=".pdf or .png of the same figure against env steps (comparable across worker counts)")
        if name == "plot-polyak-gamma":
            p.add_argument("--control", dest="controls", action="append", default=[],
                           help="a compare method searched over polyak and gamma beside the GA (random): its rows too")
        if name != "plot-tau-sweep":  # the sweep's lines are polyak values, no search
            _scheme_arg(p)
        p.set_defaults(func=_plot)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one analysis step; return the exit code (see the module docstring)."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (LogError, ValueError, KeyError) as err:
        print(f"gaher analysis {args.command}: error: {err}", file=sys.stderr)
        return 2
