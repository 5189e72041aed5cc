"""The ``gaher`` command: ``gaher train``, ``gaher ga ...``, ``gaher analysis ...``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from gaher.checkpoint import CHECKPOINT_NAME, CheckpointError
from gaher.config import SEARCHED_PARAMS, ConfigError, TrainConfig
from gaher.records import RUN_JSON, WEIGHTS_NPZ


def _train_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="gaher train", description="One DDPG+HER training run (baselines HER defaults).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    parser.add_argument("--out", type=Path, required=True, help="run directory (progress.csv, run.json); the "
                        "files of an earlier run there are removed first, and a second run into it is refused")
    parser.add_argument(
        "--checkpoint", type=Path, default=None,
        help=f"checkpoint file (default: OUT/{CHECKPOINT_NAME}), written atomically after every "
        "--checkpoint-every epochs but the last and removed when the run ends ok or diverged (kept after an "
        "error); when it exists, the run resumes from it, "
        "or is refused if it was written under other options or library versions (docs/workflow.md)",
    )
    parser.add_argument("--checkpoint-every", type=int, default=1,
                        help="epochs between checkpoints; 0: write none (and resume from none)")
    parser.add_argument("--save-weights", action="store_true",
                        help=f"also write the final networks and normaliser statistics to OUT/{WEIGHTS_NPZ}")
    parser.add_argument("--no-stop", action="store_true", help="train all epochs even after the threshold")
    parser.add_argument(
        "--params-from", type=Path, default=None,
        help="JSON file whose 'params' mapping (or top level) sets searched parameters, e.g. a GA best.json; "
        "explicit flags on the command line take precedence",
    )
    for option in dataclasses.fields(TrainConfig):
        if option.name == "stop":  # --no-stop above
            continue
        flag, text = "--" + option.name.replace("_", "-"), option.metadata["help"]
        if option.name == "hidden":
            parser.add_argument(flag, type=int, nargs="+", default=list(option.default), help=text)
        elif option.default is None:  # n_cycles, test_every_cycles: integers, off by default
            parser.add_argument(flag, type=int, default=None, help=text)
        else:
            parser.add_argument(flag, type=type(option.default), default=option.default, help=text)
    return parser


def _params_from(path: Path) -> dict[str, float]:
    try:
        record = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ConfigError(f"--params-from {path}: cannot read JSON ({err})") from None
    params = record.get("params", record) if isinstance(record, dict) else None
    if not isinstance(params, dict):
        raise ConfigError(f"--params-from {path}: expected a JSON object with a 'params' mapping")
    unknown = sorted(set(params) - set(SEARCHED_PARAMS))
    if unknown:
        raise ConfigError(f"--params-from {path}: unknown parameter(s) {', '.join(unknown)}")
    return params


_RUN_OPTIONS = ("out", "no_stop", "params_from", "checkpoint", "checkpoint_every", "save_weights")
"""`gaher train` options that are not TrainConfig fields: where and how the run is written."""


def parse_train_args(argv: list[str]) -> tuple[TrainConfig, argparse.Namespace]:
    """The training config and the run options (out, checkpoint, ...) of a `gaher train` command line;
    ConfigError names a bad option (and the --params-from file where the value came from it)."""
    parser = _train_parser()
    args = parser.parse_args(argv)
    values = {k: v for k, v in vars(args).items() if k not in _RUN_OPTIONS}
    values["stop"] = not args.no_stop
    from_file: set[str] = set()
    if args.params_from is not None:
        given = {arg.split("=", 1)[0] for arg in argv if arg.startswith("--")}
        explicit = {a.dest for a in parser._actions if given.intersection(a.option_strings)}
        for name, value in _params_from(args.params_from).items():
            if name not in explicit:
                values[name] = value
                from_file.add(name)
    if args.checkpoint_every < 0:
        raise ConfigError(f"--checkpoint-every = {args.checkpoint_every} must be >= 0 (0: no checkpoint)")
    try:
        cfg = TrainConfig.from_dict(values)
    except ConfigError as err:
        field = str(err).split(" ", 1)[0]
        if field in from_file:
            raise ConfigError(f"--params-from {args.params_from}: {err}") from None
        raise
    if args.checkpoint_every and args.checkpoint is None:
        args.checkpoint = args.out / CHECKPOINT_NAME
    return cfg, args


def train_main(argv: list[str]) -> int:
    try:
        cfg, args = parse_train_args(argv)
    except ConfigError as err:
        print(f"gaher train: error: {err}", file=sys.stderr)
        return 2
    from gaher.trainer import OutputError, train

    def log(message: str) -> None:
        print(message, file=sys.stderr, flush=True)

    out = args.out
    try:
        record = train(cfg, out, log=log, checkpoint=args.checkpoint if args.checkpoint_every else None,
                       checkpoint_every=max(args.checkpoint_every, 1), save_weights=args.save_weights)
    except OutputError as err:
        print(f"gaher train: error: --out: {err}", file=sys.stderr)
        return 2
    except CheckpointError as err:
        print(f"gaher train: error: --checkpoint: {err}", file=sys.stderr)
        return 2
    except Exception as err:
        details = f" (details in {out / RUN_JSON})" if (out / RUN_JSON).exists() else ""
        print(f"gaher train: error: {err}{details}", file=sys.stderr)
        return 1
    log(f"status {record.status}  epochs_to_threshold {record.epochs_to_threshold}  -> {out}")
    return 0


def config_main(argv: list[str]) -> int:
    """``gaher config FILE...``: the workflow config files merged over config/config.yaml, checked."""
    from gaher.workflow_config import ConfigFileError, check_workflow, merged

    parser = argparse.ArgumentParser(prog="gaher config", description="Check workflow config files the way "
                                     "`snakemake --configfile FILE...` reads them; one line per problem.")
    parser.add_argument("files", nargs="+", type=Path, help="config files, merged in order")
    parser.add_argument("--base", type=Path, default=Path("config/config.yaml"),
                        help="the Snakefile's configfile, merged first")
    parser.add_argument("--schema", type=Path, default=Path("workflow/schemas/config.schema.yaml"))
    parser.add_argument("--show", action="store_true",
                        help="print the merged config, every default filled, as the workflow sees it (YAML)")
    args = parser.parse_args(argv)
    try:
        config = merged([args.base, *args.files])
        plan = check_workflow(config, args.schema)
    except ConfigFileError as err:
        print(f"gaher config: error: {err}", file=sys.stderr)
        return 2
    if args.show:
        import yaml

        print(yaml.safe_dump(config, sort_keys=False, default_flow_style=None, width=100), end="")
    runs = sum(map(len, plan.ga_runs.values()))
    print(f"gaher config: {', '.join(map(str, args.files))}: valid ({runs} GA run{'s' * (runs != 1)})",
          file=sys.stderr)
    return 0


def status_main(argv: list[str]) -> int:
    """``gaher status [RESULTS_DIR] [--watch SECONDS] [--trainings]``: a study's progress from its files."""
    import time

    from gaher.status import report, trainings_table

    parser = argparse.ArgumentParser(prog="gaher status", description="How far a study has got: GA generations, "
                                     "trainings done / running / left, best so far, time left (gaher.status).")
    parser.add_argument("results_dir", nargs="?", type=Path, default=Path("results/local"))
    parser.add_argument("--watch", type=float, default=None, metavar="SECONDS", help="print again every SECONDS")
    parser.add_argument("--trainings", action="store_true",
                        help="then a Markdown table of every GA training: parameters, state, epochs, test success")
    args = parser.parse_args(argv)
    while True:
        print(report(args.results_dir), flush=True)
        if args.trainings:
            print(f"\n{trainings_table(args.results_dir)}", flush=True)
        if args.watch is None:
            return 0
        time.sleep(args.watch)
        print()


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    commands = {"train": "one training run", "ga": "genetic algorithm steps", "analysis": "tables and figures",
                "config": "check workflow config files", "status": "how far a study has got"}
    if not argv or argv[0] not in commands:
        usage = "\n".join(f"  gaher {name:<9} {text}" for name, text in commands.items())
        print(f"usage: gaher COMMAND ...\n{usage}", file=sys.stderr)
        return 0 if argv[:1] in (["-h"], ["--help"]) else 2
    command, rest = argv[0], argv[1:]
    try:
        return _dispatch(command, rest)
    except KeyboardInterrupt:
        # Ctrl-C: one line, not a traceback per process (a training keeps its checkpoint).
        print(f"gaher {command}: interrupted", file=sys.stderr)
        return 130


def _dispatch(command: str, rest: list[str]) -> int:
    if command == "train":
        return train_main(rest)
    if command == "config":
        return config_main(rest)
    if command == "status":
        return status_main(rest)
    if command == "ga":
        from gaher.ga.cli import main as ga_main

        return ga_main(rest)
    from gaher.analysis.cli import main as analysis_main

    return analysis_main(rest)


if __name__ == "__main__":
    sys.exit(main())
