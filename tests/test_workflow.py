"""The Snakemake workflow through the `snakemake` command, as a user runs it.

Each test copies the workflow (workflow/, config/, paper/, the tiny config) into a temporary
directory, so that its .snakemake/ and results stay out of the repository, and runs
`snakemake` there: the copy is what a fresh clone sees (the gaher package is installed).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from data.workflow_copy import REPO, TINY, copy_workflow

BIN = Path(sys.executable).parent
SNAKEMAKE = str(BIN / "snakemake") if (BIN / "snakemake").exists() else (shutil.which("snakemake") or "snakemake")
TRAINING_RULES = {"ga_evaluate", "ga_evaluate_seed", "tau_sweep_train", "compare_train_param_set", "compare_train_ga"}


def _env() -> dict[str, str]:
    # The jobs' shell commands call `gaher`: the interpreter's own bin directory comes first.
    # Unbuffered, so that a log file shows each finished job as it happens (the interruption
    # test reads it while Snakemake runs).
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}", "PYTHONUNBUFFERED": "1"}


def _snakemake(cwd: Path, *args: str, timeout: float = 900) -> subprocess.CompletedProcess:
    return subprocess.run([SNAKEMAKE, *args], cwd=cwd, env=_env(), capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL)


def _job_stats(output: str) -> dict[str, int]:
    table = output.split("Job stats:", 1)[1].split("total", 1)[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", table, flags=re.M)}


def _tiny() -> dict:
    return yaml.safe_load(TINY.read_text())


def _leaves(mapping: dict, prefix: tuple = ()) -> list[tuple]:
    paths = []
    for key, value in mapping.items():
        if isinstance(value, dict) and value:
            paths.extend(_leaves(value, (*prefix, key)))
        else:
            paths.append((*prefix, key))
    return paths


def _has(mapping: dict, path: tuple) -> bool:
    for key in path:
        if not isinstance(mapping, dict) or key not in mapping:
            return False
        mapping = mapping[key]
    return True


# ---------------------------------------------------------------- fast checks (parsing only)


@pytest.mark.parametrize("other", ["config/paper.yaml", "tests/data/tiny_config.yaml"])
def test_other_configs_restate_every_key_of_the_default(other):
    # --configfile merges into config/config.yaml key by key: a key the other file leaves out
    # would silently keep its local value (e.g. the local GA bounds at paper scale).
    default = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    config = yaml.safe_load((REPO / other).read_text())
    missing = [".".join(map(str, p)) for p in _leaves(default) if not _has(config, p)]
    assert not missing, f"{other} leaves out {missing}"


def test_dry_run_lists_every_job_of_the_default_config(tmp_path):
    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "-n", "--cores", "2")
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout + result.stderr
    assert "workflow specific profile profiles/default" in out
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    ga, runs = cfg["ga"], {}
    for block in ("ga_polyak_gamma", "ga_all"):
        runs[block] = sum(len(r["ga_seeds"]) for r in cfg[block]["runs"])
    n_ga = sum(runs.values())
    stats = _job_stats(out)
    assert stats["ga_config"] == stats["ga_init"] == stats["ga_best"] == n_ga
    assert stats["ga_evaluate"] == n_ga * ga["population_size"] * ga["generations"]
    assert stats["ga_assess"] == n_ga * ga["generations"]
    assert stats["ga_breed"] == n_ga * (ga["generations"] - 1)
    sweep = cfg["tau_sweep"]
    assert stats["tau_sweep_train"] == len(sweep["tasks"]) * len(sweep["polyaks"]) * len(sweep["seeds"])
    assert stats["compare_train_param_set"] == len(cfg["compare"]["param_sets"]) * len(cfg["compare"]["seeds"])
    assert stats["compare_train_ga"] == n_ga * len(cfg["compare"]["seeds"])


def test_list_rules_from_the_root_lists_every_rule_of_every_rule_file(tmp_path):
    # A renamed or unincluded .smk file must show here, not as a workflow that silently lacks figures.
    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "--list-rules")
    assert result.returncode == 0, result.stderr[-3000:]
    listed = set(result.stdout.split())
    defined = {m for smk in (REPO / "workflow" / "rules").glob("*.smk")
               for m in re.findall(r"^rule (\w+):", smk.read_text(), re.M)}
    assert len(defined) >= 17
    assert defined | {"all"} <= listed, sorted(defined - listed)


def test_a_missing_rule_file_is_an_error(tmp_path):
    wf = copy_workflow(tmp_path)
    (wf / "workflow" / "rules" / "plots.smk").rename(wf / "workflow" / "rules" / "figures.smk")
    result = _snakemake(wf, "--list-rules")
    assert result.returncode != 0
    assert "plots.smk" in result.stdout + result.stderr


def test_lint_finds_nothing_but_the_documented_conda_notice(tmp_path):
    # docs/workflow.md: every rule runs in the environment gaher is installed in, so the one lint
    # left is Snakemake's request for a per-rule conda environment or container.
    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "--lint")
    lints = re.findall(r"^\s+\* (.+?):?$", result.stdout + result.stderr, re.M)
    assert lints, "snakemake --lint printed nothing: the check would not see a new lint"
    assert set(lints) == {"Specify a conda environment or container for each rule."}, sorted(set(lints))


def test_the_paper_config_is_valid(tmp_path):
    # Parsing alone runs every check (schema, tasks, seeds, each GA run's config); the full
    # DAG takes a minute, see the slow test below.
    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "--list-rules", "--configfile", "config/paper.yaml")
    assert result.returncode == 0, result.stderr[-3000:]
    assert "ga_evaluate" in result.stdout


@pytest.mark.slow
def test_dry_run_of_the_paper_config(tmp_path):
    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "-n", "--cores", "2", "--configfile", "config/paper.yaml", "--quiet", "rules")
    assert result.returncode == 0, result.stderr[-3000:]
    stats = _job_stats(result.stdout + result.stderr)
    # 10 + 2 polyak-gamma runs and 5 all-parameter runs, each 30 x 30 trainings.
    assert stats["ga_evaluate"] == 17 * 30 * 30
    assert stats["tau_sweep_train"] == 5 * 3
    assert stats["compare_train_param_set"] == 5 * 10 * 2  # original and paper_table1
    assert stats["compare_train_ga"] == 17 * 10


# One config per check of gaher.workflow_config (the schema's, then plan_workflow's), each a change
# merged over the tiny config.
INVALID_CONFIGS = [
    # check_config: the schema, one line naming the field
    ({"train": {"epochs": "many"}}, "epochs"),
    ({"train": {"epochs": 2.0}}, "config train.epochs = 2.0 must be an integer (write 2, not 2.0)"),
    ({"train": {"hidden": [32.0, 32]}}, "config train.hidden[0] = 32.0 must be an integer"),
    ({"compre": {"seeds": [1]}}, "config: unknown top-level key 'compre' (did you mean 'compare'?)"),
    ({"results_dir": "Snakefile"}, "config results_dir = 'Snakefile': exists and is not a directory"),
    # plan_workflow: names that must exist
    ({"tau_sweep": {"tasks": ["FetchFly-v9"]}}, "config tau_sweep.tasks[0] = 'FetchFly-v9': unknown task"),
    ({"compare": {"tasks": ["FetchFly-v9"]}}, "config compare.tasks[0] = 'FetchFly-v9': unknown task"),
    ({"compare": {"per_task": {"FetchFly-v9": {"seeds": [7]}}}}, "compare.per_task key 'FetchFly-v9'"),
    ({"resources": {"train_per_task": {"FetchFly-v9": {"mem_mb": 900}}}}, "resources.train_per_task key 'FetchFly-v9'"),
    ({"compare": {"param_sets": ["original", "paper_table2"]}},
     "compare.param_sets[1]: unknown parameter set 'paper_table2'"),
    ({"tau_sweep": {"polyaks": [0.125]}}, "config tau_sweep.polyaks: 0.125 has more than two decimals"),
    ({"ga_all": {"runs": [{"task": "NoSuchTask-v0", "ga_seeds": [0]}]}}, "ga_all.runs[0].task"),
    ({"ga_all": {"runs": [{"task": "FetchReach-v4", "ga_seeds": [0]}, {"task": "FetchReach-v4", "ga_seeds": [1]}]}},
     "config ga_all.runs[1].task = 'FetchReach-v4' is listed twice"),
    ({"study": {"arms": [{"label": "a", "results_dir": "x", "experiment": "all"},
                         {"label": "a", "results_dir": "y", "experiment": "random"}]}},
     "config study.arms[1].label = 'a' is used twice"),
    ({"study": {"reference": "b", "arms": [{"label": "a", "results_dir": "x", "experiment": "all"}]}},
     "config study.reference = 'b': not an arm's label; choose one of: a"),
    ({"results_dir": "out", "study": {"arms": [{"label": "a", "results_dir": "out/", "experiment": "all"}]}},
     "config study.arms[0].results_dir = 'out/' is the study's own results_dir"),
    # plan_workflow: each GA run's config, by the GA's own checks
    ({"ga": {"population_size": 0}}, "population_size"),
    ({"ga": {"elitism": 9}}, "config ga / ga_polyak_gamma.ga (GA run polyak_gamma FetchReach-v4 ga0): elitism = 9"),
    ({"ga": {"operators": {"selection": {"name": "roulette"}}}},
     "operators.selection.name = 'roulette' must be one of: linear_ranking, tournament"),
    ({"ga": {"operators": {"selection": {"name": ["tournament"]}}}},
     "operators.selection.name = ['tournament'] must be one of: linear_ranking, tournament"),
    # plan_workflow: held-out seeds
    ({"compare": {"seeds": [0, 1]}}, "compare.seeds and ga.train_seed must be disjoint: seed 0"),
    ({"compare": {"per_task": {"FetchReach-v4": {"seeds": [0]}}}}, "compare.per_task.FetchReach-v4.seeds"),
    # plan_workflow: random search matched to a GA takes none of its own settings
    ({"random_search": {"enabled": True, "match": "all", "runs": [{"task": "FetchReach-v4", "ga_seeds": [0]}],
                        "ga": {"population_size": 4}}}, "random_search.ga must be {} with random_search.match"),
]


@pytest.mark.parametrize(("change", "named"), INVALID_CONFIGS)
def test_an_invalid_config_stops_before_any_job_and_names_the_field(tmp_path, change, named):
    """Snakemake and `gaher config` refuse it with the same line, before any job."""
    wf = copy_workflow(tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(change))
    # `--configfile` takes several files, merged in order: the bad change comes last.
    result = _snakemake(wf, "--cores", "2", "--configfile", "tests/data/tiny_config.yaml", str(bad))
    assert result.returncode != 0
    assert named in result.stdout + result.stderr, result.stderr[-3000:]
    assert not (wf / "results").exists(), "a job ran although the config is invalid"
    assert "$schema" not in result.stdout + result.stderr, "the error is one line, not a dump of the schema"
    checked = subprocess.run([sys.executable, "-m", "gaher", "config", "tests/data/tiny_config.yaml", str(bad)],
                             cwd=wf, env=_env(), capture_output=True, text=True, timeout=120)
    assert checked.returncode == 2, checked.stderr
    line = checked.stderr.strip().splitlines()
    assert len(line) == 1 and line[0].startswith("gaher config: error: ") and named in line[0], checked.stderr
    assert line[0].removeprefix("gaher config: error: ") in result.stdout + result.stderr, "not the same message"


def test_named_parameter_sets_expand_per_task_with_their_own_seeds_and_values(tmp_path):
    """The hard-task config: every set x task x that task's seeds, no GA job, each set's values on
    its command line (taken from gaher.param_sets, hence from the paper's Table 1)."""
    from gaher.param_sets import PARAM_SETS

    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "-n", "-p", "--cores", "2", "--configfile", "config/hard_tasks.yaml")
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout + result.stderr
    stats = _job_stats(out)
    cfg = yaml.safe_load((REPO / "config" / "hard_tasks.yaml").read_text())["compare"]
    seeds = {t: cfg["per_task"].get(t, {}).get("seeds", cfg["seeds"]) for t in cfg["tasks"]}
    assert stats["compare_train_param_set"] == len(cfg["param_sets"]) * sum(map(len, seeds.values()))
    assert not {"ga_evaluate", "tau_sweep_train", "compare_train_ga"} & set(stats)
    commands = [line for line in out.splitlines() if "gaher train" in line]
    for name in cfg["param_sets"]:
        mine = [c for c in commands if f"/{name}/seed" in c]
        assert mine, name
        for command in mine:
            for param, value in PARAM_SETS[name].items():
                assert f"--{param.replace('_', '-')} {value} " in command, (name, param, command)
            assert "--no-stop" not in command  # compare.stop: true
    pick = [c for c in commands if "FetchPickAndPlace-v4" in c]
    assert pick and all("--epochs 50" in c for c in pick)
    # A config makes the figures of the experiments it has, no others, and its report shows their sections.
    assert "plot-param-sets" in out and "plot-reached" in out
    for absent in ("plot-tau-sweep", "plot-polyak-gamma", "plot-all-params", "plot-ga-progress"):
        assert absent not in out, absent
    assert "--parts compare " in out


