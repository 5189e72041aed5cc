"""paper/report.tex types nothing: every graphic, table and number it includes is a rule's output.

The digit rule checked here: outside comments, a digit may appear in report.tex only inside a
square-bracket option group ([11pt], [width=0.9\\linewidth], [htbp]), where LaTeX lengths and
options live. Every number of the prose and captions is a macro of the generated numbers.tex.
"""

from __future__ import annotations

import re
import subprocess

import pandas as pd
from data.analysis.fake_logs import REPO, SNAKEMAKE
from data.workflow_copy import copy_workflow

from gaher.analysis import logs, tables
from gaher.analysis.numbers import numbers_tex, report_numbers

REPORT = REPO / "paper/report.tex"
ANALYSIS_SMK = [REPO / "workflow/rules" / name for name in ("aggregate.smk", "plots.smk", "paper.smk")]


def tex_without_comments() -> str:
    return re.sub(r"(?<!\\)%.*", "", REPORT.read_text(encoding="utf-8"))


def includes() -> dict[str, list[str]]:
    text = tex_without_comments()
    inputs = re.findall(r"\\input\s*\{([^}]+)\}", text)
    return {
        "graphics": re.findall(r"\\includegraphics\s*(?:\[[^\]]*\])?\{([^}]+)\}", text),
        "tables": [p for p in inputs if p.startswith("tables/")],
        "numbers": [p for p in inputs if p.startswith("paper/")],
        "other": [p for p in inputs if not p.startswith(("tables/", "paper/"))],
    }


def test_report_includes_only_outputs_of_the_analysis_rules(tmp_path):
    found = includes()
    assert found["graphics"] and found["tables"] and found["numbers"] == ["paper/numbers.tex"]
    assert found["other"] == []
    results = tmp_path / "results"
    override = tmp_path / "override.yaml"
    override.write_text(f"results_dir: {results}\n")
    wf = copy_workflow(tmp_path / "wf")
    proc = subprocess.run(
        [SNAKEMAKE, "--summary", str(results / "paper/report.pdf"), "--configfile", str(override)],
        cwd=wf, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = [line.split("\t") for line in proc.stdout.splitlines() if line.startswith(str(results))]
    rule_of = {row[0]: row[2] for row in rows}
    analysis_rules = {m for path in ANALYSIS_SMK for m in re.findall(r"^rule (\w+):", path.read_text(), re.M)}
    for rel in found["graphics"] + found["tables"] + found["numbers"]:
        path = str(results / rel)
        assert path in rule_of, f"report.tex includes {rel}, which no rule makes"
        assert rule_of[path] in analysis_rules, f"{rel} is made by {rule_of[path]}, not an analysis rule"


def test_report_types_no_digit_outside_option_groups():
    text = re.sub(r"\[[^\[\]]*\]", "", tex_without_comments())
    offending = [line.strip() for line in text.splitlines() if re.search(r"\d", line)]
    assert offending == [], f"digits outside [...] options: {offending}"


def test_every_macro_of_the_report_is_generated_even_for_an_empty_config():
    def empty(columns: list[str] | tuple[str, ...]) -> pd.DataFrame:
        return pd.DataFrame(columns=list(columns))

    numbers = report_numbers(empty(logs.RUN_COLUMNS), empty(logs.RUN_COLUMNS), empty(logs.GA_BEST_COLUMNS),
                             empty(logs.GA_PROGRESS_COLUMNS), empty(tables.EPOCHS_COLUMNS), "none", 10, 0.95)
    numbers_tex(numbers)  # valid macro names
    # Standard LaTeX commands in report.tex are lower case; every capitalised one is a number macro.
    used = set(re.findall(r"\\([A-Z][A-Za-z]*)", tex_without_comments()))
    assert used - set(numbers) == set()
    assert numbers["CompareTaskItems"] == r"\item n/a"


def test_each_part_of_the_report_has_a_flag_and_the_flags_follow_the_parts():
    """report.tex's \\ifPart... blocks are the parts numbers.tex flags; a part left out is false."""
    from gaher.analysis.numbers import REPORT_PARTS, part_flag

    used = set(re.findall(r"\\if(Part[A-Za-z]+)", tex_without_comments()))
    assert used == {part_flag(p) for p in REPORT_PARTS}
    text = numbers_tex({"ScaleNote": "x"}, ["compare", "search"])
    assert r"\newif\ifPartCompare\PartComparetrue" in text and r"\newif\ifPartSearch\PartSearchtrue" in text
    assert r"\newif\ifPartTauSweep\PartTauSweepfalse" in text
