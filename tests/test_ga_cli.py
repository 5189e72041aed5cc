"""The CLI steps as the workflow runs them, with a fake trainer writing run.json."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from gaher.atomic import write_json_atomic
from gaher.cli import parse_train_args
from gaher.config import TrainConfig
from gaher.ga.cli import main, run_training

CONFIG = {
    "population_size": 6,
    "generations": 3,
    "searched": ["polyak", "gamma"],
    # Three polyak values and two gamma values: duplicates, so the cache is exercised.
    "bounds": {"polyak": [0.3, 0.302], "gamma": [0.9, 0.901]},
    "elitism": 1,
    "seed": 11,
    "train_seed": 2,
    "train": {"task": "FetchReach-v4", "epochs": 5},
}


@pytest.fixture
def trainer(monkeypatch):
    """A stand-in for `gaher train`, which `gaher ga evaluate` runs as a process: it parses the
    command line as the real one does, then writes a run.json with epochs to threshold from polyak."""
    calls: list[tuple[TrainConfig, Path]] = []

    def run(command: list[str]) -> int:
        assert command[:4] == [sys.executable, "-m", "gaher", "train"]
        cfg, args = parse_train_args(command[4:])
        out_dir = args.out
        calls.append((cfg, out_dir))
        epochs = 1 + round(1000 * (cfg.polyak - 0.3)) * 2 + round(1000 * (cfg.gamma - 0.9))
        record = {"status": "ok", "epochs_to_threshold": epochs if epochs <= cfg.epochs else None,
                  "env_steps_to_threshold": 1000 * epochs if epochs <= cfg.epochs else None,
                  "epochs_run": min(epochs, cfg.epochs), "config": cfg.to_dict()}
        write_json_atomic(out_dir / "run.json", record)
        return 0

    monkeypatch.setattr("gaher.ga.cli.run_training", run)
    return calls


def run_dirs(generation: int, n: int) -> list[str]:
    return [f"runs/g{generation:03d}/i{i:02d}" for i in range(n)]


def evaluate_and_assess(generation: int) -> None:
    population = f"gen{generation:03d}.json"
    dirs = run_dirs(generation, len(json.loads(Path(population).read_text())["individuals"]))
    for i, run_dir in enumerate(dirs):
        assert main(["evaluate", "--population", population, "--index", str(i), "--out", run_dir]) == 0
    assert main(["assess", "--population", population, "--runs", *dirs,
                 "--out", f"gen{generation:03d}.assessed.json"]) == 0


def whole_run(workdir: Path, monkeypatch) -> dict[str, bytes]:
    workdir.mkdir()
    monkeypatch.chdir(workdir)
    Path("ga.yaml").write_text(yaml.safe_dump(CONFIG))
    assert main(["init", "--config", "ga.yaml", "--out", "gen000.json"]) == 0
    for generation in range(3):
        evaluate_and_assess(generation)
        if generation < 2:
            assert main(["breed", "--assessed", f"gen{generation:03d}.assessed.json",
                         "--out", f"gen{generation + 1:03d}.json"]) == 0
    assert main(["best", "--assessed", *(f"gen{g:03d}.assessed.json" for g in range(3)),
                 "--out", "best.json"]) == 0
    return {p.name: p.read_bytes() for p in sorted(workdir.glob("*.json"))}


def test_the_steps_twice_give_byte_identical_files(tmp_path, monkeypatch, trainer, capsys):
    first = whole_run(tmp_path / "a", monkeypatch)
    trainings = len(trainer)
    second = whole_run(tmp_path / "b", monkeypatch)
    assert list(first) == ["best.json", "gen000.assessed.json", "gen000.json", "gen001.assessed.json",
                           "gen001.json", "gen002.assessed.json", "gen002.json"]
    assert first == second
    # Six distinct (polyak, gamma) values at most: the cache kept training to those.
    assert 1 <= trainings <= 6 and len(trainer) == 2 * trainings
    cfg, out_dir = trainer[0]
    gen0 = json.loads(first["gen000.json"])
    assert out_dir == Path("runs/g000/i00")
    assert (cfg.seed, cfg.task, cfg.epochs) == (2, "FetchReach-v4", 5)
    assert {k: getattr(cfg, k) for k in gen0["individuals"][0]["params"]} == gen0["individuals"][0]["params"]
    best = json.loads(first["best.json"])
    assert first["best.json"].decode() in capsys.readouterr().out  # best also prints it
    assert best["fitness"] == max(ind["fitness"] for g in range(3)
                                  for ind in json.loads(first[f"gen{g:03d}.assessed.json"])["individuals"])


def test_cached_individuals_get_a_stub_and_no_training(tmp_path, monkeypatch, trainer):
    whole_run(tmp_path / "a", monkeypatch)
    gen1 = json.loads(Path("gen001.json").read_text())
    cached = [(i, ind) for i, ind in enumerate(gen1["individuals"]) if ind["evaluation"] == "cache"]
    assert cached  # the elite at least
    i, ind = cached[0]
    stub = json.loads(Path(f"runs/g001/i{i:02d}/run.json").read_text())
    assert stub == {"status": "cached", "cached_from": ind["cached_from"], "individual": ind["id"]}
    assert not any(out_dir == Path(f"runs/g001/i{i:02d}") for _, out_dir in trainer)
    assessed = json.loads(Path("gen001.assessed.json").read_text())["individuals"][i]
    source = assessed["fitness_from"]
    assert source == ind["cached_from"] and assessed["run"] == f"runs/g{int(source[1:4]):03d}/i{source[-2:]}"


def test_a_failed_run_stops_assess_naming_the_run(tmp_path, monkeypatch, trainer, capsys):
    (tmp_path / "w").mkdir()
    monkeypatch.chdir(tmp_path / "w")
    Path("ga.json").write_text(json.dumps(CONFIG))
    assert main(["init", "--config", "ga.json", "--out", "gen000.json"]) == 0
    dirs = run_dirs(0, 6)
    for i, run_dir in enumerate(dirs):
        assert main(["evaluate", "--population", "gen000.json", "--index", str(i), "--out", run_dir]) == 0
    gen0 = json.loads(Path("gen000.json").read_text())
    bad = next(i for i, ind in enumerate(gen0["individuals"]) if ind["evaluation"] == "train")
    record = json.loads(Path(dirs[bad], "run.json").read_text())
    Path(dirs[bad], "run.json").write_text(json.dumps({**record, "status": "error", "message": "boom"}))
    capsys.readouterr()
    assert main(["assess", "--population", "gen000.json", "--runs", *dirs, "--out", "a.json"]) == 2
    err = capsys.readouterr().err
    assert f"run {dirs[bad]} (individual g000-i{bad:02d}) failed (status 'error'): boom" in err
    assert not Path("a.json").exists()

    Path(dirs[bad], "run.json").unlink()
    assert main(["assess", "--population", "gen000.json", "--runs", *dirs, "--out", "a.json"]) == 2
    assert f"run {dirs[bad]} (individual g000-i{bad:02d}): no run.json" in capsys.readouterr().err
    assert main(["assess", "--population", "gen000.json", "--runs", *dirs[:5], "--out", "a.json"]) == 2
    assert "5 run directories given for the 6 individuals" in capsys.readouterr().err


def test_evaluate_reports_a_failed_training(tmp_path, monkeypatch, capsys):
    def run(command):
        # `gaher train` exits 1 when its training failed (run.json then has status 'error').
        return 1

    monkeypatch.setattr("gaher.ga.cli.run_training", run)
    write_json_atomic(tmp_path / "ga.json", {"population_size": 2, "generations": 1})
    assert main(["init", "--config", str(tmp_path / "ga.json"), "--out", str(tmp_path / "gen000.json")]) == 0
    assert main(["evaluate", "--population", str(tmp_path / "gen000.json"), "--index", "0",
                 "--out", str(tmp_path / "r")]) == 1
    err = capsys.readouterr().err
    assert "training of g000-i00 in" in err and "(gaher train exit code 1)" in err
    assert main(["evaluate", "--population", str(tmp_path / "gen000.json"), "--index", "2",
                 "--out", str(tmp_path / "r")]) == 2
    assert "--index 2 is outside 0..1" in capsys.readouterr().err


def test_evaluate_says_a_training_was_stopped_by_a_signal(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr("gaher.ga.cli.run_training", lambda command: -signal.SIGTERM)
    write_json_atomic(tmp_path / "ga.json", {"population_size": 2, "generations": 1})
    assert main(["init", "--config", str(tmp_path / "ga.json"), "--out", str(tmp_path / "gen000.json")]) == 0
    assert main(["evaluate", "--population", str(tmp_path / "gen000.json"), "--index", "0",
                 "--out", str(tmp_path / "r")]) == 128 + signal.SIGTERM
    assert "training of g000-i00 in" in capsys.readouterr().err


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_a_step_stopped_by_a_signal_stops_its_training(tmp_path, signum):
    """Snakemake, a scheduler or a user stopping `gaher ga evaluate` stops the training it runs, which
    would otherwise go on writing into the run directory that the rerun clears."""
    pid_file = tmp_path / "training.pid"
    training = f"import os, time; open({str(pid_file)!r}, 'w').write(str(os.getpid())); time.sleep(120)"
    step = subprocess.Popen([sys.executable, "-c", "import sys; from gaher.ga.cli import run_training; "
                             f"sys.exit(run_training([sys.executable, '-c', {training!r}]))"])
    try:
        deadline = time.monotonic() + 60
        while not pid_file.exists() or not pid_file.read_text():
            assert time.monotonic() < deadline, "the training never started"
            time.sleep(0.05)
        step.send_signal(signum)
        step.wait(timeout=30)
        with pytest.raises(ProcessLookupError):  # ended, and reaped by the step
            os.kill(int(pid_file.read_text()), 0)
    finally:
        step.kill()
        if pid_file.exists() and pid_file.read_text():
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(pid_file.read_text()), signal.SIGKILL)


def _running(pid: int) -> bool:
    """Whether the process runs (a zombie waiting for a parent to reap it has ended)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state not in ("Z", "X")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_a_step_killed_by_sigkill_stops_its_training(tmp_path):
    """A SIGKILL cannot be passed on: the kernel stops the training when its step dies."""
    pid_file = tmp_path / "training.pid"
    training = f"import os, time; open({str(pid_file)!r}, 'w').write(str(os.getpid())); time.sleep(120)"
    step = subprocess.Popen([sys.executable, "-c", "import sys; from gaher.ga.cli import run_training; "
                             f"sys.exit(run_training([sys.executable, '-c', {training!r}]))"])
    try:
        deadline = time.monotonic() + 60
        while not pid_file.exists() or not pid_file.read_text():
            assert time.monotonic() < deadline, "the training never started"
            time.sleep(0.05)
        pid = int(pid_file.read_text())
        step.kill()
        step.wait(timeout=30)
        deadline = time.monotonic() + 10
        while _running(pid):
            assert time.monotonic() < deadline, "the training outlived its killed step"
            time.sleep(0.05)
    finally:
        step.kill()
        if pid_file.exists() and pid_file.read_text():
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(pid_file.read_text()), signal.SIGKILL)


