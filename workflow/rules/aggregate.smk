# Raw logs -> tidy tables under R/tables/ (docs/analysis.md). Only these rules read raw logs
# (run.json + progress.csv of each run, the GA population files); the table, plot and paper rules
# read their CSVs, so restyling a figure re-aggregates and retrains nothing.

rule aggregate_runs:
    input:
        runs=family_run_files,
        progress=family_progress_files,
    output:
        runs=res(TABLES, family_table("runs", "{family}")),
        curves=res(TABLES, family_table("curves", "{family}")),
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
        progress=report(res(TABLES, GA_PROGRESS_TABLE), caption="../report/ga_progress_table.rst", category="Search",
                        labels={"table": "search progress per generation"}),
        best=report(res(TABLES, GA_BEST_TABLE), caption="../report/ga_best.rst", category="Search",
                    labels={"table": "each search run's best"}),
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
        res(TABLES, family_table("curves", "{family}")),
    output:
        res(TABLES, family_table("curve_summary", "{family}")),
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
        best=res(TABLES, GA_BEST_TABLE),
        runs=res(TABLES, family_table("runs", COMPARE)),
    output:
        csv=report(res(TABLES, f"{TABLE_PARAMS}.csv"), caption="../report/table_params.rst", category="Search",
                   labels={"table": "Table 1 (parameters)"}),
        md=res(TABLES, f"{TABLE_PARAMS}.md"),
        tex=res(TABLES, f"{TABLE_PARAMS}.tex"),
    params:
        schemes=scheme_flags(),
    log:
        analysis_log(TABLE_PARAMS),
    benchmark:
        analysis_bench(TABLE_PARAMS)
    localrule: True
    shell:
        "gaher analysis table-params --best {input.best:q} --runs {input.runs:q} {params.schemes} "
        "--out {output.csv:q} --out {output.md:q} --out {output.tex:q} > {log:q} 2>&1"


rule table_epochs:
    input:
        res(TABLES, family_table("runs", COMPARE)),
    output:
        csv=report(res(TABLES, f"{TABLE_EPOCHS}.csv"), caption="../report/table_epochs.rst", category="Comparison",
                   labels={"table": "epochs to the threshold"}),
        md=res(TABLES, f"{TABLE_EPOCHS}.md"),
        tex=res(TABLES, f"{TABLE_EPOCHS}.tex"),
    params:
        resamples=ANALYSIS["bootstrap_resamples"],
        seed=ANALYSIS["bootstrap_seed"],
        confidence=ANALYSIS["confidence"],
        schemes=scheme_flags(),
    log:
        analysis_log(TABLE_EPOCHS),
    benchmark:
        analysis_bench(TABLE_EPOCHS)
    localrule: True
    shell:
        "gaher analysis table-epochs --runs {input:q} --resamples {params.resamples} --seed {params.seed} "
        "--confidence {params.confidence} {params.schemes} --out {output.csv:q} --out {output.md:q} "
        "--out {output.tex:q} > {log:q} 2>&1"


rule table_paired:
    input:
        res(TABLES, family_table("runs", COMPARE)),
    output:
        csv=report(res(TABLES, f"{TABLE_PAIRED}.csv"), caption="../report/table_paired.rst", category="Comparison",
                   labels={"table": "paired against the original"}),
        md=res(TABLES, f"{TABLE_PAIRED}.md"),
        tex=res(TABLES, f"{TABLE_PAIRED}.tex"),
    params:
        confidence=ANALYSIS["confidence"],
        schemes=scheme_flags(),
    log:
        analysis_log(TABLE_PAIRED),
    benchmark:
        analysis_bench(TABLE_PAIRED)
    localrule: True
    shell:
        "gaher analysis table-paired --runs {input:q} --confidence {params.confidence} {params.schemes} "
        "--out {output.csv:q} --out {output.md:q} --out {output.tex:q} > {log:q} 2>&1"


rule table_search:
    input:
        progress=res(TABLES, GA_PROGRESS_TABLE),
        best=res(TABLES, GA_BEST_TABLE),
        runs=res(TABLES, family_table("runs", COMPARE)),
    output:
        csv=report(res(TABLES, f"{TABLE_SEARCH}.csv"), caption="../report/table_search.rst", category="Search",
                   labels={"table": "each search run, held out"}),
        md=res(TABLES, f"{TABLE_SEARCH}.md"),
        tex=res(TABLES, f"{TABLE_SEARCH}.tex"),
    params:
        confidence=ANALYSIS["confidence"],
        schemes=scheme_flags(),
    log:
        analysis_log(TABLE_SEARCH),
    benchmark:
        analysis_bench(TABLE_SEARCH)
    localrule: True
    shell:
        "gaher analysis table-search --progress {input.progress:q} --best {input.best:q} --runs {input.runs:q} "
        "--confidence {params.confidence} {params.schemes} --out {output.csv:q} --out {output.md:q} "
        "--out {output.tex:q} > {log:q} 2>&1"


rule study_table:
    # A study across results directories (config `study.arms`): reads the arms' tables only.
    input:
        study_arm_tables(STUDY_TABLE_INPUTS),
    output:
        csv=report(res(f"{STUDY}.csv"), caption="../report/study_table.rst", category="Study",
                   labels={"table": "the study's arms"}),
        md=res(f"{STUDY}.md"),
    params:
        arms=study_arm_flags(),
    log:
        analysis_log(f"{STUDY}_table"),
    benchmark:
        analysis_bench(f"{STUDY}_table")
    localrule: True
    shell:
        "gaher analysis table-ga-study {params.arms} --out {output.md:q} --out {output.csv:q} > {log:q} 2>&1"


rule study_tests:
    # Each study arm against the reference arm and the original parameters, from the arms' runs tables.
    input:
        study_arm_tables(STUDY_TESTS_INPUTS),
    output:
        csv=report(res(f"{STUDY_TESTS}.csv"), caption="../report/study_tests.rst", category="Study",
                   labels={"table": "each arm tested"}),
        md=res(f"{STUDY_TESTS}.md"),
    params:
        arms=study_arm_flags(),
        reference=study_reference(),
    log:
        analysis_log(STUDY_TESTS),
    benchmark:
        analysis_bench(STUDY_TESTS)
    localrule: True
    shell:
        "gaher analysis table-study-tests {params.arms} --reference {params.reference:q} "
        "--out {output.md:q} --out {output.csv:q} > {log:q} 2>&1"
