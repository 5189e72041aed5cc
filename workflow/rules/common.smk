# Shared by all the .smk files: the checked config's plan (gaher.workflow_config), output paths, input functions.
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
#   scheme_flags()                              -> "--scheme=all=tpe ...": each experiment's GA scheme, for labels
#   search_names()                              -> {"all": "TPE", ...}: each experiment's search, for captions
#   default_targets()                           -> every file of the default target (below)

import os
import re
import shlex
import shutil
import sys
from pathlib import Path

from gaher.config import train_argv
from gaher.layout import COMPARE_GA_RUN, COMPARE_RUN, COMPARE_SET_RUN, GA_CONFIG_BLOCKS, GA_RUN, GA_SEED_TRAINING
from gaher.layout import COMPARE, FAMILY_TABLE_KINDS, GA_BEST_TABLE, GA_PROGRESS_TABLE, REPORT_TABLE_FORMATS
from gaher.layout import REPORT_TABLES, TABLE_EPOCHS, TABLE_PAIRED, TABLE_PARAMS, TABLE_SEARCH, TABLES
from gaher.layout import STUDY, STUDY_FIGURE_INPUTS, STUDY_TABLE_INPUTS, STUDY_TESTS, STUDY_TESTS_INPUTS
from gaher.layout import GA_ASSESSED_FILE, GA_BEST_FILE, GA_CONFIG_FILE, GA_POPULATION_FILE, family_table
from gaher.layout import GA_TRAINING, RANDOM_SEARCH, RUN_FAMILIES, TAU_SWEEP, TAU_SWEEP_RUN
from gaher.layout import ga_assessed_file, ga_individual_dirs, ga_population_file, ga_seed_training_dir
from gaher.layout import checkpoint_file, ga_variant, polyak_dir
from gaher.param_sets import PARAM_SETS, param_set
from gaher.records import PROGRESS_CSV, RUN_JSON, RecordError, check_run_files
from gaher.analysis.numbers import REPORT_PARTS, part_flag
from gaher.analysis.tables import search_name
from gaher.layout import ALL_SIX, POLYAK_GAMMA
from gaher.workflow_config import WorkflowConfigError, compare_settings, plan_workflow, train_settings


R = config["results_dir"].rstrip("/")
ANALYSIS = config["analysis"]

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


def stem(file_name):
    """A file name without its .json: the name of its log and benchmark."""
    return file_name.removesuffix(".json")


WILDCARD_CONSTRAINTS = {
    "experiment": "|".join(GA_CONFIG_BLOCKS),
    "task": r"[A-Za-z][A-Za-z0-9]*-v\d+",
    "ga_seed": r"\d+",
    "seed": r"\d+",
    "gen": r"\d{3}",
    "ind": r"\d{3}",
    "polyak": r"\d\.\d{2}",
    "param_set": "|".join(PARAM_SETS),
}


# ---------------------------------------------------------------- the config's plan (checked before any job)

# gaher.workflow_config.plan_workflow makes every check beyond the schema (the same ones as
# `gaher config`) and fixes the GA runs, their configs and evaluate jobs per generation.
PLAN = plan_workflow(config)
GA_RUNS = PLAN.ga_runs
GA_CONFIGS = PLAN.ga_configs
GA_EVALUATIONS = PLAN.ga_evaluations
GA_TRAIN_SEEDS = PLAN.ga_train_seeds


# ---------------------------------------------------------------- helpers for rules and analysis


def tau_sweep_tasks():
    return list(config["tau_sweep"]["tasks"]) if config["tau_sweep"]["enabled"] else []


def tau_sweep_polyaks():
    return [polyak_dir(p) for p in config["tau_sweep"]["polyaks"]]


def tau_sweep_runs():
    return [
        res(TAU_SWEEP_RUN.format(task=task, polyak=polyak, seed=seed), RUN_JSON)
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
                                  f"({GA_CONFIG_BLOCKS.get(experiment, experiment)}.runs, enabled)")
    return key


