# Raw logs -> tidy tables under R/tables/ (docs/analysis.md). Only these rules read raw logs
# (run.json + progress.csv of each run, the GA population files); the table, plot and paper rules
# read their CSVs, so restyling a figure re-aggregates and retrains nothing.

rule aggregate_runs:
    input:
        runs=family_run_files,
        progress=family_progress_files,
    output:
        runs=res("tables/runs_{family}.csv"),
        curves=res("tables/curves_{family}.csv"),
    log:
        analysis_log("aggregate_runs_{family}"),
    benchmark:
        analysis_bench("aggregate_runs_{family}")
    wildcard_constraints:
        family="|".join(RUN_FAMILIES),
    localrule: True
    shell:
        "gaher analysis aggregate-runs --family {wildcards.family} --runs {input.runs:q} "
        "--runs-out {output.runs:q} --curves-out {output.curves:q} > {log:q} 2>&1"


rule aggregate_ga:
    input:
        assessed=all_ga_assessed,
        best=all_ga_best,
    output:
        progress=report(res("tables/ga_progress.csv"), caption="../report/ga_progress_table.rst", category="GA",
                        labels={"table": "GA progress per generation"}),
        best=report(res("tables/ga_best.csv"), caption="../report/ga_best.rst", category="GA",
                    labels={"table": "each GA run's best"}),
    log:
        analysis_log("aggregate_ga"),
    benchmark:
        analysis_bench("aggregate_ga")
    localrule: True
    shell:
        "gaher analysis aggregate-ga --assessed {input.assessed:q} --best {input.best:q} "
        "--progress-out {output.progress:q} --best-out {output.best:q} > {log:q} 2>&1"


rule summarise_curves:
    input:
        res("tables/curves_{family}.csv"),
    output:
        res("tables/curve_summary_{family}.csv"),
    params:
        resamples=ANALYSIS["bootstrap_resamples"],
        seed=ANALYSIS["bootstrap_seed"],
        confidence=ANALYSIS["confidence"],
    log:
        analysis_log("curve_summary_{family}"),
    benchmark:
        analysis_bench("curve_summary_{family}")
    wildcard_constraints:
        family="|".join(RUN_FAMILIES),
    localrule: True
    shell:
        "gaher analysis summarise-curves --curves {input:q} --family {wildcards.family} "
        "--resamples {params.resamples} --seed {params.seed} --confidence {params.confidence} "
        "--out {output:q} > {log:q} 2>&1"


rule table_params:
    input:
        best=res("tables/ga_best.csv"),
        runs=res("tables/runs_compare.csv"),
    output:
        csv=report(res("tables/table_params.csv"), caption="../report/table_params.rst", category="GA",
                   labels={"table": "Table 1 (parameters)"}),
        md=res("tables/table_params.md"),
        tex=res("tables/table_params.tex"),
    log:
        analysis_log("table_params"),
    benchmark:
        analysis_bench("table_params")
    localrule: True
    shell:
        "gaher analysis table-params --best {input.best:q} --runs {input.runs:q} "
        "--out {output.csv:q} --out {output.md:q} --out {output.tex:q} > {log:q} 2>&1"


rule table_epochs:
    input:
        res("tables/runs_compare.csv"),
    output:
        csv=report(res("tables/table_epochs.csv"), caption="../report/table_epochs.rst", category="Comparison",
                   labels={"table": "epochs to the threshold"}),
        md=res("tables/table_epochs.md"),
        tex=res("tables/table_epochs.tex"),
    params:
        resamples=ANALYSIS["bootstrap_resamples"],
        seed=ANALYSIS["bootstrap_seed"],
        confidence=ANALYSIS["confidence"],
    log:
        analysis_log("table_epochs"),
    benchmark:
        analysis_bench("table_epochs")
    localrule: True
    shell:
        "gaher analysis table-epochs --runs {input:q} --resamples {params.resamples} --seed {params.seed} "
        "--confidence {params.confidence} --out {output.csv:q} --out {output.md:q} --out {output.tex:q} > {log:q} 2>&1"


rule table_paired:
    input:
        res("tables/runs_compare.csv"),
    output:
        csv=report(res("tables/table_paired.csv"), caption="../report/table_paired.rst", category="Comparison",
                   labels={"table": "paired against the original"}),
        md=res("tables/table_paired.md"),
        tex=res("tables/table_paired.tex"),
    params:
        confidence=ANALYSIS["confidence"],
    log:
        analysis_log("table_paired"),
    benchmark:
        analysis_bench("table_paired")
    localrule: True
    shell:
        "gaher analysis table-paired --runs {input:q} --confidence {params.confidence} "
        "--out {output.csv:q} --out {output.md:q} --out {output.tex:q} > {log:q} 2>&1"


rule table_search:
    input:
        progress=res("tables/ga_progress.csv"),
        best=res("tables/ga_best.csv"),
        runs=res("tables/runs_compare.csv"),
    output:
        csv=report(res("tables/table_search.csv"), caption="../report/table_search.rst", category="GA",
                   labels={"table": "each search run, held out"}),
        md=res("tables/table_search.md"),
        tex=res("tables/table_search.tex"),
    params:
        confidence=ANALYSIS["confidence"],
    log:
        analysis_log("table_search"),
    benchmark:
        analysis_bench("table_search")
    localrule: True
    shell:
        "gaher analysis table-search --progress {input.progress:q} --best {input.best:q} --runs {input.runs:q} "
        "--confidence {params.confidence} --out {output.csv:q} --out {output.md:q} --out {output.tex:q} > {log:q} 2>&1"
