"""`gaher config`: a workflow config file checked with one line naming the file or the field."""

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _config(tmp_path: Path, text: str) -> subprocess.CompletedProcess:
    path = tmp_path / "mine.yaml"
    path.write_text(text)
    return subprocess.run([sys.executable, "-m", "gaher", "config", str(path)], cwd=REPO, capture_output=True,
                          text=True, timeout=60)


def test_a_yaml_error_names_the_file_and_line(tmp_path):
    done = _config(tmp_path, "train:\n  epochs: 3\n  hidden: [1,\n")
    assert done.returncode == 2
    assert f"{tmp_path / 'mine.yaml'}: not valid YAML: line 4" in done.stderr


@pytest.mark.parametrize(("text", "message"), [
    ("compre: {}\n", "config: unknown top-level key 'compre' (did you mean 'compare'?)"),
    ("train: {epochs: 2.0}\n", "config train.epochs = 2.0 must be an integer (write 2, not 2.0)"),
    ("compare: {param_sets: original}\n", "config compare.param_sets = 'original': 'original' is not of type"),
    ("train: {stop_at: 1.5}\n", "config train.stop_at = 1.5: 1.5 is greater than the maximum of 1"),
])
def test_a_bad_value_is_one_line_naming_the_field(tmp_path, text, message):
    done = _config(tmp_path, text)
    assert done.returncode == 2
    assert message in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("name", ["config.yaml", "paper.yaml", "hard_tasks.yaml", "reference.yaml", "push_ga.yaml"])
