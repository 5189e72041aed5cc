"""Checkpoint and resume: a killed training continues where it stopped and ends byte for byte as an
uninterrupted one; a checkpoint of other options is refused, a damaged one never taken."""

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gaher import checkpoint as ckpt
from gaher.config import TrainConfig
from gaher.records import RUN_JSON, WALL_CLOCK_COLUMNS, WEIGHTS_NPZ
from gaher.trainer import _exclusive, train

# Slow enough per epoch (about a second) that a kill after epoch 2 lands before epoch 4 ends.
TINY = {"task": "FetchReach-v4", "epochs": 4, "n_cycles": 6, "n_batches": 20, "batch_size": 64,
        "n_test_rollouts": 1, "hidden": (32, 32), "stop": False, "seed": 5}
RUN_WALL_CLOCK = ("wall_s",)


def _argv(options: dict, out: Path) -> list[str]:
    argv = [sys.executable, "-m", "gaher", "train", "--out", str(out), "--save-weights", "--no-stop"]
    for name, value in options.items():
        if name == "stop":
            continue
        values = value if isinstance(value, tuple) else (value,)
        argv += [f"--{name.replace('_', '-')}", *map(str, values)]
    return argv


def _without_wall_clock(run_dir: Path) -> tuple[list[list[str]], dict, dict[str, np.ndarray]]:
    """progress.csv, run.json and the weights of a run, wall-clock columns and fields dropped."""
    lines = [line.split(",") for line in (run_dir / "progress.csv").read_text().splitlines()]
    keep = [i for i, name in enumerate(lines[0]) if name not in WALL_CLOCK_COLUMNS]
    progress = [[row[i] for i in keep] for row in lines]
    record = {k: v for k, v in json.loads((run_dir / RUN_JSON).read_text()).items() if k not in RUN_WALL_CLOCK}
    with np.load(run_dir / WEIGHTS_NPZ) as weights:
        arrays = {name: weights[name] for name in weights.files}
    return progress, record, arrays


def _assert_same_run(a: Path, b: Path) -> None:
    progress_a, record_a, weights_a = _without_wall_clock(a)
    progress_b, record_b, weights_b = _without_wall_clock(b)
    assert progress_a == progress_b
    assert record_a == record_b
    assert sorted(weights_a) == sorted(weights_b)
    for name, array in weights_a.items():
        assert array.tobytes() == weights_b[name].tobytes(), name


