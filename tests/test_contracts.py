"""Each file name and column that stages exchange is written once, in its owner module; every other
module and rule file imports it. The test reads the code's string literals (docstrings, comments,
help texts and error messages aside, which name a file for a reader) and fails on a copy."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SRC = REPO / "src" / "gaher"
RULES = REPO / "workflow" / "rules"

CONTRACTS = {
    # gaher.records: a training's files and progress.csv's columns
    "run.json": "records.py",
    "progress.csv": "records.py",
    "test/success_rate": "records.py",
    "wall_s": "records.py",
    # gaher.layout: a GA run's files and the tables' names
    "config.json": "layout.py",
    "assessed.json": "layout.py",
    "best.json": "layout.py",
    "ga_progress.csv": "layout.py",
    "ga_best.csv": "layout.py",
    "table_params": "layout.py",
    "table_epochs": "layout.py",
    "table_paired": "layout.py",
    "table_search": "layout.py",
}


def _python_literals(path: Path) -> list[tuple[int, str]]:
    """(line, text) of every string literal of a module except docstrings, help texts (argparse's, and
    TrainConfig's _option) and the messages of raised errors."""
    tree = ast.parse(path.read_text())
    skip: set[int] = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list):
            for i, stmt in enumerate(body):
                # a docstring, or the attribute docstring after an assignment
                if isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and \
                        (i == 0 or isinstance(body[i - 1], (ast.Assign, ast.AnnAssign))):
                    skip.add(id(stmt.value))
        if isinstance(node, ast.keyword) and node.arg in ("help", "description"):
            skip.update(id(n) for n in ast.walk(node.value))
        if isinstance(node, ast.Raise) or (isinstance(node, ast.Call) and getattr(node.func, "id", "") == "_option"):
            skip.update(id(n) for n in ast.walk(node))
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in skip]


_QUOTED = re.compile(r"""(?:f?"(?:[^"\\]|\\.)*"|f?'(?:[^'\\]|\\.)*')""")


def _rule_literals(path: Path) -> list[tuple[int, str]]:
    """(line, text) of every quoted string of a rule file outside comments and docstrings."""
    found = []
    in_docstring = False
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if line.count('"""') % 2 == 1:
            in_docstring = not in_docstring
            continue
        if in_docstring or line.lstrip().startswith('"""') or line.lstrip().startswith("#"):
            continue
        # a report item's caption file (workflow/report/) is named after its table for a reader
        found += [(number, m.group()) for m in _QUOTED.finditer(line) if "../report/" not in m.group()]
    return found


def _copies(name: str, owner: str) -> list[str]:
    pattern = re.compile(rf"(?<!\w){re.escape(name)}")  # progress.csv, not ga_progress.csv
    places = []
    for path in sorted(SRC.rglob("*.py")):
        if path.name == owner and path.parent == SRC:
            continue
        places += [f"{path.relative_to(REPO)}:{n}" for n, text in _python_literals(path) if pattern.search(text)]
    for path in sorted(RULES.glob("*.smk")):
        places += [f"{path.relative_to(REPO)}:{n}" for n, text in _rule_literals(path) if pattern.search(text)]
    return places


@pytest.mark.parametrize(("name", "owner"), sorted(CONTRACTS.items()))
def test_each_exchanged_name_is_written_only_by_its_owner(name, owner):
    assert any(name in text for _, text in _python_literals(SRC / owner)), f"{owner} no longer defines {name}"
    assert _copies(name, owner) == [], f"{name!r} is gaher/{owner}'s: import it instead"


def test_the_scan_finds_a_copy(tmp_path, monkeypatch):
    """The check above can fail: a module that types a file name of its own is found."""
    copy = tmp_path / "gaher"
    copy.mkdir()
    (copy / "mine.py").write_text('"""A module."""\nPATH = "runs/best.json"\n')
    monkeypatch.setattr(f"{__name__}.SRC", copy)
    monkeypatch.setattr(f"{__name__}.RULES", tmp_path)
    monkeypatch.setattr(f"{__name__}.REPO", tmp_path)
    (tmp_path / "x.smk").write_text('rule a:\n    output:\n        res("tables/ga_best.csv"),\n')
    assert _copies("best.json", "layout.py") == ["gaher/mine.py:2"]
    assert _copies("ga_best.csv", "layout.py") == ["x.smk:3"]


def test_the_readme_layout_names_every_module_of_the_package():
    layout_block = (REPO / "README.md").read_text().split("## Layout", 1)[1].split("```", 2)[1]
    modules = {p.stem for p in SRC.rglob("*.py") if p.stem not in ("__init__", "__main__")}
    missing = sorted(m for m in modules if not re.search(rf"\b{m}\b", layout_block))
    assert missing == [], f"README's layout does not name: {missing}"
