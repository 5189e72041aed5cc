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


def _is_gaher_module(name: str) -> bool:
    path = SRC.parent.joinpath(*name.split("."))
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def imports(path: Path) -> set[str]:
    """Every module ``path`` imports, module-level or inside a function; `from gaher.ga import
    operators` counts as importing gaher.ga.operators."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            subs = {f"{node.module}.{a.name}" for a in node.names if _is_gaher_module(f"{node.module}.{a.name}")}
            names |= subs or {node.module}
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


def _module_name(path: Path) -> str:
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def test_the_package_has_no_import_cycle():
    """Every gaher import, module-level or inside a function, forms a graph without cycles
    (cli -> ga.cli -> cli was one: the train argv codec now lives with TrainConfig)."""
    modules = {_module_name(p): p for p in SRC.rglob("*.py")}
    graph = {name: {n for n in imports(path) if n in modules and n != name} for name, path in modules.items()}
    state: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                raise AssertionError(f"import cycle: {' -> '.join([*stack[stack.index(nxt):], nxt])}")
            if nxt not in state:
                visit(nxt, [*stack, nxt])
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
