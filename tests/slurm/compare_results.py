"""Two result trees of the same config are the same: every raw log and table, wall-clock fields aside.

Usage: python tests/slurm/compare_results.py LOCAL_RESULTS SLURM_RESULTS
Exit 0 and a one-line summary when they agree; 1 and the first differences otherwise.
"""

from __future__ import annotations

import csv
import io
import json
import sys
from pathlib import Path

WALL = {"wall_s"}


def _json(path: Path) -> object:
    data = json.loads(path.read_text())
    if isinstance(data, dict):
        data = {k: v for k, v in data.items() if k not in WALL}
    return data


def _csv(path: Path) -> list[dict[str, str]]:
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    return [{k: v for k, v in row.items() if k not in WALL} for row in rows]


def compare(a: Path, b: Path) -> list[str]:
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file() and p.suffix in (".json", ".csv")
                   and p.relative_to(a).parts[0] in ("ga", "runs", "tables"))
    other = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file() and p.suffix in (".json", ".csv")
                   and p.relative_to(b).parts[0] in ("ga", "runs", "tables"))
    problems = [f"only in {a}: {p}" for p in sorted(set(files) - set(other))]
    problems += [f"only in {b}: {p}" for p in sorted(set(other) - set(files))]
    for rel in sorted(set(files) & set(other)):
        read = _json if rel.suffix == ".json" else _csv
        if read(a / rel) != read(b / rel):
            problems.append(f"differs: {rel}")
    if not files:
        problems.append(f"no raw logs or tables under {a}")
    return problems or [f"{len(files)} files agree (raw logs and tables, wall-clock fields aside)"]


def main() -> int:
    a, b = map(Path, sys.argv[1:3])
    lines = compare(a, b)
    print("\n".join(lines[:20]))
    return 0 if len(lines) == 1 and lines[0].endswith("aside)") else 1


if __name__ == "__main__":
    sys.exit(main())
