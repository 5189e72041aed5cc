# The report's numbers, and its PDF (paper/report.tex) when a LaTeX toolchain is installed.
# report.tex types no number: it \input{}s R/paper/numbers.tex (macros written here) and the
# tables and figures of aggregate.smk and plots.smk, found through TEXINPUTS=R.

import re
import shutil
from pathlib import Path

REPORT_TEX = Path(workflow.basedir).parent / "paper" / "report.tex"
LATEX = shutil.which("latexmk") is not None and shutil.which("pdflatex") is not None
# Build the PDF by default only where LaTeX is installed; nothing else needs it.


def report_tex_inputs(wildcards):
    """The generated files report.tex includes (\\includegraphics, \\input), under R."""
    text = re.sub(r"(?<!\\)%.*", "", REPORT_TEX.read_text(encoding="utf-8"))
    return [res(path) for path in re.findall(r"\\(?:includegraphics|input)\s*(?:\[[^\]]*\])?\{([^}]+)\}", text)]


rule paper_numbers:
    input:
        tau_runs=res("tables/runs_tau_sweep.csv"),
        compare_runs=res("tables/runs_compare.csv"),
        ga_best=res("tables/ga_best.csv"),
        ga_progress=res("tables/ga_progress.csv"),
        epochs=res("tables/table_epochs.csv"),
    output:
        res("paper/numbers.tex"),
    params:
        scale_note=config["scale_note"],
        resamples=ANALYSIS["bootstrap_resamples"],
        confidence=ANALYSIS["confidence"],
    log:
        analysis_log("paper/numbers"),
    benchmark:
        analysis_bench("paper/numbers")
    localrule: True
    shell:
        "gaher analysis numbers --tau-runs {input.tau_runs} --compare-runs {input.compare_runs} "
        "--ga-best {input.ga_best} --ga-progress {input.ga_progress} --epochs {input.epochs} "
        "--scale-note {params.scale_note:q} --resamples {params.resamples} --confidence {params.confidence} "
        "--out {output} > {log} 2>&1"


rule paper_pdf:
    input:
        tex=str(REPORT_TEX),
        generated=report_tex_inputs,
    output:
        res("paper/report.pdf"),
    params:
        outdir=res("paper"),
        texinputs=R,
    log:
        analysis_log("paper/report"),
    benchmark:
        analysis_bench("paper/report")
    localrule: True
    shell:
        "TEXINPUTS={params.texinputs:q}/: latexmk -pdf -interaction=nonstopmode -halt-on-error "
        "-outdir={params.outdir:q} {input.tex:q} > {log} 2>&1"


ALL_TARGETS.append(res("paper/numbers.tex"))
if LATEX:
    ALL_TARGETS.append(res("paper/report.pdf"))