def _kill_after_epoch(argv: list[str], run_dir: Path, epoch: int) -> int:
    """Start a training, SIGKILL it once its checkpoint holds ``epoch`` or later (before the run
    ends) and return the checkpoint's epoch (a slow poll may first see a later one)."""
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    checkpoint = run_dir / ckpt.CHECKPOINT_NAME
    deadline = time.monotonic() + 120
    seen = 0
    try:
        while time.monotonic() < deadline and process.poll() is None:
            if checkpoint.exists():
                with contextlib.suppress(ckpt.CheckpointError):  # a reader never sees half a file; belt and braces
                    seen = ckpt.load(checkpoint).meta["progress"]["epoch"]
                if seen >= epoch:
                    break
            time.sleep(0.01)
        assert process.poll() is None, "the training ended before it could be killed"
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait(timeout=30)
    assert process.returncode == -signal.SIGKILL
    return ckpt.load(checkpoint).meta["progress"]["epoch"]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_training_killed_after_epoch_2_resumes_to_the_uninterrupted_run_byte_for_byte(tmp_path, workers):
    options = {**TINY, "workers": workers}
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    done = subprocess.run(_argv(options, whole), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr

    at = _kill_after_epoch(_argv(options, killed), killed, epoch=2)
    assert at in (2, 3) and not (killed / RUN_JSON).exists()
    rerun = subprocess.run(_argv(options, killed), capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert "resumed from" in rerun.stderr and f"after epoch {at} of 4" in rerun.stderr
    # Only the remaining epochs were trained.
    assert f"epoch {at + 1}/4" in rerun.stderr and f"epoch {at}/4" not in rerun.stderr
    _assert_same_run(whole, killed)
    # The finished run's checkpoint is gone; none was ever left in the uninterrupted run's directory.
    assert not (killed / ckpt.CHECKPOINT_NAME).exists() and not (whole / ckpt.CHECKPOINT_NAME).exists()


class _Interrupt(BaseException):
    """Stands for a kill between two epochs, raised from the log callback."""


def _interrupt_after(epoch: int):
    def log(message: str) -> None:
        if f"epoch {epoch + 1}/" in message:
            raise _Interrupt
    return log


def _interrupted(cfg: TrainConfig, out: Path, checkpoint: Path, epoch: int) -> None:
    with pytest.raises(_Interrupt):
        train(cfg, out, log=_interrupt_after(epoch), checkpoint=checkpoint)
    assert ckpt.load(checkpoint).meta["progress"]["epoch"] == epoch


def test_a_checkpoint_of_other_options_is_refused_naming_the_option(tmp_path):
    cfg = TrainConfig.from_dict({**TINY, "epochs": 3, "n_cycles": 1})
    checkpoint = tmp_path / "elsewhere" / "run.npz"
    _interrupted(cfg, tmp_path / "run", checkpoint, epoch=1)
    changed = {**TINY, "epochs": 3, "n_cycles": 1, "q_lr": 0.002}
    argv = [*_argv(changed, tmp_path / "run"), "--checkpoint", str(checkpoint)]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "config.q_lr = 0.001" in lines[0] and "0.002" in lines[0], done.stderr
    assert checkpoint.exists()  # refused, not consumed
    with pytest.raises(ckpt.CheckpointError, match=r"versions\.torch"):
        saved = ckpt.load(checkpoint)
        ckpt.check_matches(checkpoint, saved, {"versions": {**saved.meta["versions"], "torch": "0.0"}})


def test_a_truncated_checkpoint_is_never_taken(tmp_path):
    cfg = TrainConfig.from_dict({**TINY, "epochs": 3, "n_cycles": 1})
    checkpoint = tmp_path / "ckpt.npz"
    _interrupted(cfg, tmp_path / "run", checkpoint, epoch=2)
    data = checkpoint.read_bytes()
    checkpoint.write_bytes(data[: len(data) // 2])
    with pytest.raises(ckpt.CheckpointError, match="unreadable"):
        ckpt.load(checkpoint)
    messages: list[str] = []
    train(cfg, tmp_path / "run", log=messages.append, checkpoint=checkpoint, save_weights=True)
    assert any("ignoring the checkpoint" in m for m in messages)
    assert [m for m in messages if "epoch 1/3" in m], "the run did not start again from epoch 0"
    train(cfg, tmp_path / "whole", log=lambda m: None, save_weights=True)
    _assert_same_run(tmp_path / "whole", tmp_path / "run")


def test_an_in_process_interruption_resumes_to_the_same_run_with_finer_tests(tmp_path):
    cfg = TrainConfig.from_dict({**TINY, "epochs": 3, "n_cycles": 2, "test_every_cycles": 1})
    checkpoint = tmp_path / "ckpt.npz"
    _interrupted(cfg, tmp_path / "run", checkpoint, epoch=1)
    train(cfg, tmp_path / "run", log=lambda m: None, checkpoint=checkpoint, save_weights=True)
    train(cfg, tmp_path / "whole", log=lambda m: None, save_weights=True)
    _assert_same_run(tmp_path / "whole", tmp_path / "run")
    assert (tmp_path / "run" / "fine_tests.csv").read_text() == (tmp_path / "whole" / "fine_tests.csv").read_text()
    assert not checkpoint.exists()


def test_a_new_run_never_mixes_with_the_finished_run_in_its_directory(tmp_path):
    out = tmp_path / "run"
    train(TrainConfig.from_dict({**TINY, "epochs": 1, "n_cycles": 1, "seed": 0}), out, log=lambda m: None)
    assert (out / RUN_JSON).exists()
    with pytest.raises(_Interrupt):
        train(TrainConfig.from_dict({**TINY, "epochs": 3, "n_cycles": 1, "seed": 1}), out, log=_interrupt_after(1))
    assert not (out / RUN_JSON).exists()  # the old seed-0 record went before the new run wrote
    assert len((out / "progress.csv").read_text().splitlines()) == 3  # header, epochs 1-2 of the new run


def test_a_second_training_into_the_same_directory_is_refused(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    with _exclusive(out):
        done = subprocess.run(_argv({**TINY, "epochs": 1}, out), capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert str(out) in done.stderr and "another gaher train" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_params_from_with_an_out_of_range_value_names_the_file_and_the_field(tmp_path):
    params = tmp_path / "best.json"
    params.write_text(json.dumps({"params": {"gamma": 1.5}}))
    done = subprocess.run([sys.executable, "-m", "gaher", "train", "--out", str(tmp_path / "run"),
                           "--params-from", str(params)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert str(params) in done.stderr and "gamma" in done.stderr


@pytest.mark.slow
def test_a_door_training_resumes_to_the_uninterrupted_run(tmp_path):
    """DoorOpening keeps a second random stream (robosuite's); the checkpoint carries it."""
    cfg = TrainConfig.from_dict({**TINY, "task": "DoorOpening-v0", "epochs": 2, "n_cycles": 1, "n_batches": 2})
    checkpoint = tmp_path / "ckpt.npz"
    _interrupted(cfg, tmp_path / "run", checkpoint, epoch=1)
    train(cfg, tmp_path / "run", log=lambda m: None, checkpoint=checkpoint, save_weights=True)
    train(cfg, tmp_path / "whole", log=lambda m: None, save_weights=True)
    _assert_same_run(tmp_path / "whole", tmp_path / "run")
    assert (tmp_path / "run" / "episode_stats.csv").read_text() == (
        tmp_path / "whole" / "episode_stats.csv").read_text()


def test_ctrl_c_stops_a_training_with_one_line_and_keeps_its_checkpoint(tmp_path):
    out = tmp_path / "run"
    process = subprocess.Popen(_argv(TINY, out), stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not (out / ckpt.CHECKPOINT_NAME).exists() and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.01)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    lines = [line for line in stderr.splitlines() if " epoch " not in line and "checkpoint " not in line]
    assert lines == ["gaher train: interrupted"], stderr
    assert (out / ckpt.CHECKPOINT_NAME).exists() and not (out / RUN_JSON).exists()
