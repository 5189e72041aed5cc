# Shared by all the .smk files: config checks beyond the schema, output paths, input functions.
#
# Helpers for the analysis rules (aggregate.smk, plots.smk, paper.smk); every path is under
# config["results_dir"] (R) and every list is [] for a disabled experiment:
#   tau_sweep_runs()                            -> [run.json], every task x polyak x seed of the sweep
#   tau_sweep_tasks(), tau_sweep_polyaks()      -> the sweep's tasks; its polyak values as path strings ("0.95")
#   ga_runs(experiment)                         -> [(task, ga_seed)], experiment "polyak_gamma", "all" or "random"
#   ga_config_file(experiment, task, ga_seed)   -> config.json of that GA run
#   ga_population_files(experiment, task, ga_seed) -> [genNNN.json], generation order
#   ga_assessed_files(experiment, task, ga_seed)   -> [genNNN.assessed.json], generation order
#   ga_best_file(experiment, task, ga_seed)     -> best.json
#   compare_tasks()                             -> tasks of the comparison
#   compare_seeds(task)                         -> that task's evaluation seeds (compare.per_task or compare.seeds)
#   compare_variants(task)                      -> ["original", "paper_table1", "polyak_gamma-ga0", ..., "random-ga0", ...]
#   compare_runs(task)                          -> [run.json], every variant x evaluation seed
#   compare_run(task, variant, seed)            -> one run.json
#   default_targets()                           -> every file of the default target (below)

import os
import re
import shutil
import sys
from pathlib import Path

from gaher.config import ORIGINAL_PARAMS, ConfigError, TrainConfig, train_argv
from gaher.ga import GAConfigError, evaluations_in_generation, load_ga_config, planned_trainings
from gaher.ga.config import train_seeds
from gaher.layout import COMPARE_GA_RUN, COMPARE_RUN, COMPARE_SET_RUN, GA_CONFIG_BLOCKS, GA_RUN, GA_SEED_TRAINING
from gaher.layout import GA_EXPERIMENTS as LAYOUT_GA_EXPERIMENTS
from gaher.layout import GA_TRAINING, RANDOM_SEARCH, RUN_FAMILIES, TAU_SWEEP, TAU_SWEEP_RUN
from gaher.layout import ga_individual_dirs, ga_seed_training_dir, ga_variant, polyak_dir
from gaher.param_sets import PARAM_SETS, param_set
from gaher.records import RecordError, check_run_files
from gaher.tasks import TASKS


class WorkflowConfigError(ValueError):
    """The config passed the schema but is still unusable; the message names the field."""


R = config["results_dir"].rstrip("/")
ANALYSIS = config["analysis"]

# experiment wildcard -> its config block, and what its GA searches (gaher.layout).
GA_EXPERIMENTS = dict(GA_CONFIG_BLOCKS)
GA_SEARCHED = {experiment: list(searched) for experiment, searched in LAYOUT_GA_EXPERIMENTS.items()}

# Output path patterns: gaher.layout (GA_RUN, TAU_SWEEP_RUN, COMPARE_*_RUN), relative to R; logs and
# benchmarks mirror them under R/logs, R/benchmarks.


def res(*parts):
    """R/part/part...: an output path (a pattern when the parts hold wildcards)."""
    return os.path.join(R, *parts)


def log_of(*parts):
    """The log mirroring an output: R/logs/part/part....log."""
    return f"{os.path.join(R, 'logs', *parts)}.log"


def bench_of(*parts):
    """The benchmark mirroring an output: R/benchmarks/part/part....tsv."""
    return f"{os.path.join(R, 'benchmarks', *parts)}.tsv"


WILDCARD_CONSTRAINTS = {
    "experiment": "|".join(GA_EXPERIMENTS),
    "task": r"[A-Za-z][A-Za-z0-9]*-v\d+",
    "ga_seed": r"\d+",
    "seed": r"\d+",
    "gen": r"\d{3}",
    "ind": r"\d{3}",
    "polyak": r"\d\.\d{2}",
    "param_set": "|".join(PARAM_SETS),
}


# ---------------------------------------------------------------- config checks (before any job)