def test_the_push_ga_random_search_trains_as_many_as_a_ga_run_from_a_stream_of_its_own(tmp_path):
    """config/push_ga.yaml: random search matched to the polyak/gamma GA searches polyak and gamma
    only, plans as many trainings as one GA run (16), and draws none of the GA's genomes."""
    from gaher.ga import planned_trainings

    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "--cores", "1", "--configfile", "config/push_ga.yaml", "--until", "ga_init")
    assert result.returncode == 0, result.stderr[-3000:]
    ga_dir = wf / "results/push_ga/ga"
    ga = json.loads((ga_dir / "polyak_gamma/FetchPush-v4/ga0/gen000.json").read_text())
    random = json.loads((ga_dir / "random/FetchPush-v4/ga0/gen000.json").read_text())
    assert random["config"]["searched"] == ga["config"]["searched"] == ["polyak", "gamma"]
    assert len(random["individuals"]) == planned_trainings(ga["config"]) == 6 + 5 + 5
    assert random["config"]["generations"] == 1 and random["config"]["rng_stream"] == 1
    for field in ("bounds", "fixed", "train", "train_seed", "decoding"):
        assert random["config"][field] == ga["config"][field], field
    ga_bits = {ind["bits"] for ind in ga["individuals"]}
    assert not ga_bits & {ind["bits"] for ind in random["individuals"]}


