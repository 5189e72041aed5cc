"""``gaher ga ...``: the GA steps the Snakemake workflow calls, one process per step.

Exit codes: 0 success; 1 a training exited non-zero (evaluate); 2 a usage, config or input error
(a failed, missing or mismatched run, a wrong file), with a message on stderr; 128 + N a training
stopped by signal N; 130 Ctrl-C.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import signal
import subprocess
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gaher.atomic import dumps_json, write_json_atomic
from gaher.config import train_argv
from gaher.ga.config import GAConfigError, load_ga_config, seeds_per_candidate, train_seeds, training_settings
from gaher.ga.fitness import (
    best_so_far,
    cached_stub,
    check_cached_stub,
    raced_stub,
    read_run_json,
    run_outcome,
    seed_outcomes,
    seed_race,
)
from gaher.ga.population import GAError, assess, best_individual, breed, check_file, initial_population
from gaher.ga.synthetic import SYNTHETIC_FITNESS, run_synthetic
from gaher.records import RUN_JSON, RecordError, read_json_object


def _read_ga_file(path: str, kind: str) -> dict[str, Any]:
    try:
        data = read_json_object(path)
    except RecordError as err:
        raise GAError(str(err)) from None
    return check_file(data, kind, path)


def _init(args: argparse.Namespace) -> int:
    write_json_atomic(args.out, initial_population(load_ga_config(args.config)))
    return 0


def _evaluate(args: argparse.Namespace) -> int:
    population = _read_ga_file(args.population, "population")
    individuals = population["individuals"]
    if not 0 <= args.index < len(individuals):
        raise GAError(f"--index {args.index} is outside 0..{len(individuals) - 1} of {args.population}")
    ind = individuals[args.index]
    out = Path(args.out)
    config = population["config"]
    seed = _seed_of(args, config)
    if ind["evaluation"] == "cache":
        write_json_atomic(out / RUN_JSON, cached_stub(ind))
        print(f"{ind['id']}: cached from {ind['cached_from']}, no training")
        return 0
    if seed is not None and _race_off(args, population, ind, seed, out):
        return 0
    settings = training_settings(config, population, ind["params"], seed)
    # The training runs through the trainer's own entry point, so the GA never imports torch or MuJoCo.
    command = [sys.executable, "-m", "gaher", "train", *train_argv(settings), "--out", str(out)]
    if args.checkpoint is not None:
        command += ["--checkpoint", args.checkpoint]
    try:
        returncode = run_training(command)
    except KeyboardInterrupt:
        # Ctrl-C reaches the training too, which says so in one line; this step adds none.
        return 130
    if returncode < 0:
        name = signal.Signals(-returncode).name
        resume = "; a rerun resumes it from its checkpoint" if args.checkpoint is not None else ""
        print(f"gaher ga evaluate: training of {ind['id']} in {out} stopped by {name}{resume}", file=sys.stderr)
        return 128 - returncode
    if returncode != 0:
        print(f"gaher ga evaluate: training of {ind['id']} in {out} failed (gaher train exit code "
              f"{returncode})", file=sys.stderr)
        return 1
    return 0


FORWARDED_SIGNALS = (signal.SIGTERM, signal.SIGHUP)
PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _stop_with_the_step() -> Callable[[], None] | None:
    """Where Linux offers it, a function for the training's side of the fork that has the kernel send
    the training a SIGTERM when the step dies, even by a SIGKILL, which cannot be passed on."""
    if not sys.platform.startswith("linux"):
        return None
    prctl = ctypes.CDLL(None, use_errno=True).prctl
    step_pid = os.getpid()

    def in_training() -> None:
        prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        if os.getppid() != step_pid:  # the step died before the request was made
            os._exit(128 + signal.SIGTERM)

    return in_training


def run_training(command: list[str]) -> int:
    """Run the training process to its end and return its exit code (negative: the signal that
    stopped it). A SIGTERM or SIGHUP this step gets (Snakemake, a scheduler or a user stopping the
    job) is passed on, and on Linux the training stops when the step dies: otherwise it would go on
    alone, writing into a run directory that the rerun clears and trains in again."""
    child: subprocess.Popen[bytes] | None = None
    early: list[int] = []  # signals that came while the training was being started

    def forward(signum: int, _frame: object) -> None:
        if child is None:
            early.append(signum)
        else:
            child.send_signal(signum)

    # Python sets handlers from the main thread only; a step called from another thread forwards nothing.
    in_main = threading.current_thread() is threading.main_thread()
    previous = {sig: signal.signal(sig, forward) for sig in FORWARDED_SIGNALS} if in_main else {}
    try:
        # The preexec function calls prctl and getppid only, so it is safe in a forked child with threads.
        child = subprocess.Popen(command, preexec_fn=_stop_with_the_step())
        for signum in early:
            child.send_signal(signum)
        return child.wait()
    except KeyboardInterrupt:
        if child is None:
            raise
        # The terminal's Ctrl-C reached the training as well; a SIGINT sent to this step alone did not.
        try:
            child.wait(timeout=10)
        except subprocess.TimeoutExpired:
            child.terminate()
            child.wait()
        raise
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _seed_of(args: argparse.Namespace, config: dict[str, Any]) -> int | None:
    """The training seed of this evaluation: train_seeds[--seed-index], or None for a single-seed run."""
    k = seeds_per_candidate(config)
    if k is None:
        if args.seed_index is not None or args.previous:
            raise GAError("--seed-index and --previous apply to a GA run with train_seeds only")
        return None
    if args.seed_index is None or not 0 <= args.seed_index < k:
        raise GAError(f"--seed-index {args.seed_index} must be in 0..{k - 1}: this GA run trains each "
                      f"candidate on train_seeds {train_seeds(config)}")
    if len(args.previous) != args.seed_index:
        raise GAError(f"--previous names {len(args.previous)} run directories; seed index {args.seed_index} "
                      f"needs the {args.seed_index} of the seeds before it, in order")
    return train_seeds(config)[args.seed_index]


def _race_off(args: argparse.Namespace, population: dict[str, Any], ind: dict[str, Any], seed: int,
              out: Path) -> bool:
    """Write the raced stub, and say so, when the earlier seeds show the candidate cannot beat the best."""
    config = population["config"]
    k, best = len(train_seeds(config)), best_so_far(population["cache"])
    earlier = [read_run_json(run_dir, ind["id"]) for run_dir in args.previous]
    counted, stop = seed_race(earlier, k, config["train"]["epochs"], best)
    if not stop:
        return False
    stub = raced_stub(ind, seed, counted, k, best)
    write_json_atomic(out / RUN_JSON, stub)
    print(f"{ind['id']} seed {seed}: raced off (at most {stub['fitness_bound']:.4g} <= best {best:.4g}), no training")
    return True


def _assess(args: argparse.Namespace) -> int:
    population = _read_ga_file(args.population, "population")
    individuals = population["individuals"]
    config = population["config"]
    k = seeds_per_candidate(config) or 1
    if len(args.runs) != k * len(individuals):
        per = "one per individual" if k == 1 else f"{k} per individual (one per train_seed), individual by individual"
        raise GAError(f"{len(args.runs)} run directories given for the {len(individuals)} individuals "
                      f"of {args.population}; give {per}, in order")
    outcomes = []
    for i, ind in enumerate(individuals):
        run_dirs = args.runs[i * k:(i + 1) * k]
        if ind["evaluation"] != "train":
            for run_dir in run_dirs:
                check_cached_stub(run_dir, ind)
            outcomes.append(None)
        elif seeds_per_candidate(config) is None:
            expected = training_settings(config, population, ind["params"])
            outcomes.append(run_outcome(run_dirs[0], ind, config, expected))
        else:
            settings = [training_settings(config, population, ind["params"], s) for s in train_seeds(config)]
            outcomes.append(seed_outcomes(run_dirs, ind, population, settings))
    write_json_atomic(args.out, assess(population, outcomes))
    return 0


def _breed(args: argparse.Namespace) -> int:
    write_json_atomic(args.out, breed(_read_ga_file(args.assessed, "assessed")))
    return 0


def _best(args: argparse.Namespace) -> int:
    best = best_individual([_read_ga_file(path, "assessed") for path in args.assessed])
    if args.out:
        write_json_atomic(args.out, best)
    sys.stdout.write(dumps_json(best))
    return 0


def _run(args: argparse.Namespace) -> int:
    _, best = run_synthetic(load_ga_config(args.config), args.fitness, args.out)
    sys.stdout.write(dumps_json(best))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="gaher ga", description="Genetic algorithm steps (docs/ga.md).")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("init", help="validate a GA config and write generation 0 (random)")
    p.add_argument("--config", required=True, help="GA config, .json or .yaml")
    p.add_argument("--out", required=True, help="gen000.json to write")
    p.set_defaults(func=_init)

    p = sub.add_parser("evaluate", help="train one individual (or write its cache stub)")
    p.add_argument("--population", required=True, help="genNNN.json")
    p.add_argument("--index", required=True, type=int, help="individual index, from 0")
    p.add_argument("--out", required=True, help="run directory to write")
    p.add_argument("--checkpoint", help="the training's checkpoint file (gaher train --checkpoint; default: in --out)")
    p.add_argument("--seed-index", type=int, help="with train_seeds: which of them, from 0")
    p.add_argument("--previous", nargs="*", default=[],
                   help="with train_seeds: the run directories of this individual's earlier seeds, in order")
    p.set_defaults(func=_evaluate)

    p = sub.add_parser("assess", help="read the runs of a generation and fill in fitness")
    p.add_argument("--population", required=True, help="genNNN.json")
    p.add_argument("--runs", required=True, nargs="+",
                   help="one run directory per individual, in order (with train_seeds, one per seed of each)")
    p.add_argument("--out", required=True, help="genNNN.assessed.json to write")
    p.set_defaults(func=_assess)

    p = sub.add_parser("breed", help="breed the next generation from an assessed one")
    p.add_argument("--assessed", required=True, help="genNNN.assessed.json")
    p.add_argument("--out", required=True, help="gen(NNN+1).json to write")
    p.set_defaults(func=_breed)

    p = sub.add_parser("best", help="the best individual over a GA run")
    p.add_argument("--assessed", required=True, nargs="+", help="all genNNN.assessed.json of one GA run")
    p.add_argument("--out", help="best.json to write (it is always printed)")
    p.set_defaults(func=_best)

    p = sub.add_parser("run", help="a whole GA run in one process against a synthetic fitness")
    p.add_argument("--config", required=True, help="GA config, .json or .yaml")
    p.add_argument("--fitness", default="synthetic-distance", choices=sorted(SYNTHETIC_FITNESS))
    p.add_argument("--out", help="directory for the generation files and best.json")
    p.set_defaults(func=_run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one GA step; return the exit code (see the module docstring)."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (GAError, GAConfigError) as err:
        print(f"gaher ga {args.command}: error: {err}", file=sys.stderr)
        return 2