def _check_task(field, task):
    if task not in TASKS:
        raise WorkflowConfigError(f"config {field} = {task!r}: unknown task; choose one of: {', '.join(TASKS)}")


def _train_settings(*blocks):
    """Top-level `train`, overridden by each block in turn; null n_cycles means the task's default."""
    merged = dict(config["train"])
    for block in blocks:
        merged.update(block)
    return {k: v for k, v in merged.items() if v is not None}


def _ga_block(experiment):
    return config[GA_EXPERIMENTS[experiment]]


def _ga_run_config(experiment, task, ga_seed):
    """The GA config that `gaher ga init` reads for one GA run: shared `ga`, then the experiment's `ga`."""
    if experiment == RANDOM_SEARCH and config["random_search"]["match"] is not None:
        return _matched_random_search(task, ga_seed)
    shared, override = config["ga"], _ga_block(experiment)["ga"]
    cfg = {k: v for k, v in shared.items() if k != "train"}
    cfg.update({k: v for k, v in override.items() if k != "train"})
    cfg["searched"] = GA_SEARCHED[experiment]
    if experiment == RANDOM_SEARCH:  # the GA's budget and decoding, without selection
        cfg["scheme"], cfg["elitism"] = "random", 0
    cfg["seed"] = int(ga_seed)
    cfg["train"] = {**_train_settings(shared["train"], override.get("train", {})), "task": task}
    return cfg


def _matched_random_search(task, ga_seed):
    """Random search as the control of the GA experiment random_search.match: that GA's parameters,
    bounds, cap and training seed, as many trainings as one of its runs plans (gaher.ga.planned_trainings),
    all in one generation (nothing to race against) and from a stream of its own (rng_stream 1)."""
    if config["random_search"]["ga"]:
        raise WorkflowConfigError("config random_search.ga must be {} with random_search.match: the matched "
                                  "experiment's settings are the control's")
    cfg = _ga_run_config(config["random_search"]["match"], task, ga_seed)
    cfg.pop("race_factor", None)
    try:
        trainings = planned_trainings(cfg)
    except GAConfigError as err:
        raise WorkflowConfigError(f"config random_search.match: {err}") from None
    cfg.update(scheme="random", elitism=0, rng_stream=1, population_size=trainings, generations=1)
    return cfg


def _train_seed_field(experiment):
    block = GA_EXPERIMENTS[experiment]
    name = "train_seeds" if "train_seeds" in {**config["ga"], **_ga_block(experiment)["ga"]} else "train_seed"
    return f"{block}.ga.{name}" if name in _ga_block(experiment)["ga"] else f"ga.{name}"


for _i, _task in enumerate(config["tau_sweep"]["tasks"]):
    _check_task(f"tau_sweep.tasks[{_i}]", _task)
for _i, _task in enumerate(config["compare"]["tasks"]):
    _check_task(f"compare.tasks[{_i}]", _task)
for _task in config["compare"]["per_task"]:
    _check_task(f"compare.per_task key {_task!r}", _task)
for _task in config["resources"]["train_per_task"]:
    _check_task(f"resources.train_per_task key {_task!r}", _task)
for _i, _name in enumerate(config["compare"]["param_sets"]):
    try:
        param_set(_name)
    except ValueError as _err:
        raise WorkflowConfigError(f"config compare.param_sets[{_i}]: {_err}") from None
for _p in config["tau_sweep"]["polyaks"]:
    # Directory names carry two decimals (the paper's sweep); a third would silently round.
    if abs(round(_p, 2) - _p) > 1e-9:
        raise WorkflowConfigError(f"config tau_sweep.polyaks: {_p!r} has more than two decimals")

