"""`gaher status`: a study's progress from hand-made result trees (finished, running, diverged, empty)."""

import subprocess
import sys
from pathlib import Path

from gaher import checkpoint
from gaher.atomic import write_json_atomic
from gaher.ga.population import initial_population
from gaher.status import report, training, trainings_table
from gaher.trainer import _exclusive, progress_csv


def _progress(run_dir: Path, success: list[float], seconds_per_epoch: float = 10.0) -> None:
    rows = [{"epoch": e, "env_steps": 100 * e, "episodes": e, "updates": e, "wall_s": seconds_per_epoch * e,
             "test/success_rate": s, "train/success_rate": 0.0, "test/mean_Q": -1.0, "train/critic_loss": 0.1,
             "train/actor_loss": 0.1} for e, s in enumerate(success, 1)]
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "progress.csv").write_text(progress_csv(rows))


def _finished(run_dir: Path, success: list[float], status: str = "ok", cap: int = 5) -> None:
    _progress(run_dir, success)
    reached = next((e for e, s in enumerate(success, 1) if s >= 0.85), None)
    config = {"epochs": cap, "task": "FetchPush-v4", "n_test_rollouts": 10, "workers": 2, "rollout_batch_size": 2}
    write_json_atomic(run_dir / "run.json", {"status": status, "epochs_to_threshold": reached, "wall_s": 25.0,
                                             "epochs_run": len(success), "config": config})


def _ga_run(root: Path, experiment: str, config: dict) -> tuple[Path, dict]:
    """GA run 0 of ``config`` under root/ga/<experiment>/<task>: its config.json and generation 0."""
    directory = root / "ga" / experiment / config["train"]["task"] / "ga0"
    population = initial_population({"searched": ["polyak", "gamma"], "seed": 0, **config})
    write_json_atomic(directory / "config.json", population["config"])
    write_json_atomic(directory / "gen000.json", population)
    return directory, population


def test_an_empty_or_missing_tree_says_nothing_has_run(tmp_path):
    assert "nothing has run" in report(tmp_path / "missing")
    assert "nothing has run yet" in report(tmp_path)


def test_finished_running_stopped_and_diverged_trainings_of_a_comparison(tmp_path):
    base = tmp_path / "runs" / "compare" / "FetchPush-v4"
    _finished(base / "original" / "seed100", [0.2, 0.9])
    _finished(base / "original" / "seed101", [0.1], status="diverged")
    _progress(base / "paper_table1" / "seed100", [0.3, 0.6, 0.7])
    _progress(base / "paper_table1" / "seed101", [0.5])
    assert training(base / "original" / "seed100").state == "done"
    assert training(base / "original" / "seed101").state == "diverged"
    with _exclusive(base / "paper_table1" / "seed100"):  # a training holds its lock while it writes
        text = report(tmp_path)
    assert "trainings under runs/: 1 diverged, 1 done, 1 running, 1 stopped" in text
    assert ("running runs/compare/FetchPush-v4/paper_table1/seed100: epoch 3, last test success 0.700, "
            "10 s/epoch") in text
    assert "stopped runs/compare/FetchPush-v4/paper_table1/seed101: epoch 1" in text
    assert training(base / "paper_table1" / "seed100").state == "stopped"  # the lock is gone


def test_a_ga_run_counts_generations_trainings_left_and_its_best_so_far(tmp_path):
    directory, population = _ga_run(tmp_path, "polyak_gamma", {
        "population_size": 3, "generations": 2, "train": {"task": "FetchPush-v4", "epochs": 5}})
    _finished(directory / "runs" / "gen000" / "ind000", [0.5, 0.9])
    (directory / "runs" / "gen000" / "ind000" / "fine_tests.csv").write_text("a,b\n1,2\n3,4\n5,6\n")
    _progress(directory / "runs" / "gen000" / "ind001", [0.1, 0.2])
    assessed = {**population, "kind": "assessed",
                "individuals": [{**ind, "fitness": f} for ind, f in zip(population["individuals"], [0.5, 0.0, 0.0],
                                                                        strict=True)]}
    write_json_atomic(directory / "gen000.assessed.json", assessed)
    text = report(tmp_path)
    first = population["individuals"][0]
    assert "GA polyak_gamma FetchPush-v4 ga0: generations 1/2 assessed; trainings 1 done, 0 running, 1 stopped, " \
           "4 not started" in text
    assert f"best so far: g000-i00 (polyak {first['params']['polyak']}, gamma {first['params']['gamma']})" in text
    assert "stopped ga/polyak_gamma/FetchPush-v4/ga0/runs/gen000/ind001: epoch 2" in text
    # What ind000 spent: 200 env steps (progress.csv's last row); tests: 2 epochs + 3 finer tests, each
    # 10 rollouts x 2 workers x 2 episodes of 50 steps; its run.json's wall time.
    assert ("spent: 1 training finished (1 reached the threshold), 200 env steps trained, 10,000 in tests, "
            "25 s of training wall time") in text
    # 1 stopped at epoch 2 of 5 with no checkpoint (all 5 again), 1 not started, 3 of generation 1:
    # (5 + 5 + 3 x 5) epochs x 10 s.
    assert "time left for the 1 GA run begun, at most (every training to its cap, " \
           "10 s per epoch measured): 0.1 h of one core" in text


