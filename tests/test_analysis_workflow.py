"""`snakemake --configfile config/reference.yaml` on a fake tree of raw logs: every figure and
table comes out, and no training job is in the DAG."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest
import yaml
from data.analysis.fake_logs import SNAKEMAKE, workflow_paths, write_fake_tree
from data.workflow_copy import REPO, copy_workflow

ANALYSIS_RULES = {"aggregate_runs", "aggregate_ga", "summarise_curves", "table_params", "table_epochs",
                  "table_search", "table_paired", "plot_reached", "plot_curves", "plot_ga_progress", "paper_numbers",
                  "paper_pdf", "study_table", "plot_study", "study_tests",
                  "all"}
FIGURES = [f"figures/{name}.{ext}" for name in ("tau_sweep_epochs", "tau_sweep_env_steps", "polyak_gamma_epochs",
                                                "polyak_gamma_env_steps", "all_params_epochs",
                                                "all_params_env_steps", "param_sets_epochs",
                                                "param_sets_env_steps", "ga_progress") for ext in ("pdf", "png")]
TABLES = [f"tables/{name}.{ext}" for name in ("table_params", "table_epochs", "table_search")
          for ext in ("csv", "md", "tex")]
LATEX = shutil.which("latexmk") is not None and shutil.which("pdflatex") is not None


def snakemake(cwd, *args: str) -> str:
    proc = subprocess.run([SNAKEMAKE, "--cores", "2", *args], cwd=cwd, capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout + proc.stderr


def job_counts(output: str) -> dict[str, int]:
    """The 'Job stats' table Snakemake prints: rule -> number of jobs."""
    table = output.split("Job stats:", 1)[1].split("total", 1)[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", table, re.MULTILINE)}


def test_reference_config_regenerates_everything_from_raw_logs(tmp_path):
    wf = copy_workflow(tmp_path / "wf")
    # A space in the results directory: every analysis command must quote its paths.
    results = tmp_path / "reference results"
    override = tmp_path / "fake.yaml"
    override.write_text(f"results_dir: {results}\nanalysis: {{bootstrap_resamples: 200}}\n")
    reference = wf / "config/reference.yaml"
    write_fake_tree(workflow_paths([wf / "config/config.yaml", reference, override], tmp_path, wf))

    planned = job_counts(snakemake(wf, "-n", "--configfile", str(reference), str(override)))
    assert set(planned) <= ANALYSIS_RULES, f"a non-analysis job is planned: {sorted(set(planned) - ANALYSIS_RULES)}"
    assert ("paper_pdf" in planned) == LATEX

    snakemake(wf, "--configfile", str(reference), str(override))
    for rel in [*FIGURES, *TABLES, "paper/numbers.tex"]:
        assert (results / rel).stat().st_size > 0, rel
    for rel in FIGURES:
        magic = b"%PDF-" if rel.endswith(".pdf") else b"\x89PNG"
        assert (results / rel).read_bytes().startswith(magic), rel
    if LATEX:
        assert (results / "paper/report.pdf").read_bytes().startswith(b"%PDF-")
    else:
        assert not (results / "paper/report.pdf").exists()
    epochs = (results / "tables/table_epochs.md").read_text()
    assert "original (baselines)" in epochs and "GA over all six" in epochs
    assert "paper's Table 1 (GA-found)" in epochs

    report = tmp_path / "report.html"
    snakemake(wf, "--configfile", str(reference), str(override), "--report", str(report))
    assert report.stat().st_size > 0


def test_the_hard_task_study_regenerates_from_its_committed_raw_logs(tmp_path):
    """config/hard_tasks_logs.yaml over the real raw logs of results/hard (a copy): analysis jobs
    only, and every table and figure comes out."""
    wf = copy_workflow(tmp_path / "wf")
    results = tmp_path / "hard results"
    shutil.copytree(REPO / "results" / "hard" / "runs", results / "runs")
    override = tmp_path / "here.yaml"
    override.write_text(f"results_dir: {results}\nanalysis: {{bootstrap_resamples: 200}}\n")
    configs = [str(wf / "config/hard_tasks.yaml"), str(wf / "config/hard_tasks_logs.yaml"), str(override)]
    planned = job_counts(snakemake(wf, "-n", "--configfile", *configs))
    assert set(planned) <= ANALYSIS_RULES, f"a non-analysis job is planned: {sorted(set(planned) - ANALYSIS_RULES)}"
    snakemake(wf, "--configfile", *configs)
    for rel in [*TABLES, "figures/param_sets_epochs.png", "figures/param_sets_env_steps.png", "paper/numbers.tex"]:
        assert (results / rel).stat().st_size > 0, rel
    epochs = (results / "tables/table_epochs.md").read_text()
    assert "FetchPush-v4 | original (baselines)" in epochs and "FetchPush-v4 | paper's Table 1 (GA-found)" in epochs


@pytest.mark.parametrize(("arm", "arm_configs"), [
    ("ga_study/plain", ["ga_study/plain", "logs"]),
    ("ga_study/race", ["ga_study/plain", "ga_study/race", "logs"]),  # race and fine are overlays of plain
    ("ga_study/fine", ["ga_study/plain", "ga_study/fine", "logs"]),
    ("tournament/paper_ga", ["tournament/paper_ga", "logs"]),
    ("tournament/random", ["tournament/random", "logs"]),
    ("tournament/tpe", ["tournament/tpe", "logs"]),
    ("tournament/seeds3", ["tournament/seeds3", "logs"]),
    ("push_ga", ["push_ga", "push_ga_logs"]),  # the runs committed so far, links to results/hard followed
])
def test_each_search_arm_regenerates_its_committed_tables_from_its_raw_logs(tmp_path, arm, arm_configs):
    """A logs overlay over a copy of an arm's committed raw logs (symbolic links followed): analysis
    jobs only, and the tables the study's table is made from come out as committed, byte for byte."""
    wf = copy_workflow(tmp_path / "wf")
    committed = REPO / "results" / arm
    results = tmp_path / f"{arm.replace('/', ' ')} results"
    for raw in ("ga", "runs"):
        shutil.copytree(committed / raw, results / raw)
    override = tmp_path / "here.yaml"
    override.write_text(f"results_dir: {results}\n")
    configs = [*(str(wf / f"config/{c}.yaml") for c in arm_configs), str(override)]
    planned = job_counts(snakemake(wf, "-n", "--configfile", *configs))
    assert set(planned) <= ANALYSIS_RULES, f"a non-analysis job is planned: {sorted(set(planned) - ANALYSIS_RULES)}"
    snakemake(wf, "--configfile", *configs, "--omit-from", "paper_pdf")
    for name in ("ga_progress.csv", "ga_best.csv", "table_epochs.csv", "table_search.csv", "table_paired.csv",
                 "curve_summary_compare.csv"):
        assert (results / "tables" / name).read_bytes() == (committed / "tables" / name).read_bytes(), name
    for figure in sorted((committed / "figures").glob("*.png")):  # push_ga's: the paper's Figure 2 among them
        assert (results / "figures" / figure.name).stat().st_size > 0, figure.name


