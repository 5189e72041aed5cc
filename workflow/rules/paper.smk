# The report's numbers, and its PDF (paper/report.tex) when a LaTeX toolchain is installed.
# report.tex types no number: it \input{}s R/paper/numbers.tex (macros written here) and the
# tables and figures of aggregate.smk and plots.smk, found through TEXINPUTS=R.

rule paper_numbers:
    input:
        tau_runs=res(TABLES, family_table("runs", TAU_SWEEP)),
        compare_runs=res(TABLES, family_table("runs", COMPARE)),
        ga_best=res(TABLES, GA_BEST_TABLE),
        ga_progress=res(TABLES, GA_PROGRESS_TABLE),
        epochs=res(TABLES, f"{TABLE_EPOCHS}.csv"),
    output:
        res("paper/numbers.tex"),
    params:
        scale_note=config["scale_note"],
        resamples=ANALYSIS["bootstrap_resamples"],
        confidence=ANALYSIS["confidence"],
        parts=report_parts(),
        schemes=scheme_flags(),
    log:
        analysis_log("paper/numbers"),
    benchmark:
        analysis_bench("paper/numbers")
    localrule: True
    shell:
        "gaher analysis numbers --tau-runs {input.tau_runs:q} --compare-runs {input.compare_runs:q} "
        "--ga-best {input.ga_best:q} --ga-progress {input.ga_progress:q} --epochs {input.epochs:q} "
        "--scale-note {params.scale_note:q} --resamples {params.resamples} --confidence {params.confidence} "
        "--parts {params.parts} {params.schemes} --out {output:q} > {log:q} 2>&1"


rule paper_pdf:
    input:
        tex=str(REPORT_TEX),
        generated=report_tex_inputs,
    output:
        report(res("paper/report.pdf"), caption="../report/report_pdf.rst", category="Report",
               labels={"file": "report.pdf"}),
    params:
        outdir=paper_outdir,
        texinputs=paper_texinputs,
    log:
        analysis_log("paper/report"),
    benchmark:
        analysis_bench("paper/report")
    localrule: True
    shell:
        # A fixed date (pdfTeX also derives the file /ID from it), so a rebuild gives the same bytes.
        "SOURCE_DATE_EPOCH=0 FORCE_SOURCE_DATE=1 TEXINPUTS={params.texinputs:q}/: latexmk -pdf -interaction=nonstopmode -halt-on-error "
        "-outdir={params.outdir:q} {input.tex:q} > {log:q} 2>&1"
