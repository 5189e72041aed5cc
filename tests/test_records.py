"""gaher.records.check_run_files: a finished training whose files disagree is named, one line."""

import json

import pytest

from gaher.records import RecordError, check_run_files

HEADER = "epoch,env_steps,episodes,updates,wall_s,test/success_rate,train/success_rate,test/mean_Q,"
HEADER += "train/critic_loss,train/actor_loss\n"


def _run(tmp_path, epochs_run=2, rows=2, status="ok"):
    (tmp_path / "run.json").write_text(json.dumps({"config": {}, "stop_at": 0.85, "status": status,
                                                   "epochs_run": epochs_run}))
    (tmp_path / "progress.csv").write_text(HEADER + "".join(f"{e},0,0,0,0,0,0,0,0,0\n" for e in range(1, rows + 1)))
    return tmp_path


def test_a_consistent_run_a_cache_stub_and_a_missing_run_pass(tmp_path):
    (tmp_path / "a").mkdir()
    check_run_files(_run(tmp_path / "a", 2, 2))
    (tmp_path / "stub").mkdir()
    (tmp_path / "stub" / "run.json").write_text(json.dumps({"status": "cached", "cached_from": "g000-i01"}))
    check_run_files(tmp_path / "stub")
    check_run_files(tmp_path / "nothing")


def test_a_progress_csv_truncated_to_its_header_is_named(tmp_path):
    _run(tmp_path, epochs_run=2, rows=0)
    with pytest.raises(RecordError, match=r"progress.csv has 0 epoch row\(s\), .*run.json says the run ran 2"):
        check_run_files(tmp_path)


def test_a_run_json_with_garbage_appended_is_named(tmp_path):
    _run(tmp_path)
    with (tmp_path / "run.json").open("a") as handle:
        handle.write("}}garbage")
    with pytest.raises(RecordError, match=r"cannot read .*run\.json"):
        check_run_files(tmp_path)


def test_a_run_that_diverged_in_its_first_epoch_needs_no_progress_csv(tmp_path):
    _run(tmp_path, epochs_run=0, rows=0, status="diverged")
    (tmp_path / "progress.csv").unlink()
    check_run_files(tmp_path)