@pytest.mark.parametrize("study_dir", ["ga_study", "tournament"])
def test_a_study_table_and_figure_come_from_a_rule_over_the_arms_committed_tables(tmp_path, study_dir):
    """config/<study>/study.yaml (the GA study's arms, the tournament's): the study's table and
    figure, from the arms' committed tables only (no training, no run of its own), come out as
    committed, byte for byte."""
    wf = copy_workflow(tmp_path / "wf")
    study = yaml.safe_load((REPO / f"config/{study_dir}/study.yaml").read_text())["study"]
    arms = [{**arm, "results_dir": str(REPO / arm["results_dir"])} for arm in study["arms"]]
    results = tmp_path / "study results"
    override = tmp_path / "here.yaml"
    override.write_text(yaml.safe_dump({"results_dir": str(results), "study": {"arms": arms}}))
    configs = [str(wf / f"config/{study_dir}/study.yaml"), str(override)]
    planned = job_counts(snakemake(wf, "-n", "--configfile", *configs))
    assert planned == {"study_table": 1, "plot_study": 1, "study_tests": 1, "all": 1}
    snakemake(wf, "--configfile", *configs)
    committed = REPO / "results" / study_dir
    for name in ("study.csv", "study.md", "study.png", "study_tests.csv", "study_tests.md"):
        assert (results / name).read_bytes() == (committed / name).read_bytes(), name
    assert not (results / "tables").exists() and not (results / "figures").exists()


def test_a_study_arm_without_its_tables_is_named(tmp_path):
    wf = copy_workflow(tmp_path / "wf")
    override = tmp_path / "here.yaml"
    override.write_text(yaml.safe_dump({"results_dir": str(tmp_path / "out"), "study": {"arms": [
        {"label": "nothing", "results_dir": str(tmp_path / "no arm"), "experiment": "all"}]}}))
    proc = subprocess.run([SNAKEMAKE, "--cores", "1", "-n", "--configfile", "config/ga_study/study.yaml",
                           str(override)], cwd=wf, capture_output=True, text=True, timeout=240)
    assert proc.returncode != 0
    assert "Missing input files" in proc.stdout + proc.stderr
    assert str(tmp_path / "no arm" / "tables" / "ga_progress.csv") in proc.stdout + proc.stderr