def ga_generations(experiment, task, ga_seed):
    return range(len(GA_EVALUATIONS[_ga_key(experiment, task, ga_seed)]))


def ga_config_file(experiment, task, ga_seed):
    return f"{ga_dir(experiment, task, ga_seed)}/{GA_CONFIG_FILE}"


def ga_population_files(experiment, task, ga_seed):
    return [f"{ga_dir(experiment, task, ga_seed)}/{ga_population_file(g)}"
            for g in ga_generations(experiment, task, ga_seed)]


def ga_run_files(experiment, task, ga_seed):
    """run.json of every individual of every generation of one GA run."""
    return [f"{d}/{RUN_JSON}" for g in ga_generations(experiment, task, ga_seed)
            for d in ga_run_dirs(experiment, task, ga_seed, g)]


def ga_assessed_files(experiment, task, ga_seed):
    return [f"{ga_dir(experiment, task, ga_seed)}/{ga_assessed_file(g)}"
            for g in ga_generations(experiment, task, ga_seed)]


def ga_best_file(experiment, task, ga_seed):
    return f"{ga_dir(experiment, task, ga_seed)}/{GA_BEST_FILE}"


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
    return res(COMPARE_RUN.format(task=task, variant=variant, seed=seed), RUN_JSON)


def compare_runs(task):
    return [compare_run(task, variant, seed) for variant in compare_variants(task) for seed in compare_seeds(task)]


def train_flags(settings):
    """`gaher train` options for a mapping of TrainConfig fields, as one shell string."""
    return " ".join(train_argv(settings))


# ---------------------------------------------------------------- input, params and threads functions


def checkpoint_of(*run_dir_pattern):
    """A training's checkpoint (gaher.layout.checkpoint_file), a pattern Snakemake fills with the
    job's wildcards: not an output, so a killed training's rerun resumes from it."""
    return res(checkpoint_file(os.path.join(*run_dir_pattern)))


def resume_first(*run_dir_pattern):
    """A training rule's priority: 1 for a job whose checkpoint exists (an interrupted training),
    0 otherwise, so that a rerun finishes what it interrupted before it starts new trainings;
    Snakemake otherwise picks its own order among the jobs ready to run."""
    checkpoint_pattern = checkpoint_of(*run_dir_pattern)

    def priority(wildcards):
        return 1 if os.path.exists(checkpoint_pattern.format(**dict(wildcards.items()))) else 0

    return priority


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
    return [f"{d}/{RUN_JSON}" for d in ga_earlier_seed_dirs(wildcards)]


def ga_generation_runs(wildcards):
    dirs = ga_run_dirs(wildcards.experiment, wildcards.task, wildcards.ga_seed, wildcards.gen)
    return [f"{d}/{RUN_JSON}" for d in dirs]


def ga_generation_run_dirs(wildcards):
    return ga_run_dirs(wildcards.experiment, wildcards.task, wildcards.ga_seed, wildcards.gen)


def ga_previous_assessed(wildcards):
    previous = int(wildcards.gen) - 1
    return f"{ga_dir(wildcards.experiment, wildcards.task, wildcards.ga_seed)}/{ga_assessed_file(previous)}"


def ga_run_assessed(wildcards):
    return ga_assessed_files(wildcards.experiment, wildcards.task, wildcards.ga_seed)


def ga_train_threads(wildcards):
    return GA_CONFIGS[_ga_key(wildcards.experiment, wildcards.task, wildcards.ga_seed)]["train"]["threads"]


def compare_best_input(wildcards):
    return ga_best_file(wildcards.experiment, wildcards.task, wildcards.ga_seed)


def tau_sweep_flags(wildcards):
    return train_flags(train_settings(config, config["tau_sweep"]["train"]))


def tau_sweep_threads(wildcards):
    return train_settings(config, config["tau_sweep"]["train"])["threads"]