# GA runs of the enabled experiments, their configs (validated now, by the GA's own checks) and
# their number of evaluate jobs per generation: the DAG is fixed before any job runs.
GA_RUNS = {}
GA_CONFIGS = {}
GA_EVALUATIONS = {}
GA_TRAIN_SEEDS = {}  # GA run -> its train_seeds, or None (one training per individual)
for _experiment, _block in GA_EXPERIMENTS.items():
    _seen = set()
    for _i, _run in enumerate(config[_block]["runs"]):
        _check_task(f"{_block}.runs[{_i}].task", _run["task"])
        if _run["task"] in _seen:
            raise WorkflowConfigError(f"config {_block}.runs[{_i}].task = {_run['task']!r} is listed twice; "
                                      "give all its GA seeds in one entry")
        _seen.add(_run["task"])
    if not config[_block]["enabled"]:
        continue
    GA_RUNS[_experiment] = [(r["task"], s) for r in config[_block]["runs"] for s in r["ga_seeds"]]
    for _task, _seed in GA_RUNS[_experiment]:
        _cfg = _ga_run_config(_experiment, _task, _seed)
        try:
            _full = load_ga_config(_cfg)
        except GAConfigError as _err:
            raise WorkflowConfigError(f"config ga / {_block}.ga (GA run {_experiment} {_task} ga{_seed}): "
                                      f"{_err}") from None
        try:  # the trainings' options, as the first evaluation will build them
            TrainConfig.from_dict({**_cfg["train"], **ORIGINAL_PARAMS, "seed": _full["train_seed"]})
        except ConfigError as _err:
            raise WorkflowConfigError(f"config train / ga.train / {_block}.ga.train (GA run {_experiment} {_task} "
                                      f"ga{_seed}): {_err}") from None
        GA_CONFIGS[(_experiment, _task, _seed)] = _cfg
        GA_EVALUATIONS[(_experiment, _task, _seed)] = [
            evaluations_in_generation(_full, g) for g in range(_full["generations"])
        ]
        GA_TRAIN_SEEDS[(_experiment, _task, _seed)] = _full.get("train_seeds")

if config["compare"]["enabled"]:
    for _experiment in GA_RUNS:
        _train_seeds = train_seeds(load_ga_config(_ga_run_config(_experiment, "FetchReach-v4", 0)))
        _seed_fields = [("compare.seeds", config["compare"]["seeds"])] + [
            (f"compare.per_task.{t}.seeds", o["seeds"]) for t, o in config["compare"]["per_task"].items() if "seeds" in o]
        for _field, _seeds in _seed_fields:
            for _train_seed in _train_seeds:
                if _train_seed in _seeds:
                    raise WorkflowConfigError(
                        f"config {_field} and {_train_seed_field(_experiment)} must be disjoint: seed {_train_seed} "
                        "is in both (the comparison must train on seeds the GA never trained on)")


# ---------------------------------------------------------------- helpers for rules and analysis


def tau_sweep_tasks():
    return list(config["tau_sweep"]["tasks"]) if config["tau_sweep"]["enabled"] else []


def tau_sweep_polyaks():
    return [polyak_dir(p) for p in config["tau_sweep"]["polyaks"]]


def tau_sweep_runs():
    return [
        res(TAU_SWEEP_RUN.format(task=task, polyak=polyak, seed=seed), "run.json")
        for task in tau_sweep_tasks()
        for polyak in tau_sweep_polyaks()
        for seed in config["tau_sweep"]["seeds"]
    ]


def ga_runs(experiment):
    return list(GA_RUNS.get(experiment, []))


def ga_dir(experiment, task, ga_seed):
    return res(GA_RUN.format(experiment=experiment, task=task, ga_seed=ga_seed))


def _ga_key(experiment, task, ga_seed):
    key = (experiment, task, int(ga_seed))
    if key not in GA_CONFIGS:
        raise WorkflowConfigError(f"GA run {experiment} {task} ga{ga_seed} is not in the config "
                                  f"({GA_EXPERIMENTS.get(experiment, experiment)}.runs, enabled)")
    return key


def ga_generations(experiment, task, ga_seed):
    return range(len(GA_EVALUATIONS[_ga_key(experiment, task, ga_seed)]))


def ga_config_file(experiment, task, ga_seed):
    return f"{ga_dir(experiment, task, ga_seed)}/config.json"


def ga_population_files(experiment, task, ga_seed):
    return [f"{ga_dir(experiment, task, ga_seed)}/gen{g:03d}.json" for g in ga_generations(experiment, task, ga_seed)]


