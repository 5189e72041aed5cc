"""Atomic writes (gaher.atomic), which the trainer, the GA and the analysis share."""

from __future__ import annotations

import math
import os

import pytest

from gaher.atomic import dumps_json, write_json_atomic, write_text_atomic


def test_write_text_atomic_replaces_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "sub" / "run.json"
    write_text_atomic(target, "one")
    write_text_atomic(target, "two")
    assert target.read_text() == "two"
    assert os.listdir(target.parent) == ["run.json"]
    assert target.stat().st_mode & 0o777 == 0o644


def test_json_is_sorted_indented_and_refuses_nan(tmp_path):
    write_json_atomic(tmp_path / "a.json", {"b": 1, "a": [0.5, None]})
    assert (tmp_path / "a.json").read_text() == '{\n  "a": [\n    0.5,\n    null\n  ],\n  "b": 1\n}\n'
    with pytest.raises(ValueError):
        dumps_json({"x": math.nan})


def test_a_failed_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "a.json"
    write_json_atomic(target, {"ok": True})
    with pytest.raises(ValueError):
        write_json_atomic(target, {"bad": math.inf})
    assert target.read_text() == '{\n  "ok": true\n}\n'
    assert os.listdir(tmp_path) == ["a.json"]