def compare_flags(wildcards):
    stop = [] if config["compare"]["stop"] else ["--no-stop"]
    return " ".join([train_flags(compare_settings(config, wildcards.task)), *stop])


def compare_threads(wildcards):
    return compare_settings(config, wildcards.task)["threads"]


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


def every_ga_run():
    """(experiment, task, ga_seed) of every GA run of every enabled experiment (random search included)."""
    return [(experiment, task, seed) for experiment in GA_CONFIG_BLOCKS for task, seed in ga_runs(experiment)]


def family_runs(family):
    """run.json of every run of the family: the sweep's, or every compare variant x seed."""
    if family == TAU_SWEEP:
        return tau_sweep_runs()
    return [path for task in compare_tasks() for path in compare_runs(task)]


def family_run_files(wildcards):
    return family_runs(wildcards.family)


def family_progress_files(wildcards):
    """progress.csv beside each run.json: read too, so a changed curve re-aggregates."""
    return [str(Path(path).with_name(PROGRESS_CSV)) for path in family_runs(wildcards.family)]


def all_ga_assessed(wildcards):
    return [path for run in every_ga_run() for path in ga_assessed_files(*run)]


def all_ga_best(wildcards):
    return [ga_best_file(*run) for run in every_ga_run()]


def figure_summary(wildcards):
    return res(TABLES, family_table("curve_summary", CURVE_FIGURES[wildcards.figure][0]))


def _schemes():
    """Each enabled search experiment -> its GA scheme, from its runs' merged GA configs."""
    return {experiment: cfg["scheme"] for (experiment, _, _), cfg in GA_CONFIGS.items()}


def scheme_flags():
    """`--scheme EXPERIMENT=SCHEME` per enabled search experiment, for the commands that label
    methods: a table, figure or report names each search by its scheme (GA, TPE, random search;
    gaher.analysis.tables.search_name)."""
    return " ".join(shlex.quote(f"--scheme={experiment}={scheme}") for experiment, scheme in _schemes().items())


def search_names():
    """Each search experiment -> the name of its search ("GA", "TPE"), for the HTML report's captions
    (workflow/report/curves.rst), which name the searches as the figures do."""
    schemes = _schemes()
    return {experiment: search_name(experiment, schemes) for experiment in GA_CONFIG_BLOCKS}


def figure_command(wildcards):
    """The figure's `gaher analysis` command; the comparison's figures name each search by its scheme
    and the polyak/gamma figure gets the rows of random search matched to that GA (it searched polyak
    and gamma too)."""
    summary, command = CURVE_FIGURES[wildcards.figure]
    if summary == COMPARE:
        command = f"{command} {scheme_flags()}".rstrip()
    matched = config["random_search"]["enabled"] and config["random_search"]["match"] == "polyak_gamma"
    return f"{command} --control {RANDOM_SEARCH}" if wildcards.figure == "polyak_gamma" and matched else command


def report_parts():
    """The report's parts (gaher.analysis.numbers.REPORT_PARTS) that this config has: their figures
    are made and their sections shown; no figure or section stands empty."""
    compared = bool(compare_tasks())
    has = {
        "tau_sweep": bool(tau_sweep_tasks()),
        "polyak_gamma": compared and bool(ga_runs(POLYAK_GAMMA)),
        "all_params": compared and bool(ga_runs(ALL_SIX)),
        "compare": compared,
        "search": bool(every_ga_run()),
    }
    return [part for part in REPORT_PARTS if has[part]]


# curve figure -> the report part it belongs to
FIGURE_PARTS = {"tau_sweep": "tau_sweep", "polyak_gamma": "polyak_gamma", "all_params": "all_params",
                "param_sets": "compare", "reached_share": "compare", "ga_progress": "search"}


def figures_made():
    """The figures of this config's report parts."""
    return [figure for figure, part in FIGURE_PARTS.items() if part in report_parts()]