def ga_run_files(experiment, task, ga_seed):
    """run.json of every individual of every generation of one GA run."""
    return [f"{d}/run.json" for g in ga_generations(experiment, task, ga_seed)
            for d in ga_run_dirs(experiment, task, ga_seed, g)]


def ga_assessed_files(experiment, task, ga_seed):
    return [f"{ga_dir(experiment, task, ga_seed)}/gen{g:03d}.assessed.json"
            for g in ga_generations(experiment, task, ga_seed)]


def ga_best_file(experiment, task, ga_seed):
    return f"{ga_dir(experiment, task, ga_seed)}/best.json"


def ga_run_dirs(experiment, task, ga_seed, generation):
    """The run directory of every individual of one generation, in index order (with train_seeds,
    each individual's seeds in turn)."""
    key = _ga_key(experiment, task, ga_seed)
    base = ga_dir(experiment, task, ga_seed)
    return [f"{base}/{d}" for i in range(GA_EVALUATIONS[key][int(generation)])
            for d in ga_individual_dirs(int(generation), i, GA_TRAIN_SEEDS[key])]


def compare_tasks():
    if not config["compare"]["enabled"]:
        return []
    if config["compare"]["tasks"]:
        return list(config["compare"]["tasks"])
    tasks = []
    for runs in GA_RUNS.values():
        tasks.extend(task for task, _ in runs if task not in tasks)
    return tasks


def compare_seeds(task):
    return list(config["compare"]["per_task"].get(task, {}).get("seeds", config["compare"]["seeds"]))


def compare_variants(task):
    if task not in compare_tasks():
        return []
    return list(config["compare"]["param_sets"]) + [
        ga_variant(experiment, seed) for experiment, runs in GA_RUNS.items() for run_task, seed in runs if run_task == task]


def compare_run(task, variant, seed):
    return res(COMPARE_RUN.format(task=task, variant=variant, seed=seed), "run.json")


def compare_runs(task):
    return [compare_run(task, variant, seed) for variant in compare_variants(task) for seed in compare_seeds(task)]


def train_flags(settings):
    """`gaher train` options for a mapping of TrainConfig fields, as one shell string."""
    return " ".join(train_argv(settings))


# ---------------------------------------------------------------- input, params and threads functions


def run_dir(wildcards, output):
    return os.path.dirname(output[0])


def checkpoint_of(wildcards, output):
    """R/checkpoints/<run dir>.npz: outside the run directory, which the rule clears and Snakemake
    deletes after a failure, and not an output, so a killed training's rerun resumes from it."""
    return f"{res('checkpoints', os.path.relpath(os.path.dirname(output[0]), R))}.npz"


def ga_config_params(wildcards):
    return GA_CONFIGS[_ga_key(wildcards.experiment, wildcards.task, wildcards.ga_seed)]


def ga_evaluate_index(wildcards):
    return int(wildcards.ind)


def ga_seed_index(wildcards):
    """The seed's position in its GA run's train_seeds (gaher ga evaluate --seed-index)."""
    seeds = GA_TRAIN_SEEDS[_ga_key(wildcards.experiment, wildcards.task, wildcards.ga_seed)]
    if seeds is None or int(wildcards.seed) not in seeds:
        raise WorkflowConfigError(f"GA run {wildcards.experiment} {wildcards.task} ga{wildcards.ga_seed} has no "
                                  f"train_seed {wildcards.seed}")
    return seeds.index(int(wildcards.seed))


def ga_earlier_seed_dirs(wildcards):
    """The individual's trainings on the train_seeds before this one, which racing reads."""
    seeds = GA_TRAIN_SEEDS[_ga_key(wildcards.experiment, wildcards.task, wildcards.ga_seed)]
    base = ga_dir(wildcards.experiment, wildcards.task, wildcards.ga_seed)
    return [f"{base}/{ga_seed_training_dir(int(wildcards.gen), int(wildcards.ind), s)}"
            for s in seeds[:ga_seed_index(wildcards)]]


def ga_earlier_seed_runs(wildcards):
    return [f"{d}/run.json" for d in ga_earlier_seed_dirs(wildcards)]


def ga_generation_runs(wildcards):
    dirs = ga_run_dirs(wildcards.experiment, wildcards.task, wildcards.ga_seed, wildcards.gen)
    return [f"{d}/run.json" for d in dirs]