@pytest.mark.parametrize(("overlay", "message"), [
    # The held-out comparison refuses a seed that a GA run or the random search trained on.
    ("compare: {seeds: [0, 100, 101]}", "compare.seeds and ga.train_seed must be disjoint: seed 0"),
    # Random search matched to a GA takes that GA's settings, none of its own.
    ("random_search: {ga: {population_size: 24}}", "random_search.ga must be {} with random_search.match"),
])
def test_the_push_ga_config_refuses_what_would_break_its_comparison(tmp_path, overlay, message):
    wf = copy_workflow(tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_text(overlay + "\n")
    result = _snakemake(wf, "-n", "--cores", "1", "--configfile", "config/push_ga.yaml", str(bad))
    assert result.returncode != 0
    out = result.stdout + result.stderr
    assert message in out, out[-3000:]


def test_the_tournament_arms_plan_the_same_trainings_from_streams_of_their_own(tmp_path):
    """config/tournament/: every arm plans 21 trainings per run (a seed's training counts one), the
    random and TPE arms draw none of the paper's GA's generation 0, and seeds3 trains on 3 seeds."""
    from gaher.ga import planned_trainings

    wf = copy_workflow(tmp_path)
    gen0 = {}
    for arm in ("paper_ga", "seeds3", "random", "tpe"):
        result = _snakemake(wf, "--cores", "1", "--configfile", f"config/tournament/{arm}.yaml", "--until", "ga_init")
        assert result.returncode == 0, result.stderr[-3000:]
        experiment = "random" if arm == "random" else "all"
        for ga_seed in range(5):
            data = json.loads((wf / f"results/tournament/{arm}/ga/{experiment}/FetchReach-v4/ga{ga_seed}/gen000.json")
                              .read_text())
            assert planned_trainings(data["config"]) == 21, arm
            assert data["config"]["train"]["epochs"] == 15 and data["config"]["bounds"]["q_lr"] == [0.0, 0.1]
            gen0[arm, ga_seed] = {ind["bits"] for ind in data["individuals"]}
        if arm == "seeds3":
            assert data["config"]["train_seeds"] == [0, 1, 2] and data["config"]["fitness"] == "mean_epochs"
    for ga_seed in range(5):
        for arm in ("random", "tpe"):
            assert not gen0[arm, ga_seed] & gen0["paper_ga", ga_seed], (arm, ga_seed)


def test_the_push_ga_figure_2_draws_random_search_beside_the_ga(tmp_path):
    wf = copy_workflow(tmp_path)
    result = _snakemake(wf, "results/push_ga/figures/polyak_gamma_epochs.png", "-n", "-p", "--cores", "1",
                        "--configfile", "config/push_ga.yaml")
    assert result.returncode == 0, result.stderr[-3000:]
    command = next(line for line in result.stdout.splitlines() if "plot-polyak-gamma" in line)
    assert "--control random" in command
    assert "--scheme=polyak_gamma=generational --scheme=random=random" in command  # the figure's labels: GA, random
    tiny = _snakemake(wf, "results/tiny/figures/polyak_gamma_epochs.png", "-n", "-p", "--cores", "1",
                      "--configfile", "tests/data/tiny_config.yaml")
    assert "plot-polyak-gamma" in tiny.stdout and "--control" not in tiny.stdout


def test_the_tpe_arms_labelling_commands_are_told_its_search_is_tpe(tmp_path):
    """config/tournament/tpe.yaml searches experiment `all` with TPE: every analysis command that
    labels it gets --scheme=all=tpe, so its tables, figures and report say TPE, not GA."""
    wf = copy_workflow(tmp_path)
    arm = "results/tournament/tpe"
    result = _snakemake(wf, f"{arm}/paper/numbers.tex", f"{arm}/figures/all_params_epochs.png",
                        f"{arm}/figures/param_sets_epochs.png", f"{arm}/figures/ga_progress.png",
                        f"{arm}/figures/reached_share.png", f"{arm}/tables/table_params.md",
                        f"{arm}/tables/table_search.md", f"{arm}/tables/table_paired.md", "-n", "-p", "--cores", "1",
                        "--configfile", "config/tournament/tpe.yaml")
    assert result.returncode == 0, result.stderr[-3000:]
    labelling = ("table-params", "table-epochs", "table-search", "table-paired", "numbers", "plot-all-params",
                 "plot-param-sets", "plot-ga-progress", "plot-reached")
    commands = {name: [line for line in result.stdout.splitlines() if f"gaher analysis {name} " in line]
                for name in labelling}
    for name, lines in commands.items():
        assert len(lines) == 1 and "--scheme=all=tpe" in lines[0], (name, lines)


@pytest.mark.parametrize("figure", ["polyak_gamma", "all_params", "param_sets"])
def test_the_report_captions_of_the_comparison_figures_name_each_search_as_the_figures_do(figure):
    """curves.rst, as `snakemake --report` renders it (jinja2, the job's params): the TPE arm's
    Fig. 4 caption says TPE, never GA (common.smk's search_names() gives the rule these names; the
    end-to-end test reads the GA's in a built report)."""
    import jinja2

    from gaher.analysis.tables import search_name

    searches = {experiment: search_name(experiment, {"all": "tpe"}) for experiment in ("polyak_gamma", "all")}
    snakemake = {"wildcards": {"figure": figure}, "params": {"searches": searches},
                 "config": {"analysis": {"confidence": 0.95}, "scale_note": "hand-made"}}
    template = (REPO / "workflow/report/curves.rst").read_text()
    caption = jinja2.Environment(undefined=jinja2.StrictUndefined).from_string(template).render(snakemake=snakemake)
    expected = {"polyak_gamma": "Paper Figs. 2-3: GA over polyak and gamma, (a) each GA run's best",
                "all_params": "Paper Fig. 4: TPE over all six parameters, original vs TPE-found per task",
                "param_sets": "the paper's Table 1, the sets its searches found"}[figure]
    assert expected in caption and caption.endswith("hand-made.")
    assert "GA" not in caption or figure == "polyak_gamma", caption


def test_the_held_out_seeds_must_miss_every_train_seed(tmp_path):
    wf = copy_workflow(tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_text("compare: {seeds: [100, 2]}\n")
    result = _snakemake(wf, "-n", "--cores", "1", "--configfile", "config/tournament/seeds3.yaml", str(bad))
    assert result.returncode != 0
    assert "compare.seeds and ga_all.ga.train_seeds must be disjoint: seed 2" in result.stdout + result.stderr


# ---------------------------------------------------------------- end to end (trains, minutes)


def test_a_rerun_schedules_the_trainings_it_interrupted_before_new_ones(tmp_path):
    """Every training rule gives a job whose checkpoint exists priority 1 and its siblings none
    (common.smk's resume_first), so Snakemake resumes interrupted trainings first."""
    from gaher.layout import checkpoint_file

    wf = copy_workflow(tmp_path)
    interrupted = {
        "tau_sweep_train": "runs/tau_sweep/FetchReach-v4/polyak0.50/seed1",
        "compare_train_param_set": "runs/compare/FetchReach-v4/original/seed1",
        "compare_train_ga": "runs/compare/FetchReach-v4/all-ga0/seed1",
        "ga_evaluate": "ga/polyak_gamma/FetchReach-v4/ga0/runs/gen000/ind001",
        "ga_evaluate_seed": "ga/all/FetchReach-v4/ga0/runs/gen000/ind002/seed3",
    }
    for run in interrupted.values():
        path = wf / "results/tiny" / checkpoint_file(run)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(b"")
    args = ("--configfile", "tests/data/tiny_config.yaml", "tests/data/tiny_search_schemes.yaml")
    result = _snakemake(wf, "-n", "--cores", "2", *args)
    assert result.returncode == 0, (result.stdout + result.stderr)[-3000:]
    trainings = {}  # (rule, run directory) -> whether the job has priority 1
    for block in re.split(r"^(?=rule \w+:$)", result.stdout, flags=re.M):
        job = re.match(r"rule (\w+):\n(?:    input: .*\n)?    output: results/tiny/(\S+?)/[^/\s]+[,\n]", block)
        if job and job[1] in TRAINING_RULES:
            trainings[(job[1], job[2])] = bool(re.search(r"^    priority: 1$", block, flags=re.M))
    assert set(interrupted.items()) <= set(trainings) and len(trainings) > len(interrupted)
    assert {job for job, first in trainings.items() if first} == set(interrupted.items())


def _check_ga_run(results: Path, experiment: str, task: str, ga_seed: int, generations: int, population: int):
    ga_dir = results / "ga" / experiment / task / f"ga{ga_seed}"
    assert json.loads((ga_dir / "config.json").read_text())["seed"] == ga_seed
    trained = 0
    for g in range(generations):
        pop = json.loads((ga_dir / f"gen{g:03d}.json").read_text())
        assessed = json.loads((ga_dir / f"gen{g:03d}.assessed.json").read_text())
        assert pop["generation"] == assessed["generation"] == g
        assert len(pop["individuals"]) == population
        for ind in pop["individuals"]:
            run = ga_dir / "runs" / f"gen{g:03d}" / f"ind{ind['index']:03d}"
            record = json.loads((run / "run.json").read_text())
            if ind["evaluation"] == "train":
                trained += 1
                assert record["status"] in ("ok", "diverged"), record
                assert (run / "progress.csv").read_text().startswith("epoch,")
            else:
                assert record["status"] == "cached"
                assert not (run / "progress.csv").exists()
        job_logs = list((results / "logs" / "ga" / experiment / task / f"ga{ga_seed}").glob(f"runs/gen{g:03d}/*.log"))
        assert len(job_logs) == population, f"generation {g}: {len(job_logs)} job logs for {population} individuals"
    assert trained >= population, "generation 0 trains every individual"
    best = json.loads((ga_dir / "best.json").read_text())
    assert set(best["params"]) == {"polyak", "gamma", "q_lr", "pi_lr", "random_eps", "noise_eps"}


@pytest.mark.slow
def test_tiny_config_end_to_end(tmp_path):
    wf = copy_workflow(tmp_path)
    start = time.monotonic()
    result = _snakemake(wf, "--cores", "2", "--configfile", "tests/data/tiny_config.yaml")
    elapsed = time.monotonic() - start
    assert result.returncode == 0, (result.stdout + result.stderr)[-5000:]
    cfg = _tiny()
    results = wf / cfg["results_dir"]
    ga = cfg["ga"]
    for experiment, block in (("polyak_gamma", "ga_polyak_gamma"), ("all", "ga_all")):
        for run in cfg[block]["runs"]:
            for ga_seed in run["ga_seeds"]:
                _check_ga_run(results, experiment, run["task"], ga_seed, ga["generations"], ga["population_size"])
    sweep = cfg["tau_sweep"]
    for task in sweep["tasks"]:
        for polyak in sweep["polyaks"]:
            for seed in sweep["seeds"]:
                run = results / "runs" / "tau_sweep" / task / f"polyak{polyak:.2f}" / f"seed{seed}"
                record = json.loads((run / "run.json").read_text())
                assert record["config"]["polyak"] == pytest.approx(polyak)
                assert record["epochs_run"] == cfg["train"]["epochs"], "the sweep trains every epoch"
                assert (results / "benchmarks" / run.relative_to(results)).with_suffix(".tsv").exists()
    variants = ["original", "polyak_gamma-ga0", "all-ga0"]
    for variant in variants:
        for seed in cfg["compare"]["seeds"]:
            run = results / "runs" / "compare" / "FetchReach-v4" / variant / f"seed{seed}"
            record = json.loads((run / "run.json").read_text())
            assert record["config"]["seed"] == seed
            assert record["epochs_run"] == cfg["train"]["epochs"]
            assert (run / "progress.csv").exists()
    best = json.loads((results / "ga" / "all" / "FetchReach-v4" / "ga0" / "best.json").read_text())
    compare_dir = results / "runs" / "compare" / "FetchReach-v4"
    trained = json.loads((compare_dir / "all-ga0" / "seed1" / "run.json").read_text())
    for name, value in best["params"].items():
        assert trained["config"][name] == pytest.approx(value), name
    # A second run has nothing to do.
    again = _snakemake(wf, "-n", "--cores", "2", "--configfile", "tests/data/tiny_config.yaml")
    assert again.returncode == 0
    assert "Nothing to be done" in again.stdout + again.stderr, (again.stdout + again.stderr)[-3000:]
    # raw_logs_only: the raw logs are plain inputs; forcing every job re-runs only the analysis.
    raw = _snakemake(wf, "-n", "--forceall", "--cores", "2", "--configfile", "tests/data/tiny_config.yaml",
                     "--config", "raw_logs_only=True")
    assert raw.returncode == 0, (raw.stdout + raw.stderr)[-3000:]
    rules = set(_job_stats(raw.stdout + raw.stderr))
    assert rules and not rules & (TRAINING_RULES | {"ga_config", "ga_init", "ga_assess", "ga_breed", "ga_best"})
    # The HTML report a reviewer opens: every table and figure with its caption, grouped.
    html = wf / "report.html"
    built = _snakemake(wf, "--report", str(html), "--configfile", "tests/data/tiny_config.yaml")
    assert built.returncode == 0, (built.stdout + built.stderr)[-3000:]
    text = html.read_text(encoding="utf-8")
    items = ["table_epochs.csv", "table_params.csv", "table_paired.csv", "ga_progress.csv", "ga_best.csv",
             "param_sets_epochs.png", "tau_sweep_env_steps.png", "ga_progress.png"]
    if (results / "paper" / "report.pdf").exists():
        items.append("report.pdf")
    for item in items:
        assert f"Adding {item}" in built.stdout + built.stderr, item
    for caption in ("The epochs table", "paired against the original", "The paper's Table 1, reproduced",
                    "Each search run's best individual", "Paper Fig. 4: GA over all six parameters, original vs "
                    "GA-found", "Paper Figs. 2-3: GA over polyak and gamma, (a) each GA run's best"):
        assert caption in text, caption
    # A deleted raw log or intermediate table is seen by the next run (it is part of the default
    # target), which rebuilds it and what follows from it instead of reporting nothing to do.
    (results / "ga" / "all" / "FetchReach-v4" / "ga0" / "runs" / "gen001" / "ind000" / "run.json").unlink()
    (compare_dir / "original" / "seed1" / "run.json").unlink()
    (results / "tables" / "runs_compare.csv").unlink()
    rerun = _snakemake(wf, "-n", "--cores", "2", "--configfile", "tests/data/tiny_config.yaml")
    assert rerun.returncode == 0, (rerun.stdout + rerun.stderr)[-3000:]
    planned = _job_stats(rerun.stdout + rerun.stderr)
    assert planned.get("ga_evaluate", 0) >= 1 and planned.get("compare_train_param_set") == 1, planned
    assert planned.get("aggregate_runs", 0) >= 1 and planned.get("table_epochs") == 1, planned
    print(f"tiny workflow: {elapsed:.0f} s")


def test_tpe_and_train_seeds_run_through_the_workflow(tmp_path):
    """tiny_search_schemes.yaml: TPE's generations and the two-seed GA's per-seed trainings, as
    Snakemake schedules them, give what the GA steps promise (each seed trained with its own
    seed, the earlier seed first; TPE's candidates bred from the assessed file)."""
    wf = copy_workflow(tmp_path)
    base = wf / "results/tiny/ga"
    targets = [f"results/tiny/ga/{e}/FetchReach-v4/ga0/best.json" for e in ("polyak_gamma", "all")]
    args = ("--configfile", "tests/data/tiny_config.yaml", "tests/data/tiny_search_schemes.yaml")
    dry = _snakemake(wf, *targets, "-n", "--cores", "2", *args)
    assert dry.returncode == 0, (dry.stdout + dry.stderr)[-3000:]
    assert _job_stats(dry.stdout)["ga_evaluate_seed"] == 2 * (3 + 3) and _job_stats(dry.stdout)["ga_evaluate"] == 3 + 3
    result = _snakemake(wf, *targets, "--cores", "2", *args)
    assert result.returncode == 0, (result.stdout + result.stderr)[-5000:]
    tpe = json.loads((base / "polyak_gamma/FetchReach-v4/ga0/gen001.json").read_text())
    assert tpe["config"]["scheme"] == "tpe" and {i["origin"] for i in tpe["individuals"]} == {"tpe"}
    for generation in (0, 1):
        assessed = json.loads((base / f"all/FetchReach-v4/ga0/gen{generation:03d}.assessed.json").read_text())
        for ind in assessed["individuals"]:
            assert ind["key"].endswith("|seeds=2,3")
            if ind["evaluation"] != "train":
                continue
            assert [s["seed"] for s in ind["seeds"]] == [2, 3]
            for entry in (e for e in ind["seeds"] if e["status"] != "raced"):
                record = json.loads((wf / entry["run"] / "run.json").read_text())
                assert record["config"]["seed"] == entry["seed"]
    best = json.loads((base / "all/FetchReach-v4/ga0/best.json").read_text())
    assert "mean_epochs" in best and best["trainings"] >= 3 * 2


# ---------------------------------------------------------------- interruption


def _finished_outputs(output: str) -> list[str]:
    """Output files of the jobs Snakemake reported finished (its own bookkeeping is then done)."""
    outputs: dict[str, list[str]] = {}
    rule = None
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", output):
        head = re.match(r"(?:local)?rule (\w+):", block)
        if not head:
            continue
        rule = head[1]
        job = re.search(r"^\s+jobid: (\d+)", block, flags=re.M)
        out = re.search(r"^\s+output: (.+)$", block, flags=re.M)
        if job and out and rule in TRAINING_RULES:
            outputs[job[1]] = [p.strip() for p in out[1].split(",")]
    done = re.findall(r"Finished jobid: (\d+)", output)
    return [path for jobid in done for path in outputs.get(jobid, []) if path.endswith("run.json")]


def _snapshot(wf: Path, paths: list[str]) -> dict[str, tuple[int, str]]:
    return {p: ((wf / p).stat().st_mtime_ns, (wf / p).read_text()) for p in paths}


def _training_processes(wf: Path) -> list[tuple[int, str]]:
    """(pid, command line) of `gaher ga evaluate` processes that train (not cache hits) in wf."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            argv = (proc / "cmdline").read_bytes().split(b"\0")
            cwd = os.readlink(proc / "cwd")
        except OSError:
            continue
        args = [a.decode() for a in argv if a]
        if cwd != str(wf) or "evaluate" not in args or not any(a.endswith("gaher") for a in args[:2]):
            continue
        population = json.loads((wf / args[args.index("--population") + 1]).read_text())
        if population["individuals"][int(args[args.index("--index") + 1])]["evaluation"] == "train":
            found.append((int(proc.name), " ".join(args)))
    return found


def _default_sigint() -> None:
    """A test runner started in the background (CI) inherits SIGINT as ignored, and so would
    Snakemake, which then never sees the interruption: restore the default in the child."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _run_and_disturb(args: list[str], wf: Path, log: Path, disturb) -> int:
    """Start snakemake with its output in ``log``, call ``disturb(proc)``; return the exit code."""
    with log.open("w") as out:
        proc = subprocess.Popen(args, cwd=wf, env=_env(), stdout=out, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, preexec_fn=_default_sigint)
        try:
            disturb(proc)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    return proc.returncode


def _wait(predicate, timeout: float, what: str, proc: subprocess.Popen | None = None):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        if proc is not None and proc.poll() is not None:
            raise AssertionError(f"snakemake ended (rc {proc.returncode}) before {what}")
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.mark.slow
def test_interrupted_run_resumes_without_redoing_finished_jobs(tmp_path):
    wf = copy_workflow(tmp_path)
    cfg = _tiny()
    results = cfg["results_dir"]
    # One GA run is enough to interrupt in the middle of a generation.
    target = f"{results}/ga/polyak_gamma/FetchReach-v4/ga0/best.json"
    # The target goes first: --configfile takes every argument after it.
    args = [SNAKEMAKE, target, "--cores", "2", "--configfile", "tests/data/tiny_config.yaml"]
    log1 = tmp_path / "first.log"

    # 1. SIGINT (Ctrl-C) once a training has finished.
    def interrupt(proc: subprocess.Popen) -> None:
        _wait(lambda: _finished_outputs(log1.read_text()), 300, "a finished training", proc)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=120)

    returncode = _run_and_disturb(args, wf, log1, interrupt)
    first = log1.read_text()
    assert returncode != 0, first[-3000:]
    finished = _finished_outputs(first)
    before = _snapshot(wf, finished)
    for path in (wf / results).rglob("run.json"):
        json.loads(path.read_text())  # written atomically: never half a file

    # 2. Resume, and kill -9 a training job: Snakemake reports it with its log.
    log2 = tmp_path / "second.log"
    killed: list[str] = []

    def kill_a_training(proc: subprocess.Popen) -> None:
        pid, cmdline = _wait(lambda: _training_processes(wf)[:1], 300, "a training job", proc)[0]
        killed.append(cmdline)
        os.kill(pid, signal.SIGKILL)
        proc.wait(timeout=300)

    returncode = _run_and_disturb(args, wf, log2, kill_a_training)
    second = log2.read_text()
    assert returncode != 0, second[-3000:]
    cmdline = killed[0]
    run_dir = cmdline.split("--out ", 1)[1].split()[0]
    killed_log = run_dir.replace(f"{results}/", f"{results}/logs/", 1) + ".log"
    assert "Error in rule ga_evaluate" in second
    assert killed_log in second, second[-3000:]

    # 3. Resume to the end: the jobs finished before the interruption were not re-run.
    result = subprocess.run(args, cwd=wf, env=_env(), capture_output=True, text=True, timeout=900,
                            stdin=subprocess.DEVNULL)
    assert result.returncode == 0, (result.stdout + result.stderr)[-5000:]
    assert _snapshot(wf, finished) == before
    assert json.loads((wf / run_dir / "run.json").read_text())["status"] in ("ok", "diverged")
    assert (wf / target).exists()


_RESUME_OVERLAY = """\
results_dir: results/resume
train: {epochs: 4, n_cycles: 6, n_batches: 20}
tau_sweep: {enabled: false, tasks: [], polyaks: [0.95], seeds: [100], train: {}}
ga_polyak_gamma: {enabled: false, runs: [], ga: {}}
ga_all: {enabled: false, runs: [], ga: {}}
random_search: {enabled: false, runs: [], ga: {}}
compare: {enabled: true, tasks: [FetchReach-v4], seeds: [100], param_sets: [original], stop: false,
          per_task: {}, train: {}}
"""


@pytest.mark.slow
def test_a_killed_training_resumes_from_its_checkpoint_to_the_uninterrupted_tables(tmp_path):
    """kill -9 of a training after its checkpoint; the rerun resumes it (its log says so) and the
    tables equal those of a workflow that was never interrupted."""
    from gaher.checkpoint import CheckpointError, load

    results: dict[str, Path] = {}
    for name in ("whole", "killed"):
        wf = copy_workflow(tmp_path / name)
        (wf / "resume.yaml").write_text(_RESUME_OVERLAY)
        args = [SNAKEMAKE, "--cores", "1", "--configfile", "tests/data/tiny_config.yaml", "resume.yaml"]
        run = "results/resume/runs/compare/FetchReach-v4/original/seed100"
        checkpoint = wf / "results/resume/checkpoints/runs/compare/FetchReach-v4/original/seed100.npz"
        if name == "killed":
            def after_epoch_2(path=checkpoint):
                try:
                    return path.exists() and load(path).meta["progress"]["epoch"] >= 2
                except CheckpointError:
                    return False

            def kill_the_training(proc: subprocess.Popen, wf=wf) -> None:
                _wait(after_epoch_2, 300, "the training's checkpoint after epoch 2", proc)
                for pid in _pids_of(wf, "train"):
                    os.kill(pid, signal.SIGKILL)
                proc.wait(timeout=120)

            assert _run_and_disturb(args, wf, tmp_path / "killed.log", kill_the_training) != 0
            assert not (wf / run / "run.json").exists()
        result = subprocess.run(args, cwd=wf, env=_env(), capture_output=True, text=True, timeout=900,
                                stdin=subprocess.DEVNULL)
        assert result.returncode == 0, (result.stdout + result.stderr)[-5000:]
        log = (wf / "results/resume/logs/runs/compare/FetchReach-v4/original/seed100.log").read_text()
        assert ("resumed from" in log) == (name == "killed"), log
        assert not checkpoint.exists()
        results[name] = wf / "results/resume/tables"
    tables = sorted(p.name for p in results["whole"].glob("*.csv"))
    assert "table_epochs.csv" in tables
    for table in tables:
        if "wall" not in table:
            assert (results["killed"] / table).read_text() == (results["whole"] / table).read_text(), table


def _pids_of(wf: Path, command: str) -> list[int]:
    """PIDs of `gaher <command>` processes whose working directory is wf."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            args = [a.decode() for a in (proc / "cmdline").read_bytes().split(b"\0") if a]
            cwd = os.readlink(proc / "cwd")
        except OSError:
            continue
        if cwd == str(wf) and command in args[:3] and any(a.endswith("gaher") for a in args[:2]):
            found.append(int(proc.name))
    return found


@pytest.mark.slow
def test_a_finished_run_with_a_truncated_progress_csv_is_named_and_redone(tmp_path):
    wf = copy_workflow(tmp_path)
    (wf / "resume.yaml").write_text(_RESUME_OVERLAY.replace("epochs: 4, n_cycles: 6, n_batches: 20",
                                                            "epochs: 2, n_cycles: 1, n_batches: 2"))
    args = ("--cores", "1", "--configfile", "tests/data/tiny_config.yaml", "resume.yaml")
    assert _snakemake(wf, *args).returncode == 0
    run = wf / "results/resume/runs/compare/FetchReach-v4/original/seed100"
    whole = (run / "progress.csv").read_text()
    (run / "progress.csv").write_text(whole.splitlines()[0] + "\n")  # the header alone

    dry = _snakemake(wf, "-n", *args)
    assert "has 0 epoch row(s), " in dry.stderr and "would be redone" in dry.stderr, (dry.stdout + dry.stderr)[-3000:]
    assert (run / "run.json").exists()  # a dry run changes nothing
    again = _snakemake(wf, *args)
    assert again.returncode == 0, again.stderr[-3000:]
    assert "the run is redone" in again.stderr
    assert _job_stats(again.stdout + again.stderr).get("compare_train_param_set") == 1
    assert (run / "progress.csv").read_text().splitlines()[1:] != []
    assert len((run / "progress.csv").read_text().splitlines()) == len(whole.splitlines())

    raw = wf / "raw.yaml"
    raw.write_text("raw_logs_only: true\n")
    (run / "progress.csv").write_text(whole.splitlines()[0] + "\n")
    refused = _snakemake(wf, "-n", *args, str(raw))
    assert refused.returncode != 0 and "the raw logs are damaged" in refused.stdout + refused.stderr