def report_tex_inputs(wildcards):
    """The generated files report.tex includes (\\includegraphics, \\input), under R: those of a part's
    \\ifPart... block only where the config has that part."""
    text = re.sub(r"(?<!\\)%.*", "", REPORT_TEX.read_text(encoding="utf-8"))
    flags = {part_flag(part): part in report_parts() for part in REPORT_PARTS}
    text = re.sub(r"\\if(Part[A-Za-z]+)\b(.*?)\\fi\b",
                  lambda block: block[2] if flags[block[1]] else "", text, flags=re.S)
    return [res(path) for path in re.findall(r"\\(?:includegraphics|input)\s*(?:\[[^\]]*\])?\{([^}]+)\}", text)]


def paper_outdir(wildcards, output):
    """R/paper: where latexmk writes the PDF and its auxiliary files."""
    return os.path.dirname(output[0])


def paper_texinputs(wildcards, output):
    """R: report.tex's \\input and \\includegraphics paths are relative to it."""
    return os.path.dirname(os.path.dirname(output[0]))


def study_arm_tables(names):
    """Each study arm's tables of these names (gaher.layout.STUDY_*_INPUTS), under its own results_dir."""
    return [os.path.join(arm["results_dir"], TABLES, name) for arm in config["study"]["arms"] for name in names]


def study_arm_flags():
    """`--arm LABEL=RESULTS_DIR:EXPERIMENT` per study arm, for table-ga-study and plot-ga-study."""
    return " ".join(shlex.quote(f"--arm={arm['label']}={arm['results_dir']}:{arm['experiment']}")
                    for arm in config["study"]["arms"])


def study_reference():
    """The arm the others are tested against: study.reference, or the first arm ("" without arms)."""
    arms = config["study"]["arms"]
    return config["study"]["reference"] or (arms[0]["label"] if arms else "")


# ---------------------------------------------------------------- the default target


def default_targets(wildcards):
    """Every file the default run makes, intermediates included: a deleted run.json, generation
    file or aggregated table is then rebuilt by the next run instead of silently left stale."""
    targets = []
    if config["study"]["arms"]:
        targets += [res(f"{STUDY}.{ext}") for ext in ("csv", "md", "png", "pdf")]
        targets += [res(f"{STUDY_TESTS}.{ext}") for ext in ("csv", "md")]
    if not report_parts():
        return targets  # a study config alone: no run of its own, so no empty tables, figures or report
    for family in RUN_FAMILIES:
        runs = family_runs(family)
        targets += runs + [str(Path(path).with_name(PROGRESS_CSV)) for path in runs]
        targets += [res(TABLES, family_table(kind, family)) for kind in FAMILY_TABLE_KINDS]
    for run in every_ga_run():
        targets += [ga_config_file(*run), *ga_population_files(*run), *ga_run_files(*run),
                    *ga_assessed_files(*run), ga_best_file(*run)]
    targets += [res(TABLES, GA_PROGRESS_TABLE), res(TABLES, GA_BEST_TABLE)]
    targets += [res(TABLES, f"{name}.{ext}") for name in REPORT_TABLES for ext in REPORT_TABLE_FORMATS]
    targets += [res(f"figures/{figure}_{axis}.{ext}") for figure in figures_made() if figure in CURVE_FIGURES
                for axis in FIGURE_AXES for ext in ("pdf", "png")]
    targets += [res(f"figures/{figure}.{ext}") for figure in figures_made() if figure not in CURVE_FIGURES
                for ext in ("pdf", "png")]
    targets.append(res("paper/numbers.tex"))
    if LATEX:
        targets.append(res("paper/report.pdf"))
    return targets


# ---------------------------------------------------------------- damaged finished trainings


def _damaged_runs():
    """(run.json, problem) of each finished training of the DAG whose files disagree."""
    runs = [path for family in RUN_FAMILIES for path in family_runs(family)]
    runs += [path for run in every_ga_run() for path in ga_run_files(*run)]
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