def test_a_ga_run_with_train_seeds_counts_each_seed_and_the_raced_off_ones(tmp_path):
    """train_seeds: one training per individual and seed (runs/genNNN/indMMM/seed<S>); a raced stub
    is neither done nor left."""
    directory, _ = _ga_run(tmp_path, "all", {
        "population_size": 2, "generations": 2, "train_seeds": [0, 1, 2], "fitness": "mean_epochs",
        "train": {"task": "FetchReach-v4", "epochs": 5}})
    for seed in (0, 1, 2):
        _finished(directory / "runs" / "gen000" / "ind000" / f"seed{seed}", [0.9])
    _progress(directory / "runs" / "gen000" / "ind001" / "seed0", [0.1, 0.2])
    write_json_atomic(directory / "runs" / "gen000" / "ind001" / "seed1" / "run.json", {"status": "raced"})
    text = report(tmp_path)
    # Generation 0: 3 done, 1 stopped, 1 raced, 1 not started; generation 1: 2 individuals x 3 seeds.
    assert "GA all FetchReach-v4 ga0: generations 0/2 assessed; trainings 3 done, 0 running, 1 stopped, " \
           "7 not started, 1 raced off" in text
    assert "stopped ga/all/FetchReach-v4/ga0/runs/gen000/ind001/seed0: epoch 2" in text


def test_a_stopped_training_resumes_after_its_checkpoints_epoch_or_starts_again_without_one(tmp_path):
    """The checkpoint (gaher.layout.checkpoint_file), not progress.csv, says where a rerun starts: a
    rebuilt machine keeps the logged epochs but not the git-ignored checkpoints."""
    directory, _ = _ga_run(tmp_path, "polyak_gamma", {
        "population_size": 3, "generations": 1, "train": {"task": "FetchPush-v4", "epochs": 5}})
    for ind in range(3):
        _progress(directory / "runs" / "gen000" / f"ind00{ind}", [0.1] * 4, seconds_per_epoch=360.0)
    saved = tmp_path / "checkpoints" / "ga" / "polyak_gamma" / "FetchPush-v4" / "ga0" / "runs" / "gen000"
    # Killed after progress.csv's epoch 4 was written and before its checkpoint was: that is epoch 3's.
    checkpoint.save(saved / "ind000.npz", {"progress": {"epoch": 3}}, {})
    (saved / "ind002.npz").write_bytes(b"half a zip")
    text = report(tmp_path)
    base = "stopped ga/polyak_gamma/FetchPush-v4/ga0/runs/gen000"
    logged = "epoch 4, last test success 0.100, 360 s/epoch"
    assert f"{base}/ind000: {logged}; resumes after epoch 3 from ind000.npz" in text
    assert f"{base}/ind001: {logged}; no checkpoint: starts again at epoch 1" in text
    assert f"{base}/ind002: epoch 4" in text and "its checkpoint is unreadable" in text
    # Left: 2 epochs after ind000's checkpoint, 5 each for the other two: 12 x 360 s.
    assert "360 s per epoch measured): 1.2 h of one core" in text


def test_the_time_left_sums_every_ga_run_begun_and_says_how_many(tmp_path):
    """A run not yet drawn has no directory, so the bound can only cover the runs begun: it says so."""
    config = {"population_size": 2, "generations": 1, "train": {"task": "FetchPush-v4", "epochs": 5}}
    first, _ = _ga_run(tmp_path, "polyak_gamma", config)
    second, _ = _ga_run(tmp_path, "random", config)
    _progress(first / "runs" / "gen000" / "ind000", [0.1] * 5, seconds_per_epoch=360.0)
    _progress(second / "runs" / "gen000" / "ind000", [0.1] * 5, seconds_per_epoch=360.0)
    # Left in each run: ind000, stopped without a checkpoint (it starts again), and ind001, not
    # started: 4 trainings x 5 epochs x 360 s.
    assert "time left for the 2 GA runs begun, at most (every training to its cap, 360 s per epoch " \
           "measured): 2.0 h of one core" in report(tmp_path)