def ga_generation_run_dirs(wildcards):
    return ga_run_dirs(wildcards.experiment, wildcards.task, wildcards.ga_seed, wildcards.gen)


def ga_previous_assessed(wildcards):
    previous = int(wildcards.gen) - 1
    return f"{ga_dir(wildcards.experiment, wildcards.task, wildcards.ga_seed)}/gen{previous:03d}.assessed.json"


def ga_run_assessed(wildcards):
    return ga_assessed_files(wildcards.experiment, wildcards.task, wildcards.ga_seed)


def ga_train_threads(wildcards):
    return GA_CONFIGS[_ga_key(wildcards.experiment, wildcards.task, wildcards.ga_seed)]["train"]["threads"]


def compare_best_input(wildcards):
    return ga_best_file(wildcards.experiment, wildcards.task, wildcards.ga_seed)


def tau_sweep_flags(wildcards):
    return train_flags(_train_settings(config["tau_sweep"]["train"]))


def tau_sweep_threads(wildcards):
    return _train_settings(config["tau_sweep"]["train"])["threads"]


def _compare_settings(task):
    return _train_settings(config["compare"]["train"], config["compare"]["per_task"].get(task, {}).get("train", {}))


def compare_flags(wildcards):
    stop = [] if config["compare"]["stop"] else ["--no-stop"]
    return " ".join([train_flags(_compare_settings(wildcards.task)), *stop])


def compare_threads(wildcards):
    return _compare_settings(wildcards.task)["threads"]


def param_set_flags(wildcards):
    return train_flags(param_set(wildcards.param_set))


def train_runtime(wildcards):
    """resources.train.runtime, or the task's own in resources.train_per_task."""
    return _train_resource(wildcards.task, "runtime")


def train_mem_mb(wildcards):
    """resources.train.mem_mb, or the task's own in resources.train_per_task."""
    return _train_resource(wildcards.task, "mem_mb")


def _train_resource(task, name):
    return config["resources"]["train_per_task"].get(task, {}).get(name, config["resources"]["train"][name])


STEP_RUNTIME = config["resources"]["ga_step"]["runtime"]
STEP_MEM_MB = config["resources"]["ga_step"]["mem_mb"]


# ---------------------------------------------------------------- analysis (aggregate, plots, paper)

TABLE_NAMES = ("table_params", "table_epochs", "table_paired", "table_search")
TABLE_FORMATS = ("csv", "md", "tex")
FIGURE_AXES = ("epochs", "env_steps")
CURVE_FIGURES = {
    "tau_sweep": ("tau_sweep", "plot-tau-sweep"),
    "polyak_gamma": ("compare", "plot-polyak-gamma"),
    "all_params": ("compare", "plot-all-params"),
    "param_sets": ("compare", "plot-param-sets"),
}
# figure -> (the curve summary it reads, its `gaher analysis` command)
REPORT_TEX = Path(workflow.basedir) / "paper" / "report.tex"
# Build the PDF by default only where LaTeX is installed; nothing else needs it.
LATEX = shutil.which("latexmk") is not None and shutil.which("pdflatex") is not None


def analysis_log(rel):
    return log_of(f"analysis/{rel}")


def analysis_bench(rel):
    return bench_of(f"analysis/{rel}")


def ga_runs_all():
    return [(experiment, task, seed) for experiment in GA_EXPERIMENTS for task, seed in ga_runs(experiment)]


def family_runs(family):
    """run.json of every run of the family: the sweep's, or every compare variant x seed."""
    if family == TAU_SWEEP:
        return tau_sweep_runs()
    return [path for task in compare_tasks() for path in compare_runs(task)]


def family_run_files(wildcards):
    return family_runs(wildcards.family)


def family_progress_files(wildcards):
    """progress.csv beside each run.json: read too, so a changed curve re-aggregates."""
    return [str(Path(path).with_name("progress.csv")) for path in family_runs(wildcards.family)]


def all_ga_assessed(wildcards):
    return [path for run in ga_runs_all() for path in ga_assessed_files(*run)]