def test_a_signal_while_the_training_starts_reaches_the_training():
    """A SIGTERM that comes before the training's process exists is kept and passed on once it does,
    rather than killing the step alone."""
    step = subprocess.run(
        [sys.executable, "-c", "import os, signal, subprocess, sys\n"
         "from gaher.ga import cli\n"
         "start = subprocess.Popen\n"
         "def signalled_start(*args, **kwargs):\n"
         "    os.kill(os.getpid(), signal.SIGTERM)\n"
         "    return start(*args, **kwargs)\n"
         "subprocess.Popen = signalled_start\n"
         "print(cli.run_training([sys.executable, '-c', 'import time; time.sleep(30)']))\n"],
        capture_output=True, text=True, timeout=60)
    assert (step.returncode, step.stdout.strip()) == (0, str(-signal.SIGTERM)), step.stderr


def test_a_step_called_from_another_thread_still_trains():
    """Signal handlers can be set from the main thread only: elsewhere the step trains without them."""
    codes: list[int] = []
    worker = threading.Thread(target=lambda: codes.append(
        run_training([sys.executable, "-c", "raise SystemExit(3)"])))
    worker.start()
    worker.join(timeout=60)
    assert codes == [3]


def test_init_refuses_a_bad_config(tmp_path, capsys):
    (tmp_path / "ga.yaml").write_text("population_size: 1\n")
    assert main(["init", "--config", str(tmp_path / "ga.yaml"), "--out", str(tmp_path / "g.json")]) == 2
    assert "population_size = 1 must be an integer >= 2" in capsys.readouterr().err
    assert not (tmp_path / "g.json").exists()


def test_run_synthetic_writes_the_same_files_as_the_steps(tmp_path, capsys):
    (tmp_path / "ga.yaml").write_text("population_size: 4\ngenerations: 2\nsearched: [polyak]\n")
    assert main(["run", "--config", str(tmp_path / "ga.yaml"), "--fitness", "synthetic-distance",
                 "--out", str(tmp_path / "out")]) == 0
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == ["best.json", "gen000.assessed.json", "gen000.json", "gen001.assessed.json", "gen001.json"]
    best = json.loads(capsys.readouterr().out)
    assert best == json.loads((tmp_path / "out" / "best.json").read_text())
    assert best["status"] == "synthetic" and 0 < best["fitness"] <= 1


def test_python_dash_m_works():
    result = subprocess.run([sys.executable, "-m", "gaher.ga", "--help"], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 0
    assert "init" in result.stdout and "breed" in result.stdout
