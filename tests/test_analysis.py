"""The analysis on small hand-made logs: every number here is computed by hand."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaher import layout
from gaher.analysis import cli, formatting, logs, metrics, numbers, statistics, tables
from gaher.atomic import write_text_atomic
from gaher.config import ORIGINAL_PARAMS
from gaher.ga.synthetic import run_synthetic
from gaher.published import PAPER_TABLE1
from gaher.records import RunRecord
from gaher.trainer import progress_csv

TASK = "FetchPush-v4"
STEPS = 500  # env steps per epoch of the hand-made runs

# variant -> seed -> per-epoch test success; epochs to 0.85 written beside each.
CURVES = {
    "original": {1: [0.1, 0.5, 0.9, 1.0],     # epoch 3
                 2: [0.0, 0.2, 0.4, 0.6]},    # never
    "all-ga0": {1: [0.9, 0.9, 1.0, 1.0],      # epoch 1
                2: [0.5, 0.86, 0.9, 1.0]},    # epoch 2
    "polyak_gamma-ga0": {1: [0.85, 0.9, 0.9, 0.9]},  # epoch 1 (>= counts)
    "polyak_gamma-ga1": {1: [0.1, 0.2, 0.3, 0.85]},  # epoch 4
}


def write_run(directory: Path, seed: int, success: list[float], params: dict[str, float],
              epochs_to_threshold: int | None, stop_at: float = 0.85) -> None:
    rows = [{"epoch": e, "env_steps": e * STEPS, "episodes": e * 10, "updates": e * 40, "wall_s": float(e),
             "test/success_rate": s, "train/success_rate": 0.0, "test/mean_Q": -1.0, "train/critic_loss": 0.1,
             "train/actor_loss": 0.1} for e, s in enumerate(success, 1)]
    write_text_atomic(directory / "progress.csv", progress_csv(rows))
    RunRecord(config={"task": TASK, "seed": seed, "epochs": len(success), "workers": 1, **params}, stop_at=stop_at,
              epochs_to_threshold=epochs_to_threshold,
              env_steps_to_threshold=None if epochs_to_threshold is None else epochs_to_threshold * STEPS,
              epochs_run=len(success)).write(directory)


def first_reach(success: list[float]) -> int | None:
    return next((e for e, s in enumerate(success, 1) if s >= 0.85), None)


@pytest.fixture
def compare_runs(tmp_path: Path) -> list[Path]:
    paths = []
    for variant, seeds in CURVES.items():
        for seed, success in seeds.items():
            params = ORIGINAL_PARAMS if variant == "original" else {**ORIGINAL_PARAMS, "polyak": 0.5}
            run = tmp_path / "runs" / "compare" / TASK / variant / f"seed{seed}"
            write_run(run, seed, success, params, first_reach(success))
            paths.append(run / "run.json")
    return paths


@pytest.fixture
def ga_dir(tmp_path: Path) -> Path:
    directory = tmp_path / "ga" / "all" / TASK / "ga0"
    run_synthetic({"population_size": 4, "generations": 2, "seed": 0, "train": {"task": TASK}}, out_dir=directory)
    return directory


# ---------------------------------------------------------------- metrics


def test_first_index_at_least_counts_equality_and_the_first_hit():
    assert metrics.first_index_at_least([0.1, 0.85, 0.9, 0.2], 0.85) == 1
    assert metrics.first_index_at_least([0.1, 0.84], 0.85) is None
    assert metrics.first_index_at_least([], 0.85) is None


def test_to_threshold_gives_epoch_and_env_steps_of_the_first_hit():
    assert metrics.to_threshold([1, 2, 3], [500, 1000, 1500], [0.2, 0.9, 1.0], 0.85) == (2, 1000)
    assert metrics.to_threshold([1, 2], [500, 1000], [0.2, 0.3], 0.85) == (None, None)


def test_reached_drops_none_and_nan():
    assert metrics.reached_values([3, None, float("nan"), 5.0]) == [3.0, 5.0]


# ---------------------------------------------------------------- statistics


def test_bootstrap_of_identical_values_has_zero_width():
    ci = statistics.bootstrap_mean_ci([2.0, 2.0, 2.0], np.random.default_rng(0))
    assert (ci.mean, ci.low, ci.high, ci.n) == (2.0, 2.0, 2.0, 3)


def test_bootstrap_two_values_fixed_seed_literal():
    # default_rng(0).integers(0, 2, size=(4, 2)) = [[1, 1], [1, 0], [0, 0], [0, 0]], so the resample
    # means of [0, 1] are 1, 0.5, 0, 0; sorted [0, 0, 0.5, 1]. Linear quantiles: 0.25 -> position
    # 0.75 -> 0; 0.75 -> position 2.25 -> 0.5 + 0.25 * 0.5 = 0.625.
    ci = statistics.bootstrap_mean_ci([0.0, 1.0], np.random.default_rng(0), n_resamples=4, confidence=0.5)
    assert (ci.mean, ci.low, ci.high, ci.n) == (0.5, 0.0, 0.625, 2)


def test_bootstrap_of_nothing_is_nan_and_seeded_streams_repeat():
    assert math.isnan(statistics.bootstrap_mean_ci([], np.random.default_rng(0)).mean)
    def ci(*keys: str) -> statistics.Interval:
        return statistics.bootstrap_mean_ci([1.0, 2.0, 7.0, 9.0], statistics.rng_for(3, *keys), n_resamples=10)

    a, b, c = ci("FetchPush-v4", "original"), ci("FetchPush-v4", "original"), ci("FetchPush-v4", "all")
    assert a == b and a != c


def test_a_bootstrap_of_three_values_or_fewer_is_their_range_and_of_four_is_not():
    # 3^-3 = 0.037 > 0.025 (the 95% interval's lower tail): the resample of three copies of the
    # smallest value lies below it, so the percentile bootstrap is [min, max]; 4^-4 = 0.004 is not.
    assert [statistics.bootstrap_is_range(n, 0.95) for n in (1, 2, 3, 4, 5)] == [True, True, True, False, False]
    assert not statistics.bootstrap_is_range(3, 0.9) and not statistics.bootstrap_is_range(0, 0.95)
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    assert statistics.bootstrap_mean_ci([4.0, 9.0, 5.0], rng) == statistics.Interval(6.0, 4.0, 9.0, 3)
    assert rng.bit_generator.state == state  # exactly the range: nothing drawn
    four = statistics.bootstrap_mean_ci([4.0, 9.0, 5.0, 6.0], rng, n_resamples=200)
    assert 4.0 < four.low < four.mean < four.high < 9.0


def test_curve_intervals_average_the_runs_present_at_each_epoch():
    curves = pd.DataFrame({"g": ["a", "a", "a"], "epoch": [1, 1, 2], "env_steps": [500, 500, 1000],
                           "success": [0.2, 0.4, 0.6]})
    out = statistics.curve_intervals(curves, ["g"], seed=0, n_resamples=50)
    assert out[["epoch", "n", "env_steps"]].values.tolist() == [[1, 2, 500.0], [2, 1, 1000.0]]
    assert out["mean"].tolist() == pytest.approx([0.3, 0.6])
    assert (out.loc[1, "low"], out.loc[1, "high"]) == (0.6, 0.6)


# ---------------------------------------------------------------- logs


def test_load_runs_reads_layout_and_recomputes_the_threshold(compare_runs):
    runs, curves = logs.load_runs(compare_runs, logs.COMPARE)
    assert len(runs) == 6 and len(curves) == 24
    row = runs.set_index(["variant", "seed"]).loc[("original", 1)]
    assert (row["method"], row["epochs_to_threshold"], row["env_steps_to_threshold"]) == ("original", 3, 1500)
    assert pd.isna(runs.set_index(["variant", "seed"]).loc[("original", 2), "epochs_to_threshold"])
    ga = runs[runs["variant"] == "polyak_gamma-ga1"].iloc[0]
    assert (ga["method"], ga["ga_seed"], ga["epochs_to_threshold"]) == ("polyak_gamma", 1, 4)


def test_load_runs_refuses_a_run_json_that_disagrees_with_its_progress(compare_runs):
    record = json.loads(compare_runs[0].read_text())
    record["epochs_to_threshold"] = 2
    compare_runs[0].write_text(json.dumps(record))
    with pytest.raises(logs.LogError, match=r"run\.json says 2"):
        logs.load_runs(compare_runs, logs.COMPARE)


@pytest.mark.parametrize(("field", "value", "named"), [
    ("seed", 7, "seed = 1"), ("task", "FetchSlide-v4", f"task = {TASK!r}"), ("polyak", 0.9, "polyak = 0.95")])
def test_load_runs_refuses_a_run_json_that_another_directory_names(compare_runs, field, value, named):
    """A run's label comes from its directory; its run.json's config must hold what the directory
    names (the task, the seed, a named parameter set's values), or the run is refused."""
    record = json.loads(compare_runs[0].read_text())
    record["config"][field] = value
    compare_runs[0].write_text(json.dumps(record))
    with pytest.raises(logs.LogError, match=re.escape(f"its directory names {named}")):
        logs.load_runs(compare_runs, logs.COMPARE)


def test_load_runs_refuses_an_error_run(compare_runs):
    record = json.loads(compare_runs[0].read_text())
    record["status"] = "error"
    compare_runs[0].write_text(json.dumps(record))
    with pytest.raises(logs.LogError, match="status 'error'"):
        logs.load_runs(compare_runs, logs.COMPARE)


def test_parse_variant():
    assert logs.parse_variant("original") == ("original", None)
    assert logs.parse_variant("polyak_gamma-ga12") == ("polyak_gamma", 12)
    with pytest.raises(logs.LogError):
        logs.parse_variant("tuned")


def test_load_ga_reads_the_population_files(ga_dir):
    progress, best = logs.load_ga(sorted(ga_dir.glob("gen*.assessed.json")), [ga_dir / "best.json"])
    record = json.loads((ga_dir / "best.json").read_text())
    assert progress["generation"].tolist() == [0, 1]
    assert progress["best_so_far"].is_monotonic_increasing
    assert progress["best_so_far"].iloc[-1] == record["fitness"]
    row = best.iloc[0]
    assert (row["experiment"], row["task"], row["ga_seed"], row["generations"]) == ("all", TASK, 0, 2)
    assert {name: row[name] for name in ORIGINAL_PARAMS} == record["params"]


def test_load_ga_counts_the_env_steps_of_trained_individuals_only(ga_dir):
    """Trained individuals count their progress.csv's last env_steps; cache hits and a run that
    diverged before its first row count nothing; synthetic fitness (the fixture) counts 0."""
    path = ga_dir / "gen001.assessed.json"
    data = json.loads(path.read_text())
    trained = [ind for ind in data["individuals"] if ind["evaluation"] == "train"]
    assert len(trained) >= 3
    expected = 0
    for k, ind in enumerate(trained):
        run = ga_dir / layout.ga_training_dir(1, ind["index"])
        if k == 0:
            ind["status"] = "diverged"  # no progress.csv
            continue
        ind["status"] = "ok"
        run.mkdir(parents=True)
        steps = 500 * (k + 1)
        (run / "progress.csv").write_text(f"epoch,env_steps\n1,{steps}\n2,{2 * steps}\n")
        if k == len(trained) - 1:
            ind["evaluation"] = "cache"  # a cache hit's copied files are not trainings
        else:
            expected += 2 * steps
    path.write_text(json.dumps(data))
    progress, _ = logs.load_ga(sorted(ga_dir.glob("gen*.assessed.json")), [ga_dir / "best.json"])
    assert progress["env_steps_trained"].tolist() == [0, expected]

    # A trained run whose progress.csv is missing is an error naming the file.
    (ga_dir / layout.ga_training_dir(1, trained[1]["index"]) / "progress.csv").unlink()
    assert expected > 0
    with pytest.raises(logs.LogError, match=r"progress\.csv"):
        logs.load_ga(sorted(ga_dir.glob("gen*.assessed.json")), [ga_dir / "best.json"])


# ---------------------------------------------------------------- tables


def test_epochs_table_means_over_the_runs_that_reached(compare_runs):
    runs, _ = logs.load_runs(compare_runs, logs.COMPARE)
    table = tables.epochs_table(runs, seed=0, n_resamples=2000)
    pooled = table[table["level"] == "method"].set_index("method")
    # original: 1 of 2 reached, at epoch 3 -> mean 3, zero-width interval.
    assert pooled.loc["original", ["runs", "reached"]].tolist() == [2, 1]
    assert pooled.loc["original", ["epochs_mean", "epochs_low", "epochs_high"]].tolist() == [3.0, 3.0, 3.0]
    assert pooled.loc["original", "env_steps_mean"] == 1500.0
    # all: epochs 1 and 2. Resample means of two values are 1, 1.5 or 2 (probabilities 1/4, 1/2,
    # 1/4), so among 2000 resamples the 2.5% and 97.5% quantiles are 1 and 2.
    assert pooled.loc["all", ["epochs_mean", "epochs_low", "epochs_high"]].tolist() == [1.5, 1.0, 2.0]
    # polyak_gamma: its two GA runs pooled, epochs 1 and 4.
    assert pooled.loc["polyak_gamma", ["ga_runs", "runs", "reached", "epochs_mean"]].tolist() == [2, 2, 2, 2.5]
    # The follow-up's FetchPush means as published (default 27.6, GA-tuned 12.6), typed from the source
    # so that a wrong constant or a swapped column fails.
    assert pooled.loc["original", "followup_epochs"] == 27.6
    assert pooled.loc["all", "followup_epochs"] == 12.6
    assert pd.isna(pooled.loc["polyak_gamma", "followup_epochs"])
    variants = table[table["level"] == "variant"].set_index("group")
    assert variants.loc["polyak_gamma-ga1", ["runs", "reached", "epochs_mean"]].tolist() == [1, 1, 4.0]
    shown = tables.epochs_display(table).set_index("Parameters")
    assert shown.loc["original (baselines)", "Reached"] == "1/2"
    assert shown.loc["original (baselines)", "Epochs to threshold"] == "3 [3, 3]"
    assert shown.loc["GA over all six", "Env steps to threshold"] == "750 [500, 1,000]"
    assert shown.loc["GA over all six", "Follow-up (epochs)"] == "12.6"


def test_params_table_puts_ours_beside_the_papers(compare_runs, ga_dir):
    runs, _ = logs.load_runs(compare_runs, logs.COMPARE)
    _, best = logs.load_ga(sorted(ga_dir.glob("gen*.assessed.json")), [ga_dir / "best.json"])
    long = tables.params_table(best, runs)
    record = json.loads((ga_dir / "best.json").read_text())
    by_param = long.set_index("parameter")
    # The paper's Table 1 as printed (original -> GA), typed from the paper, not read from PAPER_TABLE1.
    printed = {"gamma": (0.98, 0.88), "polyak": (0.95, 0.184), "q_lr": (0.001, 0.001), "pi_lr": (0.001, 0.001),
               "random_eps": (0.3, 0.055), "noise_eps": (0.2, 0.774)}
    assert set(printed) == set(PAPER_TABLE1)
    for name, (paper_original, paper_ga) in printed.items():
        assert by_param.loc[name, "original"] == ORIGINAL_PARAMS[name]
        assert by_param.loc[name, "ga"] == record["params"][name]
        assert (by_param.loc[name, "paper_original"], by_param.loc[name, "paper_ga"]) == (paper_original, paper_ga)
    shown = tables.params_display(long).set_index("Parameter")
    assert shown.loc["polyak (tau)", "Paper GA"] == "0.184"
    assert shown.loc["gamma", "Original"] == "0.98"
    assert r"$\tau$" in tables.render_latex(tables.params_display(long, tex=True), raw_columns=("Parameter",))


def test_number_formats_and_renderers():
    assert formatting.fmt_number(0.880, 3) == "0.88" and formatting.fmt_number(12.0, 1) == "12"
    assert formatting.fmt_number(float("nan"), 1) == "n/a"
    assert formatting.fmt_interval(12.6, 10.25, 15.0, 1) == "12.6 [10.2, 15]"
    frame = pd.DataFrame({"a_b": ["x|y"], "c": ["50%"]})
    assert tables.render_markdown(frame) == "| a_b | c |\n| --- | --- |\n| x\\|y | 50% |\n"
    assert "a\\_b & c" in tables.render_latex(frame) and "50\\%" in tables.render_latex(frame)


def test_numbers_macros():
    assert numbers.macro_name("epochs", "polyak_gamma", "FetchPickAndPlace-v4") == "EpochsPolyakGammaFetchPickAndPlace"
    assert formatting.count_text([3, 3]) == "3" and formatting.count_text([2, 3]) == "2 to 3"
    lines = numbers.numbers_tex({"B": "2", "A": "1"}).splitlines()
    assert lines[-2:] == [r"\newcommand{\A}{1}", r"\newcommand{\B}{2}"]
    assert len(lines) == 1 + len(numbers.REPORT_PARTS) + 2  # the header, a flag per part, the numbers
    with pytest.raises(ValueError, match="unknown report part"):
        numbers.numbers_tex({}, ["ga"])
    with pytest.raises(ValueError, match="letters only"):
        numbers.numbers_tex({"Epochs2": "1"})


# ---------------------------------------------------------------- the CLI, end to end


def test_cli_from_raw_logs_to_figures_tables_and_numbers(tmp_path, compare_runs, ga_dir):
    t = tmp_path / "tables"
    tau = tmp_path / "runs" / "tau_sweep" / TASK / "polyak0.50" / "seed0"
    write_run(tau, 0, [0.5, 0.9], {**ORIGINAL_PARAMS, "polyak": 0.5}, 2)
    steps = [
        ["aggregate-runs", "--family", "compare", "--runs", *map(str, compare_runs),
         "--runs-out", f"{t}/runs_compare.csv", "--curves-out", f"{t}/curves_compare.csv"],
        ["aggregate-runs", "--family", "tau_sweep", "--runs", str(tau),
         "--runs-out", f"{t}/runs_tau.csv", "--curves-out", f"{t}/curves_tau.csv"],
        ["aggregate-ga", "--assessed", *map(str, sorted(ga_dir.glob("gen*.assessed.json"))),
         "--best", str(ga_dir / "best.json"), "--progress-out", f"{t}/ga_progress.csv",
         "--best-out", f"{t}/ga_best.csv"],
        ["summarise-curves", "--curves", f"{t}/curves_compare.csv", "--family", "compare", "--resamples", "100",
         "--out", f"{t}/summary_compare.csv"],
        ["summarise-curves", "--curves", f"{t}/curves_tau.csv", "--family", "tau_sweep", "--resamples", "100",
         "--out", f"{t}/summary_tau.csv"],
        ["table-epochs", "--runs", f"{t}/runs_compare.csv", "--resamples", "100",
         "--out", f"{t}/e.csv", "--out", f"{t}/e.md", "--out", f"{t}/e.tex"],
        ["table-params", "--best", f"{t}/ga_best.csv", "--runs", f"{t}/runs_compare.csv",
         "--out", f"{t}/p.csv", "--out", f"{t}/p.md", "--out", f"{t}/p.tex"],
        ["numbers", "--tau-runs", f"{t}/runs_tau.csv", "--compare-runs", f"{t}/runs_compare.csv",
         "--ga-best", f"{t}/ga_best.csv", "--ga-progress", f"{t}/ga_progress.csv", "--epochs", f"{t}/e.csv",
         "--scale-note", "tiny 100% test_scale", "--resamples", "100", "--confidence", "0.95",
         "--out", f"{t}/numbers.tex"],
        ["plot-tau-sweep", "--summary", f"{t}/summary_tau.csv", "--scale-note", "tiny", "--out", f"{t}/tau.png",
         "--env-steps-out", f"{t}/tau_steps.pdf"],
        ["plot-polyak-gamma", "--summary", f"{t}/summary_compare.csv", "--scale-note", "tiny", "--out", f"{t}/pg.png"],
        ["plot-all-params", "--summary", f"{t}/summary_compare.csv", "--scale-note", "tiny", "--out", f"{t}/all.pdf"],
        ["plot-ga-progress", "--progress", f"{t}/ga_progress.csv", "--scale-note", "tiny", "--out", f"{t}/ga.png"],
    ]
    for argv in steps:
        assert cli.main(argv) == 0, argv
    summary = tables.read_table(t / "summary_compare.csv")
    first = summary[(summary["group"] == "original") & (summary["epoch"] == 1)].iloc[0]
    assert (first["n"], first["mean"]) == (2, pytest.approx(0.05))
    pooled = summary[(summary["level"] == "method") & (summary["group"] == "polyak_gamma")]
    assert pooled["n"].tolist() == [2, 2, 2, 2]
    tex = (t / "numbers.tex").read_text()
    items = tex.split(r"\newcommand{\CompareTaskItems}{", 1)[1].split("}\n\\newcommand", 1)[0]
    # One item per task of the comparison (FetchPush only), each method's epochs (reached / runs).
    assert items.count(r"\item ") == 1 and r"\item FetchPush-v4: original (baselines) 3 [3, 3] epochs" in items
    assert items.index("original") < items.index("GA over polyak") < items.index("GA over all")
    assert "(1/2)" in items and "FetchReach" not in items
    assert r"\newcommand{\ScaleNote}{tiny 100\% test\_scale}" in tex
    for name in ("tau.png", "pg.png", "ga.png"):
        assert (t / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in ("tau_steps.pdf", "all.pdf"):
        assert (t / name).read_bytes()[:5] == b"%PDF-"
    assert not list(t.glob(".*.tmp")), "a temporary file was left behind"

    # The GA study's commands read an arm's tables directory under the workflow's names.
    arm = t / "arm" / "tables"
    arm.mkdir(parents=True)
    for made, name in (("ga_progress.csv", "ga_progress.csv"), ("ga_best.csv", "ga_best.csv"),
                       ("e.csv", "table_epochs.csv"), ("summary_compare.csv", "curve_summary_compare.csv")):
        (arm / name).write_bytes((t / made).read_bytes())
    arms = ["--arm", f"a={arm.parent}:all", "--arm", f"b={arm.parent}:all"]
    assert cli.main(["table-ga-study", *arms, "--out", f"{t}/study.md"]) == 0
    assert cli.main(["plot-ga-study", *arms, "--scale-note", "tiny", "--out", f"{t}/study.png"]) == 0
    study = (t / "study.md").read_text()
    assert "| a | 1 |" in study and "| b | 1 |" in study
    assert (t / "study.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cli.main(["plot-ga-study", "--arm", f"a={arm.parent}", "--scale-note", "x",
                     "--out", f"{t}/bad.png"]) == 2


def test_ga_study_spent_sums_each_ga_run_of_the_arm_and_names_an_arm_without_runs():
    progress = pd.DataFrame({"experiment": ["all", "all", "all", "random"], "ga_seed": [0, 0, 1, 0],
                             "trained": [6, 5, 6, 6], "env_steps_trained": [38_500, 10_000, 45_000, 7]})
    spent = tables.ga_study_spent([("race", "all", progress)])
    assert spent[["ga_seed", "trained", "env_steps_trained"]].values.tolist() == [[0, 11, 48_500], [1, 6, 45_000]]
    assert set(spent["arm"]) == {"race"}
    with pytest.raises(ValueError, match=r"arm 'fine'.*'env'"):
        tables.ga_study_spent([("fine", "env", progress)])


def test_cli_reports_bad_input_with_exit_code_2(tmp_path, capsys):
    code = cli.main(["aggregate-runs", "--family", "compare", "--runs", str(tmp_path / "missing"),
                     "--runs-out", str(tmp_path / "r.csv"), "--curves-out", str(tmp_path / "c.csv")])
    assert code == 2
    assert f"{tmp_path / 'missing' / 'run.json'} does not exist" in capsys.readouterr().err


def test_params_table_without_ga_runs_says_so():
    # A config without GA experiments (config/hard_tasks.yaml): an empty best table used to crash
    # with a bare KeyError: 'experiment'.
    empty_best = pd.DataFrame(columns=list(logs.GA_BEST_COLUMNS))
    empty_runs = pd.DataFrame(columns=list(logs.RUN_COLUMNS))
    long = tables.params_table(empty_best, empty_runs)
    shown = tables.params_display(long)
    assert shown.iloc[0, 0] == "no GA run in this config" and len(shown) == 1
    assert "no GA run in this config" in tables.render_markdown(shown)


def test_the_best_table_counts_a_bests_training_runs_and_those_that_reached(ga_dir):
    assessed = sorted(ga_dir.glob("gen*.assessed.json"))
    _, best = logs.load_ga(assessed, [ga_dir / "best.json"])
    one = json.loads((ga_dir / "best.json").read_text())
    reached = int(one["epochs_to_threshold"] is not None)
    assert (best["train_runs"].iloc[0], best["train_reached"].iloc[0]) == (1, reached)
    # A best on three training seeds (train_seeds): no one epochs_to_threshold, two of three reached.
    seeds = [{"seed": s, "epochs_to_threshold": e, "env_steps_to_threshold": e and 500 * e} for s, e in
             ((0, 2), (1, None), (2, 4))]
    (ga_dir / "best.json").write_text(json.dumps({**one, "epochs_to_threshold": None, "seeds": seeds}))
    _, best = logs.load_ga(assessed, [ga_dir / "best.json"])
    assert (best["train_runs"].iloc[0], best["train_reached"].iloc[0]) == (3, 2)


def test_ga_study_table_sums_the_spend_and_takes_the_pooled_held_out_row():
    progress = pd.DataFrame({
        "experiment": ["all", "all", "all", "polyak_gamma"], "ga_seed": [0, 0, 1, 0],
        "trained": [6, 4, 6, 6], "env_steps_trained": [30_000, 10_000, 20_000, 99_999],
    })
    best = pd.DataFrame({"experiment": ["all", "all", "polyak_gamma"], "task": ["FetchReach-v4"] * 3,
                         "ga_seed": [0, 1, 0], "fitness": [0.5, 1.0, 0.25],
                         "env_steps_to_threshold": [1000.0, float("nan"), 500.0],
                         "train_runs": [1, 3, 1], "train_reached": [1, 2, 1]})  # GA run 1: three seeds
    held = {"runs": 10, "reached": 9, "epochs_mean": 2.5, "epochs_low": 2.0, "epochs_high": 3.0,
            "env_steps_mean": 1250.0, "env_steps_low": 1000.0, "env_steps_high": 1500.0}
    epochs = pd.DataFrame([
        {"level": "method", "method": "all", **held},
        {"level": "variant", "method": "all", **{**held, "runs": 5}},
        {"level": "method", "method": "original", **{**held, "runs": 1}},
    ])
    table = tables.ga_study_table([("race", "all", progress, best, epochs)])
    row = table.iloc[0]
    assert (row["ga_runs"], row["trainings"], row["env_steps_trained"], row["env_steps_per_ga_run"]) == \
        (2, 16, 60_000, 30_000)
    assert (row["best_fitness_mean"], row["best_fitness_min"], row["best_fitness_max"]) == (0.75, 0.5, 1.0)
    # GA run 1's best trained three seeds, two reached (no one env steps): 3 of 4 training runs reached,
    # the env steps are GA run 0's alone.
    assert (row["best_train_runs"], row["best_learners"]) == (4, 3)
    assert (row["best_env_steps_mean"], row["best_env_steps_max"]) == (1000.0, 1000.0)
    assert (row["runs"], row["reached"], row["epochs_mean"], row["env_steps_high"]) == (10, 9, 2.5, 1500.0)
    shown = tables.ga_study_display(table).iloc[0]
    assert shown["Env steps spent (per search run)"] == "60,000 (30,000)" and shown["Held-out: reached"] == "9/10"
    assert shown["Bests' training runs that reached the threshold"] == "3/4"
    assert shown["Best: env steps to threshold, training seed"] == "1,000 [1,000, 1,000]"

    with pytest.raises(ValueError, match=r"arm 'plain'.*'random'"):
        tables.ga_study_table([("plain", "random", progress, best, epochs)])


# ---------------------------------------------------------------- censored runs: shares, medians, paired tests


def test_reached_share_counts_each_run_from_its_epoch_on_and_never_the_censored():
    share = statistics.reached_share([2, np.nan, 1, 2], max_epoch=3)
    assert share.tolist() == [0.25, 0.75, 0.75]
    assert np.isnan(statistics.reached_share([], 2)).all()


def test_median_interval_of_ten_runs_is_the_second_and_ninth_order_statistics():
    m = statistics.median_interval([5, 1, 9, 3, 7, 2, 8, 4, 6, 10])
    assert (m.median, m.low, m.high, m.n) == (5.5, 2.0, 9.0, 10)
    assert m.coverage == pytest.approx(1 - 2 * 11 / 1024)  # P(Binomial(10, 1/2) <= 1) = 11/1024


def test_median_interval_with_censored_runs_and_few_seeds():
    # Three seeds: the interval is the range, its coverage 75%; a censored run is an infinite bound.
    m = statistics.median_interval([10, np.nan, 12])
    assert (m.median, m.low, m.high) == (12.0, 10.0, math.inf) and m.coverage == pytest.approx(0.75)
    # At most half reached: no median, whatever the others took.
    assert math.isnan(statistics.median_interval([3, np.nan, np.nan, 4]).median)
    one = statistics.median_interval([7])
    assert (one.median, one.low, one.high, one.n, one.coverage) == (7.0, 7.0, 7.0, 1, 0.0)


def test_paired_permutation_test_is_exact_and_counts_censored_runs_at_the_cap_plus_one():
    # Differences 14, 13, 20 (the third: never reached in 50 -> 51 - 31): all 8 sign flips, only
    # the all-positive and all-negative reach the observed |mean|.
    test = statistics.paired_permutation_test([24, 23, np.nan], [10, 10, 31], censored_at=51)
    assert (test.n, test.faster, test.slower) == (3, 3, 0)
    assert test.mean_difference == pytest.approx((14 + 13 + 20) / 3) and test.p_value == 0.25
    # Ties count in neither direction; all ties give p = 1.
    tied = statistics.paired_permutation_test([5, np.nan], [5, np.nan], censored_at=11)
    assert (tied.faster, tied.slower, tied.mean_difference, tied.p_value) == (0, 0, 0.0, 1.0)
    # n = 1 can never be significant.
    assert statistics.paired_permutation_test([30], [10], censored_at=51).p_value == 1.0
    # Ten seeds all faster: p = 2 / 1024.
    ten = statistics.paired_permutation_test([20] * 10, [10] * 10, censored_at=51)
    assert ten.p_value == pytest.approx(2 / 1024)
    with pytest.raises(ValueError, match="equal lengths"):
        statistics.paired_permutation_test([1, 2], [1], censored_at=3)


def test_two_sample_permutation_test_enumerates_every_split():
    # 3 vs 3: C(6, 3) = 20 splits; only the observed one and its mirror reach |mean difference| 3.
    test = statistics.two_sample_permutation_test([1, 2, 3], [4, 5, 6])
    assert (test.n_a, test.n_b, test.mean_difference) == (3, 3, -3.0) and test.p_value == pytest.approx(0.1)
    assert statistics.two_sample_permutation_test([2, 2], [2, 2, 2]).p_value == 1.0
    # 5 vs 5, fully separated: 2 of 252 splits.
    assert statistics.two_sample_permutation_test([1] * 5, [9] * 5).p_value == pytest.approx(2 / 252)
    with pytest.raises(ValueError, match="counted values"):
        statistics.two_sample_permutation_test([1, np.nan], [2])


def _arm_runs(arm_epochs: dict[int, list[float]], original: list[float], experiment: str = "all",
              seeds: tuple[int, ...] = (100, 101, 102), cap: int = 8) -> pd.DataFrame:
    rows = [{"task": "FetchReach-v4", "method": experiment, "ga_seed": g, "seed": s, "epochs_to_threshold": e,
             "max_epochs": cap} for g, epochs in arm_epochs.items() for s, e in zip(seeds, epochs, strict=True)]
    rows += [{"task": "FetchReach-v4", "method": "original", "ga_seed": np.nan, "seed": s, "epochs_to_threshold": e,
              "max_epochs": cap} for s, e in zip(seeds, original, strict=True)]
    return pd.DataFrame(rows)


def test_study_tests_count_never_reached_at_the_cap_plus_one_and_test_runs_and_seeds():
    original = [4, 5, 6]
    ref = _arm_runs({0: [2, 2, 2], 1: [3, 3, 3]}, original)
    # Arm b: one best never reaches the threshold on seed 102 (counted 9), the other is slow.
    other = _arm_runs({0: [5, 5, np.nan], 1: [7, 7, 7]}, original, experiment="random")
    table = tables.study_tests([("a", "all", ref), ("b", "random", other)], reference="a")
    a, b = table.iloc[0], table.iloc[1]
    assert (a.ga_runs, a.seeds, a.epochs_mean) == (2, 3, 2.5) and math.isnan(a.reference_p)
    assert b.epochs_mean == pytest.approx(((5 + 5 + 9) / 3 + 7) / 2)
    assert b.reference_difference == pytest.approx(b.epochs_mean - 2.5) and b.reference_p == pytest.approx(2 / 6)
    # Per seed, the original minus b's mean over its runs: 4 - 6, 5 - 6, 6 - 8.
    assert b.original_difference == pytest.approx(((4 - 6) + (5 - 6) + (6 - 8)) / 3)
    assert (b.original_faster, b.original_slower) == (0, 3) and b.original_p == pytest.approx(0.25)
    shown = tables.study_tests_display(table)
    assert shown.iloc[0, 3] == "(the reference, a)" and "n = 2 vs 2" in shown.iloc[1, 3]
    with pytest.raises(ValueError, match="held-out seeds differ"):
        tables.study_tests([("a", "all", ref), ("c", "all", _arm_runs({0: [1, 1]}, [4, 5], seeds=(100, 101)))], "a")


def test_the_paired_table_pairs_each_variant_with_the_original_on_shared_seeds(compare_runs):
    runs, _ = logs.load_runs(compare_runs, "compare")
    table = tables.paired_table(runs)
    assert table["variant"].tolist() == ["all-ga0", "polyak_gamma-ga0", "polyak_gamma-ga1"]
    both = table.set_index("variant").loc["all-ga0"]
    # original: seed 1 epoch 3, seed 2 never (cap 4 -> 5); all-ga0: 1 and 2.
    assert (both["pairs"], both["baseline_reached"], both["reached"]) == (2, 1, 2)
    assert both["mean_difference"] == pytest.approx(((3 - 1) + (5 - 2)) / 2) and both["p_value"] == 0.5
    assert math.isnan(both["baseline_median"]) and both["median"] == 1.5  # 1 of 2: not more than half
    one = table.set_index("variant").loc["polyak_gamma-ga0"]
    assert one["pairs"] == 1 and one["p_value"] == 1.0  # only seed 1 is shared
    shown = tables.paired_display(table)
    assert shown.loc[0, "Original: median epochs [interval]"] == "n/a (at most half reached) [3, > 4]"
    assert shown.loc[0, "Interval coverage"] == "50% (the range)"


def test_latex_tables_stack_long_headers_so_that_no_bracket_reads_as_a_row_ends_length():
    frame = pd.DataFrame({"Task": ["a_b"], "Original: median epochs [interval]": ["4 [2, 5]"]})
    header = tables.render_latex(frame).splitlines()[2]
    assert header == (r"Task & \begin{tabular}[b]{@{}l@{}}Original: \\{} median \\{} epochs \\{} [interval]"
                      r"\end{tabular} \\")
    assert "a\\_b & 4 [2, 5]" in tables.render_latex(frame)  # cells are not stacked


def test_tex_escape_writes_comparison_signs_that_render_in_the_default_font_encoding():
    # A bare '>' in OT1 text prints as an inverted question mark ('success ¿= 0.85').
    assert formatting.tex_escape("success >= 0.85, < 1") == r"success \textgreater{}= 0.85, \textless{} 1"


def test_the_reached_share_figure_steps_up_at_each_seeds_epoch(compare_runs, tmp_path):
    from gaher.analysis import plots

    runs, _ = logs.load_runs(compare_runs, "compare")
    fig = plots.plot_reached_share(runs, "hand-made")
    ax = fig.axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    original = lines["original (baselines) (2 seeds)"]
    # Seed 1 reached at epoch 3, seed 2 never (cap 4): 0, 0, 1/2, 1/2.
    assert list(original.get_ydata()) == [0.0, 0.0, 0.5, 0.5]
    assert list(lines["GA over all six, run 0 (2 seeds)"].get_ydata()) == [0.5, 1.0, 1.0, 1.0]
    plots.save_figure(fig, [tmp_path / "reached.png"])
    assert (tmp_path / "reached.png").stat().st_size > 0


def test_the_reached_share_figure_fits_a_legend_of_many_variants_in_one_panel():
    # The FetchPush GA study: one task, the two named sets and five search runs' bests below one panel.
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from gaher.analysis import plots

    variants = [("original", None), ("paper_table1", None), *((layout.POLYAK_GAMMA, s) for s in range(3)),
                *(("random", s) for s in range(2))]
    runs = pd.DataFrame([{"task": "FetchPush-v4", "variant": m if s is None else f"{m}-ga{s}", "method": m,
                          "ga_seed": s, "seed": seed, "max_epochs": 30, "epochs_to_threshold": 10 + seed}
                         for m, s in variants for seed in range(2)])
    # A scale note as long as a study's (four lines under the panel) squeezes the panel most.
    fig = plots.plot_reached_share(runs, "a long scale note, " * 30)
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    ax = fig.axes[0]
    inside = fig.bbox
    for artist in (ax.get_legend(), ax.xaxis.label, ax.yaxis.label):
        box = artist.get_window_extent(renderer)
        assert inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0 and box.y1 <= inside.y1, artist
    assert not ax.get_legend().get_window_extent(renderer).overlaps(ax.xaxis.label.get_window_extent(renderer))
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert "GA over polyak, gamma, run 2 (2 seeds)" in labels and "random search, run 1 (2 seeds)" in labels


def test_ga_runs_with_equal_fitness_stay_apart_and_the_legend_leaves_the_lines_free():
    # The GA study's fine arm: GA runs 1 and 2, every fitness 0, drew one line; run 0's fitness of
    # 1 / 600 env steps gives the widest tick labels.
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from gaher.analysis import plots

    progress = pd.DataFrame([{"experiment": layout.ALL_SIX, "task": "FetchReach-v4", "ga_seed": s, "generation": g,
                              "best_so_far": 1 / 600 if s == 0 else 0.0, "population_mean_fitness": 0.0}
                             for s in range(3) for g in range(4)])
    # A scale note of ten lines squeezed the panel until its y ticks changed after the layout was made.
    fig = plots.plot_ga_progress(progress, "a long scale note, " * 10)
    ax = fig.axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    xs = [tuple(lines[f"run {s}: best so far"].get_xdata()) for s in range(3)]
    assert len(set(xs)) == 3  # the same fitnesses, three visible lines
    assert all(abs(x - g) < 0.5 for run in xs for g, x in enumerate(run))  # still at their generation
    assert len({lines[f"run {s}: best so far"].get_marker() for s in range(3)}) == 3
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    legend = ax.get_legend().get_window_extent(renderer)
    assert legend.y1 < ax.get_window_extent(renderer).y0  # below the panel, not on its lines
    for artist in (ax.get_legend(), ax.xaxis.label, ax.yaxis.label):
        box = artist.get_window_extent(renderer)
        assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1 and fig.bbox.y0 <= box.y0, artist
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert labels[:3] == [f"run {s}: best so far" for s in range(3)]  # one column of bests


def test_a_curve_of_one_epoch_is_drawn_as_a_marked_point():
    # Every seed reached the threshold in its first epoch: a line of one point would be invisible.
    from matplotlib.figure import Figure

    from gaher.analysis import plots

    ax = Figure().subplots()
    one = pd.DataFrame({"epoch": [1], "env_steps": [4000], "mean": [1.0], "low": [1.0], "high": [1.0]})
    plots._curve(ax, one, "epochs", "one epoch")
    plots._curve(ax, pd.concat([one, one.assign(epoch=2, env_steps=8000)]), "epochs", "two epochs")
    markers = {line.get_label(): line.get_marker() for line in ax.get_lines()}
    assert markers["one epoch"] == "o" and markers["two epochs"] in (None, "None", "")


def _search_frames() -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Hand-made tables: random search over polyak and gamma, runs 0 and 1 (its best reaching 3 of 3
    held-out seeds, and 0 of 3), and the original parameters on the same seeds."""
    progress = pd.DataFrame({"experiment": ["random"] * 3, "task": ["FetchPush-v4"] * 3, "ga_seed": [0, 0, 1],
                             "generation": [0, 1, 0], "trained": [6, 5, 11],
                             "env_steps_trained": [1000, 2000, 5000]})
    best = pd.DataFrame({"experiment": ["random", "random"], "task": ["FetchPush-v4"] * 2, "ga_seed": [0, 1],
                         "searched": ["polyak;gamma"] * 2,
                         **{name: [ORIGINAL_PARAMS[name]] * 2 for name in ORIGINAL_PARAMS}})
    best["polyak"] = [0.184, 0.5]
    rows = []
    for seed, (a, b, original) in enumerate([(9, None, 20), (10, None, None), (12, None, 25)]):
        for method, variant, ga_seed, epochs in (("random", "random-ga0", 0, a), ("random", "random-ga1", 1, b),
                                                 ("original", "original", None, original)):
            rows.append({"task": "FetchPush-v4", "method": method, "variant": variant, "ga_seed": ga_seed,
                         "seed": 100 + seed, "epochs_to_threshold": epochs,
                         "env_steps_to_threshold": None if epochs is None else 20000 * epochs, "max_epochs": 30,
                         **ORIGINAL_PARAMS})
    return progress, best, logs.with_int_columns(pd.DataFrame(rows))


def test_the_search_table_puts_each_run_beside_its_spend_and_counts_never_reached_as_beyond():
    progress, best, runs = _search_frames()
    table = tables.search_table(progress, best, runs).set_index(["level", "method", "ga_seed"], drop=False)
    run0 = table.loc[("variant", "random", 0)]
    assert (run0["trainings"], run0["env_steps_trained"], run0["polyak"]) == (11, 3000, 0.184)
    assert (run0["reached"], run0["runs"]) == (3, 3)
    assert (run0["epochs_median"], run0["epochs_low"], run0["epochs_high"]) == (10, 9, 12)
    assert run0["coverage"] == pytest.approx(0.75)  # the range of 3 values: 1 - 2^(1-3)
    run1 = table.loc[("variant", "random", 1)]
    assert run1["reached"] == 0 and math.isnan(run1["epochs_median"]) and math.isinf(run1["epochs_low"])
    original = table[(table["level"] == "variant") & table["ga_seed"].isna()].iloc[0]
    assert (original["method"], original["reached"], original["epochs_median"], original["epochs_high"]) == \
        ("original", 2, 25, math.inf)
    pooled = table[table["level"] == "method"].iloc[0]
    assert (pooled["trainings"], pooled["runs"], pooled["reached"]) == (22, 6, 3)
    shown = tables.search_display(tables.search_table(progress, best, runs))
    assert list(shown["Run"]) == ["n/a", "run 0", "run 1", "all runs"]
    assert list(shown["Search"]) == ["original (baselines)", "random search over polyak, gamma",
                                     "random search over polyak, gamma", "random search over polyak, gamma"]
    assert list(shown["Best's parameters"])[:2] == ["polyak 0.95, gamma 0.98", "polyak 0.184, gamma 0.98"]
    assert shown["Median epochs [interval]"].iloc[1] == "10 [9, 12]"
    assert shown["Median epochs [interval]"].iloc[0] == "25 [20, > 30]"
    assert shown["Median epochs [interval]"].iloc[2] == "n/a (at most half reached) [> 30, > 30]"


def test_the_search_table_refuses_held_out_runs_of_a_search_run_without_a_best():
    progress, best, runs = _search_frames()
    with pytest.raises(ValueError, match="random GA run 1: held-out runs but no best"):
        tables.search_table(progress, best[best["ga_seed"] == 0], runs)


def _curve_rows(method: str, level: str, group: str, ga_seed: float) -> list[dict]:
    return [{"task": "FetchPush-v4", "level": level, "group": group, "method": method, "ga_seed": ga_seed,
             "polyak": np.nan, "stop_at": 0.85, "epoch": e, "env_steps": 20000 * e, "n": 3, "mean": 0.1 * e,
             "low": 0.05 * e, "high": 0.15 * e, "confidence": 0.95} for e in (1, 2, 3)]


def test_the_polyak_gamma_figure_adds_a_row_for_each_control_with_runs():
    from gaher.analysis import plots

    rows = _curve_rows("original", "variant", "original", np.nan)
    for method in ("polyak_gamma", "random"):
        rows += _curve_rows(method, "variant", f"{method}-ga0", 0) + _curve_rows(method, "method", method, np.nan)
    summary = pd.DataFrame(rows)
    titles = [ax.get_title() for ax in plots.plot_polyak_gamma(summary, "epochs", "hand-made",
                                                                controls=("random",)).axes]
    assert titles == ["(a) FetchPush-v4: each GA run's best vs original", "(b) FetchPush-v4: their average vs original",
                      "(a) FetchPush-v4: each random search run's best vs original",
                      "(b) FetchPush-v4: their average vs original"]
    assert len(plots.plot_polyak_gamma(summary, "epochs", "hand-made").axes) == 2
    no_random = summary[summary["method"] != "random"]
    assert len(plots.plot_polyak_gamma(no_random, "epochs", "hand-made", controls=("random",)).axes) == 2


def test_the_polyak_gamma_figure_reads_a_tasks_ga_and_control_rows_on_one_epoch_scale():
    from gaher.analysis import plots

    rows = _curve_rows("original", "variant", "original", np.nan)
    rows += _curve_rows("polyak_gamma", "variant", "polyak_gamma-ga0", 0)
    rows += _curve_rows("polyak_gamma", "method", "polyak_gamma", np.nan)
    long = pd.DataFrame(_curve_rows("random", "variant", "random-ga0", 0)
                        + _curve_rows("random", "method", "random", np.nan))
    long = pd.concat([long, long.assign(epoch=long["epoch"] + 27, env_steps=long["env_steps"] + 27 * 20000)])
    summary = pd.concat([pd.DataFrame(rows), long], ignore_index=True)
    fig = plots.plot_polyak_gamma(summary, "epochs", "hand-made", controls=("random",))
    limits = {ax.get_xlim() for ax in fig.axes}
    assert len(limits) == 1
    assert limits.pop()[1] >= 30


def test_curve_titles_call_a_band_of_three_seeds_a_range_and_count_one_run_in_the_singular():
    from gaher.analysis import plots

    rows = _curve_rows("original", "variant", "original", np.nan)
    rows += _curve_rows("polyak_gamma", "variant", "polyak_gamma-ga0", 0)
    rows += _curve_rows("polyak_gamma", "method", "polyak_gamma", np.nan)
    summary = pd.DataFrame(rows)
    fig = plots.plot_polyak_gamma(summary, "epochs", "hand-made")
    assert "mean over 3 seeds per line, 95% bootstrap interval (with so few seeds, their range)" in \
        fig.get_suptitle().replace("\n", " ")
    assert "average of 1 GA run" in [line.get_label() for line in fig.axes[1].get_lines()]
    fig = plots.plot_polyak_gamma(summary.assign(n=4), "epochs", "hand-made")
    assert fig.get_suptitle().replace("\n", " ").endswith("per line, 95% bootstrap interval")


def test_random_search_progress_has_one_integer_tick_and_a_title_of_search_runs():
    from gaher.analysis import plots

    progress = pd.DataFrame([{"experiment": "random", "task": "FetchReach-v4", "ga_seed": s, "generation": 0,
                              "best_so_far": 0.5, "population_mean_fitness": 0.1} for s in range(5)])
    fig = plots.plot_ga_progress(progress, "hand-made")
    ax = fig.axes[0]
    assert [t for t in ax.get_xticks() if ax.get_xlim()[0] <= t <= ax.get_xlim()[1]] == [0.0]
    # Random-search runs are not GA runs, and an arm may train each candidate on several seeds.
    title = fig.get_suptitle().replace("\n", " ")
    assert "5 search runs per panel" in title
    assert "GA" not in title and "one training seed" not in title


# ---------------------------------------------------------------- a search named by its scheme

TPE = {layout.ALL_SIX: "tpe"}
"""The FetchReach tournament's TPE arm: experiment `all` searched by TPE (config/tournament/tpe.yaml)."""


def _texts(fig) -> list[str]:
    from matplotlib.text import Text

    return [text.get_text() for text in fig.findobj(Text) if text.get_text()]


def test_every_scheme_has_a_search_name_and_only_the_gas_are_called_ga():
    from gaher.ga.config import SCHEMES

    assert tuple(tables.SEARCH_NAMES) == SCHEMES
    assert [name for scheme, name in tables.SEARCH_NAMES.items() if name == "GA"] == ["GA", "GA"]
    assert tables.SEARCH_NAMES["tpe"] == "TPE" and tables.SEARCH_NAMES["random"] == "random search"
    # No scheme given: today's labels, random search's own for `random`.
    assert [tables.method_label(m) for m in ("all", "polyak_gamma", "random", "original")] == \
        ["GA over all six", "GA over polyak, gamma", "random search", "original (baselines)"]
    assert tables.method_label("all", {"all": "steady_state"}) == "GA over all six"


def test_a_tpe_experiment_is_labelled_tpe_in_the_tables(compare_runs, ga_dir):
    runs, _ = logs.load_runs(compare_runs, logs.COMPARE)
    epochs = tables.epochs_table(runs, seed=0, n_resamples=100, schemes=TPE)
    shown = tables.epochs_display(epochs, TPE).set_index("Parameters")
    # polyak_gamma: the GA
    assert shown.index.tolist() == ["original (baselines)", "GA over polyak, gamma", "TPE over all six"]
    # The follow-up's GA-tuned mean stands beside a GA's all-six search, not beside TPE's.
    assert shown.loc["TPE over all six", "Follow-up (epochs)"] == tables.NA
    assert shown.loc["original (baselines)", "Follow-up (epochs)"] == "27.6"
    _, best = logs.load_ga(sorted(ga_dir.glob("gen*.assessed.json")), [ga_dir / "best.json"])
    params = tables.params_display(tables.params_table(best, runs), schemes=TPE)
    markdown = tables.render_markdown(params)
    assert set(params["TPE experiment"]) == {"TPE over all six"}
    assert list(params.columns[4:7]) == ["TPE (best run)", "TPE runs: median [min, max]", "TPE runs"]
    assert "GA" not in markdown.replace("Paper GA", "")  # the paper's column: the paper's GA
    ga = tables.render_markdown(tables.params_display(tables.params_table(best, runs)))
    assert ga.startswith("| GA experiment |") and "| GA over all six |" in ga
    progress, best, held = _search_frames()
    search = tables.search_display(tables.search_table(progress, best, held), {"random": "random"})
    assert search["Search"].iloc[1] == "random search over polyak, gamma"
    assert search["Run"].iloc[1] == "run 0"  # a search run, as the other tables name it, not a seed
    paired = tables.paired_table(runs)
    # Each GA run's best by its search and run, as the reached-share figure names it; not 'all-ga0'.
    assert tables.paired_display(paired, TPE)["Parameters"].tolist() == \
        ["TPE over all six, run 0", "GA over polyak, gamma, run 0", "GA over polyak, gamma, run 1"]
    assert tables.paired_display(paired)["Parameters"].iloc[0] == "GA over all six, run 0"


def test_table_1_headers_name_the_search_its_experiments_share_and_search_where_they_differ():
    assert tables.searches_name([layout.ALL_SIX], TPE) == "TPE"
    assert tables.searches_name([layout.RANDOM_SEARCH]) == "Random search"
    assert tables.searches_name([layout.ALL_SIX, layout.RANDOM_SEARCH]) == "Search"  # a GA beside random search
    assert tables.searches_name([layout.POLYAK_GAMMA, layout.ALL_SIX]) == "GA"
    assert tables.searches_name([]) == "GA"  # no search in the config: the paper's table is the GA's
    assert tables.params_display_columns("Search")[:5] == ["Search experiment", "Task", "Parameter", "Original",
                                                           "Search (best run)"]


def test_a_tpe_experiment_is_labelled_tpe_in_the_figures(compare_runs):
    from gaher.analysis import plots

    runs, curves = logs.load_runs(compare_runs, logs.COMPARE)
    summary = cli.summarise_curves(curves, logs.COMPARE, seed=0, n_resamples=100, confidence=0.95)
    fig = plots.plot_all_params(summary, "epochs", "hand-made", schemes=TPE)
    assert fig.get_suptitle().startswith("TPE over all six parameters (all)")
    assert [text.get_text() for text in fig.axes[0].get_legend().get_texts()] == ["TPE-found (1 TPE run)", "original"]
    assert "TPE-found: all TPE runs of a task pooled" in fig.get_suptitle().replace("\n", " ")
    assert not [text for text in _texts(fig) if "GA" in text]
    assert plots.plot_all_params(summary, "epochs", "x").get_suptitle().startswith("GA over all six parameters")
    sets = [text.get_text() for text in plots.plot_param_sets(summary, "epochs", "x", TPE).axes[0].get_legend()
            .get_texts()]
    # polyak_gamma pools two GA runs' bests on one seed each: 2 lines' worth of runs, not 2 seeds.
    assert sets == ["original (baselines) (2 seeds)", "GA over polyak, gamma (2 bests x 1 seed)",
                    "TPE over all six (2 seeds)"]
    reached = _texts(plots.plot_reached_share(runs, "x", TPE))
    assert "TPE over all six, run 0 (2 seeds)" in reached and not [t for t in reached if "GA over all" in t]
    progress = pd.DataFrame([{"experiment": layout.ALL_SIX, "task": "FetchReach-v4", "ga_seed": 0, "generation": g,
                              "best_so_far": 0.5, "population_mean_fitness": 0.1} for g in range(3)])
    assert plots.plot_ga_progress(progress, "x", TPE).axes[0].get_title() == "FetchReach-v4: TPE over all six"


def test_a_tpe_experiment_is_named_tpe_in_the_reports_macros(compare_runs, ga_dir):
    runs, _ = logs.load_runs(compare_runs, logs.COMPARE)
    progress, best = logs.load_ga(sorted(ga_dir.glob("gen*.assessed.json")), [ga_dir / "best.json"])
    epochs = tables.epochs_table(runs, seed=0, n_resamples=100)
    args = (runs.iloc[:0], runs, best, progress, epochs, "hand-made", 100, 0.95)
    tpe = numbers.report_numbers(*args, TPE)
    assert (tpe["SearchAll"], tpe["SearchPolyakGamma"], tpe["SearchRandom"]) == ("TPE", "GA", "random search")
    assert (tpe["SearchesName"], tpe["SearchKinds"]) == ("TPE", "GA, TPE or random search")
    assert "TPE over all six" in tpe["CompareTaskItems"] and "GA over all six" not in tpe["CompareTaskItems"]
    ga = numbers.report_numbers(*args)
    assert (ga["SearchAll"], ga["SearchesName"], ga["SearchKinds"]) == ("GA", "GA", "GA or random search")
    assert "GA over all six" in ga["CompareTaskItems"]


def test_the_cli_names_a_search_by_its_scheme_and_refuses_a_bad_scheme(tmp_path, compare_runs, capsys):
    t = tmp_path / "tables"
    assert cli.main(["aggregate-runs", "--family", "compare", "--runs", *map(str, compare_runs),
                     "--runs-out", f"{t}/runs.csv", "--curves-out", f"{t}/curves.csv"]) == 0
    epochs = ["table-epochs", "--runs", f"{t}/runs.csv", "--resamples", "100"]
    assert cli.main([*epochs, "--scheme", "all=tpe", "--scheme", "polyak_gamma=steady_state",
                     "--out", f"{t}/e.md"]) == 0
    shown = (t / "e.md").read_text()
    assert "| TPE over all six |" in shown and "| GA over polyak, gamma |" in shown
    assert cli.main(["table-paired", "--runs", f"{t}/runs.csv", "--scheme", "all=tpe", "--out", f"{t}/p.md"]) == 0
    assert "| TPE over all six, run 0 |" in (t / "p.md").read_text()
    for bad in ("all=ga", "all", "allsix=tpe"):
        with pytest.raises(SystemExit) as exit_info:
            cli.main([*epochs, "--scheme", bad, "--out", f"{t}/bad.md"])
        assert exit_info.value.code == 2
        err = capsys.readouterr().err
        assert "argument --scheme" in err and repr(bad) in err, err
        assert "generational, steady_state, random, tpe" in err and "polyak_gamma, all, random" in err
    assert not (t / "bad.md").exists()