def all_ga_best(wildcards):
    return [ga_best_file(*run) for run in ga_runs_all()]


def figure_summary(wildcards):
    return res(f"tables/curve_summary_{CURVE_FIGURES[wildcards.figure][0]}.csv")


def figure_command(wildcards):
    """The figure's `gaher analysis` command; the polyak/gamma figure gets the rows of random search
    matched to that GA (it searched polyak and gamma too)."""
    command = CURVE_FIGURES[wildcards.figure][1]
    matched = config["random_search"]["enabled"] and config["random_search"]["match"] == "polyak_gamma"
    return f"{command} --control {RANDOM_SEARCH}" if wildcards.figure == "polyak_gamma" and matched else command


def report_tex_inputs(wildcards):
    """The generated files report.tex includes (\\includegraphics, \\input), under R."""
    text = re.sub(r"(?<!\\)%.*", "", REPORT_TEX.read_text(encoding="utf-8"))
    return [res(path) for path in re.findall(r"\\(?:includegraphics|input)\s*(?:\[[^\]]*\])?\{([^}]+)\}", text)]


def paper_outdir(wildcards, output):
    """R/paper: where latexmk writes the PDF and its auxiliary files."""
    return os.path.dirname(output[0])


def paper_texinputs(wildcards, output):
    """R: report.tex's \\input and \\includegraphics paths are relative to it."""
    return os.path.dirname(os.path.dirname(output[0]))


# ---------------------------------------------------------------- the default target


def default_targets(wildcards):
    """Every file the default run makes, intermediates included: a deleted run.json, generation
    file or aggregated table is then rebuilt by the next run instead of silently left stale."""
    targets = []
    for family in RUN_FAMILIES:
        runs = family_runs(family)
        targets += runs + [str(Path(path).with_name("progress.csv")) for path in runs]
        targets += [res(f"tables/{kind}_{family}.csv") for kind in ("runs", "curves", "curve_summary")]
    for run in ga_runs_all():
        targets += [ga_config_file(*run), *ga_population_files(*run), *ga_run_files(*run),
                    *ga_assessed_files(*run), ga_best_file(*run)]
    targets += [res("tables/ga_progress.csv"), res("tables/ga_best.csv")]
    targets += [res(f"tables/{name}.{ext}") for name in TABLE_NAMES for ext in TABLE_FORMATS]
    targets += [res(f"figures/{figure}_{axis}.{ext}") for figure in CURVE_FIGURES for axis in FIGURE_AXES
                for ext in ("pdf", "png")]
    targets += [res(f"figures/{name}.{ext}") for name in ("ga_progress", "reached_share") for ext in ("pdf", "png")]
    targets.append(res("paper/numbers.tex"))
    if LATEX:
        targets.append(res("paper/report.pdf"))
    return targets


# ---------------------------------------------------------------- damaged finished trainings


def _damaged_runs():
    """(run.json, problem) of each finished training of the DAG whose files disagree."""
    runs = [path for family in RUN_FAMILIES for path in family_runs(family)]
    runs += [path for run in ga_runs_all() for path in ga_run_files(*run)]
    damaged = []
    for path in runs:
        try:
            check_run_files(os.path.dirname(path))
        except RecordError as err:
            damaged.append((path, str(err)))
    return damaged


# A finished training whose progress.csv and run.json disagree (a truncated or damaged file) is
# redone, not read: its run.json is renamed run.json.damaged (kept to look at until the rule
# empties the directory), so the run counts as missing. From raw logs alone nothing can be
# retrained, so there it stops the run. A dry run (whose flag is in output_settings while this file
# is parsed) only says what would be redone; SLURM jobs, which parse this file again, leave it to
# the main process.
if workflow.is_main_process:
    _dry = workflow.dryrun or getattr(workflow.output_settings, "dryrun", False)
    for _path, _problem in _damaged_runs():
        if config["raw_logs_only"]:
            raise WorkflowConfigError(f"{_problem}: the raw logs are damaged (raw_logs_only: nothing can be retrained)")
        print(f"{_problem}: {'this run would be' if _dry else 'the run is'} redone", file=sys.stderr)
        if not _dry:
            os.replace(_path, f"{_path}.damaged")