def test_the_trainings_table_has_a_row_per_training_and_none_for_a_cached_individual(tmp_path):
    directory, population = _ga_run(tmp_path, "polyak_gamma", {
        "population_size": 3, "generations": 2, "train": {"task": "FetchPush-v4", "epochs": 5}})
    _finished(directory / "runs" / "gen000" / "ind000", [0.5, 0.9, 0.8875])
    _progress(directory / "runs" / "gen000" / "ind001", [0.1, 0.2])
    served = [{**ind, "evaluation": "cache" if ind["index"] == 0 else "train", "parents": ["g000-i00", "g000-i02"]}
              for ind in population["individuals"]]
    write_json_atomic(directory / "gen001.json", {**population, "generation": 1, "individuals": served})
    _finished(directory / "runs" / "gen001" / "ind002", [0.1, 0.2, 0.3, 0.4, 0.3125])
    lines = trainings_table(tmp_path).splitlines()
    params = [f"polyak {ind['params']['polyak']}, gamma {ind['params']['gamma']}" for ind in population["individuals"]]
    run = "polyak_gamma FetchPush-v4 ga0"
    assert lines[2:] == [
        f"| {run} | 0 | 0 | {params[0]} | random | done | 3 | 2 | 0.9000 / 0.8875 | 10 |",
        f"| {run} | 0 | 1 | {params[1]} | random | stopped | 2 | - | 0.2000 / 0.2000 | 10 |",
        f"| {run} | 0 | 2 | {params[2]} | random | not started | 0 | - | - / - | - |",
        f"| {run} | 1 | 1 | {params[1]} | g000-i00 x g000-i02 | not started | 0 | - | - / - | - |",
        f"| {run} | 1 | 2 | {params[2]} | g000-i00 x g000-i02 | done | 5 | - | 0.4000 / 0.3125 | 10 |",
    ]
    assert trainings_table(tmp_path / "missing") == f"no GA run under {tmp_path / 'missing'}"


def test_the_trainings_table_names_each_train_seed_and_skips_generations_not_bred(tmp_path):
    """With train_seeds an individual has a row per seed, in seed order; a GA run's rows come in path
    order (ga/all before ga/polyak_gamma); generations 1 and 2 have no file yet and no row."""
    seeded, seeded_population = _ga_run(tmp_path, "all", {
        "population_size": 2, "generations": 3, "train_seeds": [4, 1], "fitness": "mean_epochs",
        "train": {"task": "FetchReach-v4", "epochs": 5}})
    plain, _ = _ga_run(tmp_path, "polyak_gamma", {
        "population_size": 2, "generations": 1, "train": {"task": "FetchPush-v4", "epochs": 5}})
    _finished(seeded / "runs" / "gen000" / "ind001" / "seed1", [0.9])
    _progress(plain / "runs" / "gen000" / "ind000", [0.1])
    rows = [line.split(" | ")[:6] for line in trainings_table(tmp_path).splitlines()[2:]]
    second = seeded_population["individuals"][1]["params"]
    assert [row[:3] for row in rows] == [["| all FetchReach-v4 ga0", "0", "0 seed 4"],
                                         ["| all FetchReach-v4 ga0", "0", "0 seed 1"],
                                         ["| all FetchReach-v4 ga0", "0", "1 seed 4"],
                                         ["| all FetchReach-v4 ga0", "0", "1 seed 1"],
                                         ["| polyak_gamma FetchPush-v4 ga0", "0", "0"],
                                         ["| polyak_gamma FetchPush-v4 ga0", "0", "1"]]
    assert rows[3][3:] == [f"polyak {second['polyak']}, gamma {second['gamma']}", "random", "done"]
    assert [row[5] for row in rows] == ["not started", "not started", "not started", "done", "stopped", "not started"]


def test_the_cli_prints_the_report(tmp_path):
    done = subprocess.run([sys.executable, "-m", "gaher", "status", str(tmp_path)], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0 and "nothing has run yet" in done.stdout
    done = subprocess.run([sys.executable, "-m", "gaher", "status", str(tmp_path), "--trainings"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.endswith(f"nothing has run yet\n\nno GA run under {tmp_path}\n")
