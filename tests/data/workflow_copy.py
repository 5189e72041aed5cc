"""A copy of the workflow (Snakefile, profiles, rules, configs, the report) in a temporary directory.

Snakemake writes .snakemake/ (locks, metadata) into its working directory: the tests run it in such a
copy, which is also what a fresh clone looks like (the gaher package is installed, not copied).
"""

from __future__ import annotations

import shutil
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
TINY = REPO / "tests" / "data" / "tiny_config.yaml"
TINY_SEARCH_SCHEMES = REPO / "tests" / "data" / "tiny_search_schemes.yaml"


def copy_workflow(dst: Path) -> Path:
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake", "results")
    dst.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "Snakefile", dst / "Snakefile")
    for name in ("profiles", "workflow", "config", "paper"):
        shutil.copytree(REPO / name, dst / name, ignore=ignore)
    (dst / "tests" / "data").mkdir(parents=True)
    for path in (TINY, TINY_SEARCH_SCHEMES):
        shutil.copy(path, dst / "tests" / "data" / path.name)
    return dst