def test_the_shipped_configs_are_valid(name):
    done = subprocess.run([sys.executable, "-m", "gaher", "config", f"config/{name}"], cwd=REPO,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr


def test_the_schema_train_settings_are_trainconfig_fields_with_its_defaults():
    import dataclasses

    import yaml

    from gaher.config import SEARCHED_PARAMS, TrainConfig

    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    settings = schema["$defs"]["train_settings"]["properties"]
    defaults = schema["properties"]["train"]["properties"]
    fields = {f.name: f.default for f in dataclasses.fields(TrainConfig)}
    assert set(settings) == set(defaults)
    assert set(settings) <= set(fields), sorted(set(settings) - set(fields))
    for name in settings:
        expected = list(fields[name]) if isinstance(fields[name], tuple) else fields[name]
        assert defaults[name]["default"] == expected, name
    # What the workflow does not expose is set per run (task, seed, stop, the six parameters) or
    # fixed at baselines' values (the rest); a new TrainConfig field must be placed in one of these.
    per_run = {"task", "seed", "stop", *SEARCHED_PARAMS}
    fixed = {"action_l2", "clip_obs", "norm_eps", "norm_clip"}
    assert set(fields) - set(settings) == per_run | fixed


def test_the_schema_ga_settings_are_ga_config_fields_with_its_defaults_and_ranges():
    """Each GA field the schema exposes is a field of gaher.ga.config with the same default, choices
    and bounds: a value the schema admits at a bound the GA config admits too, and one past it not."""
    import yaml

    from gaher.ga import GAConfigError, load_ga_config
    from gaher.ga.config import DEFAULTS, OPTIONS

    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    settings = schema["$defs"]["ga_settings"]["properties"]
    defaults = schema["properties"]["ga"]["properties"]
    # The workflow sets seed (ga_seeds) and searched (the experiment); synthetic is gaher ga run's only.
    not_in_schema = {"seed", "searched", "synthetic"}
    assert set(settings) == (set(DEFAULTS) | set(OPTIONS)) - not_in_schema
    # Every paper field has the GA config's default; the opt-in options have none (config/README.md).
    assert set(defaults) == set(DEFAULTS) - not_in_schema
    for name, spec in defaults.items():
        assert spec["default"] == DEFAULTS[name], name
    base = {"train": {"epochs": 5}}  # what race_factor and train_seeds need
    for name, spec in settings.items():
        for value in spec.get("enum", []):
            extra = {"fine_test_cycles": 2} if value == "env_steps" else {}
            extra |= {"train_seeds": [1]} if value == "mean_epochs" else {}
            extra |= {"train_seed": 0} if name == "train_seeds" else {}
            load_ga_config({**base, name: value, **extra})
        for bound, step in (("minimum", -1), ("maximum", 1)):
            if bound not in spec:
                continue
            integer = "integer" in spec["type"]
            edge, past = spec[bound], spec[bound] + step * (1 if integer else 1e-6)
            extra = {"fitness": "env_steps"} if name == "fine_test_cycles" else {}
            if name == "train_seeds":
                continue  # its bound is on the items; checked by the GA config's own tests
            load_ga_config({**base, **extra, name: edge})
            with pytest.raises(GAConfigError, match=name):
                load_ga_config({**base, **extra, name: past})


def _leaves(tree: dict, prefix: str = "") -> dict[str, object]:
    """{'train.epochs': 8, ...}: every non-mapping (or empty-mapping) value by its dotted path."""
    out: dict[str, object] = {}
    for key, value in tree.items():
        path = f"{prefix}{key}"
        out.update(_leaves(value, f"{path}.") if isinstance(value, dict) and value else {path: value})
    return out


def test_the_default_and_paper_configs_write_no_schema_default_again():
    """The schema holds each default once: config.yaml sets only what the local scale changes, and
    paper.yaml only what the paper changes plus the keys config.yaml sets (merged key by key; that
    it restates them all is test_workflow.py's test_other_configs_restate_every_key_of_the_default)."""
    import yaml
    from snakemake.utils import validate

    defaults: dict = {}
    validate(defaults, str(REPO / "workflow" / "schemas" / "config.schema.yaml"))
    default = _leaves(defaults)
    local = _leaves(yaml.safe_load((REPO / "config" / "config.yaml").read_text()))
    paper = _leaves(yaml.safe_load((REPO / "config" / "paper.yaml").read_text()))
    assert not [k for k, v in local.items() if k in default and default[k] == v], "config.yaml restates defaults"
    assert not [k for k, v in paper.items() if k not in local and k in default and default[k] == v], \
        "paper.yaml restates defaults config.yaml does not change"


def test_show_prints_the_merged_config_with_every_default():
    import yaml

    done = subprocess.run([sys.executable, "-m", "gaher", "config", "--show", "config/paper.yaml"], cwd=REPO,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    shown = yaml.safe_load(done.stdout)
    assert shown["train"]["epochs"] == 50 and shown["train"]["stop_at"] == 0.85  # paper.yaml's, the default
    assert shown["ga"]["population_size"] == 30 and shown["ga"]["mutation_rate"] == 0.1
    assert shown["tau_sweep"]["seeds"] == [100, 101, 102] and shown["random_search"]["enabled"] is False


def test_the_interruption_docs_say_what_to_do_after_snakemake_died():
    # A kill -9, SIGHUP or OOM kill of Snakemake leaves orphaned jobs and a lock; "run the same
    # command again" alone is not enough (the cluster-path issue, fault 8).
    workflow = (REPO / "docs" / "workflow.md").read_text()
    readme = (REPO / "README.md").read_text()
    for text in (workflow, readme):
        assert "snakemake --unlock" in text and "orphan" in text
    assert "SIGHUP" in workflow and "OOM" in workflow
    assert "one Snakemake command per checkout at a time" in readme.replace("\n", " ")


def test_the_docs_stop_only_this_checkouts_orphaned_jobs():
    # A bare `pkill -f "gaher train"` would stop every checkout's and pipeline's trainings.
    text = (REPO / "docs" / "workflow.md").read_text().replace("\n", " ")
    assert 'pkill -f ...' not in text
    assert "Stop only this checkout's jobs" in text and "/proc/PID/cwd" in text


def test_results_dir_naming_a_file_is_one_line_from_gaher_config(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("")
    config = tmp_path / "c.yaml"
    config.write_text("results_dir: afile\n")
    done = subprocess.run([sys.executable, "-m", "gaher", "config", str(config),
                           "--base", str(REPO / "config" / "config.yaml"),
                           "--schema", str(REPO / "workflow" / "schemas" / "config.schema.yaml")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "gaher config: error: config results_dir = 'afile': exists and is not a directory; "
        "name a directory (it is created if missing)"]


STUDY_CONFIGS = ["config.yaml", "paper.yaml", "hard_tasks.yaml", "push_ga.yaml", "ga_study/plain.yaml",
                 "ga_study/plain.yaml ga_study/race.yaml", "ga_study/plain.yaml ga_study/fine.yaml"]
"""Every shipped config that trains, as its --configfile list (the GA study's race and fine arms are
overlays of plain; the other overlays only regenerate from raw logs or narrow these)."""


def _trained(config: dict) -> set[tuple[str, int, int]]:
    """(task, workers, epochs) of every kind of training the merged config plans."""
    from gaher.config import TrainConfig

    def settings(*blocks: dict) -> tuple[int, int, int]:
        merged = dict(config["train"])
        for block in blocks:
            merged.update(block)
        cycles = merged.get("n_cycles")
        return merged["workers"], merged["epochs"], cycles

    planned = set()
    ga_tasks = set()
    for block in ("ga_polyak_gamma", "ga_all", "random_search"):
        if config[block]["enabled"]:
            for run in config[block]["runs"]:
                ga_tasks.add(run["task"])
                planned.add((run["task"], *settings(config["ga"].get("train", {}),
                                                    config[block]["ga"].get("train", {}))))
    if config["tau_sweep"]["enabled"]:
        planned |= {(t, *settings(config["tau_sweep"]["train"])) for t in config["tau_sweep"]["tasks"]}
    if config["compare"]["enabled"]:
        for task in config["compare"]["tasks"] or sorted(ga_tasks):
            own = config["compare"]["per_task"].get(task, {}).get("train", {})
            planned.add((task, *settings(config["compare"]["train"], own)))
    out = set()
    for task, workers, epochs, cycles in planned:
        cycles = TrainConfig(task=task, n_cycles=cycles).cycles_per_epoch
        out.add((task, workers, epochs * cycles * workers))  # rollouts per worker: x rollout_batch_size below
    return out


@pytest.mark.parametrize("name", STUDY_CONFIGS)
def test_each_shipped_memory_request_lies_above_the_measured_peak_of_what_it_trains(name):
    """resources.train(.per_task) mem_mb >= 1.25 x (peak RSS at the start, bench/results/peak_rss.csv,
    + the replay buffer of the longest run), for every task and worker count the config trains."""
    import csv

    from gaher.workflow_config import merged

    with open(REPO / "bench" / "results" / "peak_rss.csv", newline="") as handle:
        peaks = {(r["task"], int(r["workers"])): r for r in csv.DictReader(handle)}
    from snakemake.utils import validate

    config = merged([REPO / "config" / "config.yaml", *(REPO / "config" / part for part in name.split())])
    validate(config, str(REPO / "workflow" / "schemas" / "config.schema.yaml"))  # the defaults, as the workflow
    resources = config["resources"]
    for task, workers, worker_cycles in sorted(_trained(config)):
        assert (task, workers) in peaks, f"{name}: no measured peak for {task} with {workers} workers " \
            f"(python bench/peak_rss.py --tasks {task} --workers {workers})"
        peak = peaks[(task, workers)]
        episodes = worker_cycles * config["train"]["rollout_batch_size"]
        need = 1.25 * (float(peak["peak_mb"]) + episodes * float(peak["buffer_kb_per_episode"]) / 1000)
        request = resources.get("train_per_task", {}).get(task, {}).get("mem_mb", resources["train"]["mem_mb"])
        assert request >= need, f"{name}: {task} x {workers} workers asks {request} MB, needs {need:.0f}"


def test_the_two_readme_commands_are_make_targets_and_ci_runs_the_test_one():
    readme = (REPO / "README.md").read_text()
    assert "make run " in readme and "make test " in readme
    for target, command in (("run", "snakemake --cores 2"), ("test", "pytest")):
        done = subprocess.run(["make", "--no-print-directory", "-n", "-W", "pyproject.toml", target], cwd=REPO,
                              capture_output=True,
                              text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        lines = done.stdout.splitlines()
        assert any("pip install --quiet torch==2.13.0" in line for line in lines)  # the set-up first
        assert lines[-1].endswith(command), lines[-1]
    assert "make test" in (REPO / ".ci" / "run").read_text()


@pytest.mark.parametrize("match", [None, "all"])
def test_random_search_beside_a_ga_with_its_own_operators_breeds_nothing_and_drops_them(match):
    from gaher.workflow_config import check_workflow, merged

    config = merged([REPO / "config" / "config.yaml"])
    config["ga"]["operators"] = {"selection": {"name": "tournament", "size": 2}}
    config["random_search"] = {"enabled": True, "match": match, "runs": [{"task": "FetchReach-v4", "ga_seeds": [0]}]}
    plan = check_workflow(config, REPO / "workflow" / "schemas" / "config.schema.yaml")
    configs = {key[0]: cfg for key, cfg in plan.ga_configs.items()}
    assert configs["all"]["operators"] == {"selection": {"name": "tournament", "size": 2}}
    assert configs["random"]["scheme"] == "random" and "operators" not in configs["random"]
