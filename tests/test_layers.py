"""Layers keep to themselves: the GA and the analysis never import the trainer, torch or MuJoCo,
nor each other's internals; the figures never import the report's macro module."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "gaher"
TRAINER = ("gaher.trainer", "gaher.ddpg", "gaher.her", "gaher.rollout", "gaher.normalizer", "gaher.envs",
           "gaher.tasks", "torch", "mujoco", "robosuite", "gymnasium")


def imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def _offending(package: str, forbidden: tuple[str, ...]) -> dict[str, list[str]]:
    found = {}
    for path in sorted((SRC / package).glob("*.py")):
        bad = sorted(n for n in imports(path) if n.startswith(forbidden))
        if bad:
            found[path.name] = bad
    return found


def test_the_ga_imports_neither_the_trainer_nor_the_analysis():
    assert _offending("ga", (*TRAINER, "gaher.analysis")) == {}


def test_the_analysis_imports_neither_the_trainer_nor_the_ga():
    assert _offending("analysis", (*TRAINER, "gaher.ga")) == {}


def test_plots_do_not_import_the_report_macros():
    assert "gaher.analysis.numbers" not in imports(SRC / "analysis" / "plots.py")


@pytest.mark.parametrize("module", ["gaher.ga.cli", "gaher.analysis.cli", "gaher.status"])
def test_the_ga_and_analysis_commands_run_without_loading_torch(module):
    code = f"import sys, {module}; print(sorted(m for m in ('torch', 'mujoco', 'robosuite') if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"
