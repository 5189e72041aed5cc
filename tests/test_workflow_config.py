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


@pytest.mark.parametrize("name", ["config.yaml", "paper.yaml", "hard_tasks.yaml", "reference.yaml"])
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


def test_the_interruption_docs_say_what_to_do_after_snakemake_died():
    # A kill -9, SIGHUP or OOM kill of Snakemake leaves orphaned jobs and a lock; "run the same
    # command again" alone is not enough (the cluster-path issue, fault 8).
    workflow = (REPO / "docs" / "workflow.md").read_text()
    readme = (REPO / "README.md").read_text()
    for text in (workflow, readme):
        assert "snakemake --unlock" in text and "orphan" in text
    assert "SIGHUP" in workflow and "OOM" in workflow
    assert "one Snakemake command per checkout at a time" in readme.replace("\n", " ")
