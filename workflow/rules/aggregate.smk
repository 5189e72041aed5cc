# Raw logs -> tidy tables under R/tables/ (docs/analysis.md). Only these rules read raw logs
# (run.json + progress.csv of each run, the GA population files); the table, plot and paper rules
# read their CSVs, so restyling a figure re-aggregates and retrains nothing.

from pathlib import Path

ANALYSIS = config["analysis"]
RUN_FAMILIES = ("tau_sweep", "compare")


def analysis_log(rel):
    return log_of(f"analysis/{rel}")


def analysis_bench(rel):
    return bench_of(f"analysis/{rel}")


def family_run_files(wildcards):
    """run.json of every run of the family: the sweep's, or every compare variant x seed."""
    if wildcards.family == "tau_sweep":
        return tau_sweep_runs()
    return [path for task in compare_tasks() for path in compare_runs(task)]


def family_progress_files(wildcards):
    """progress.csv beside each run.json: read too, so a changed curve re-aggregates."""
    return [str(Path(path).with_name("progress.csv")) for path in family_run_files(wildcards)]


def ga_runs_all():
    return [(experiment, task, seed) for experiment in GA_EXPERIMENTS for task, seed in ga_runs(experiment)]


def all_ga_assessed(wildcards):
    return [path for run in ga_runs_all() for path in ga_assessed_files(*run)]


def all_ga_best(wildcards):
    return [ga_best_file(*run) for run in ga_runs_all()]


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
        "gaher analysis aggregate-runs --family {wildcards.family} --runs {input.runs} "
        "--runs-out {output.runs} --curves-out {output.curves} > {log} 2>&1"


rule aggregate_ga:
    input:
        assessed=all_ga_assessed,
        best=all_ga_best,
    output:
        progress=res("tables/ga_progress.csv"),
        best=res("tables/ga_best.csv"),
    log:
        analysis_log("aggregate_ga"),
    benchmark:
        analysis_bench("aggregate_ga")
    localrule: True
    shell:
        "gaher analysis aggregate-ga --assessed {input.assessed} --best {input.best} "
        "--progress-out {output.progress} --best-out {output.best} > {log} 2>&1"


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
        "gaher analysis summarise-curves --curves {input} --family {wildcards.family} "
        "--resamples {params.resamples} --seed {params.seed} --confidence {params.confidence} "
        "--out {output} > {log} 2>&1"


rule table_params:
    input:
        best=res("tables/ga_best.csv"),
        runs=res("tables/runs_compare.csv"),
    output:
        csv=res("tables/table_params.csv"),
        md=res("tables/table_params.md"),
        tex=res("tables/table_params.tex"),
    log:
        analysis_log("table_params"),
    benchmark:
        analysis_bench("table_params")
    localrule: True
    shell:
        "gaher analysis table-params --best {input.best} --runs {input.runs} "
        "--out {output.csv} --out {output.md} --out {output.tex} > {log} 2>&1"


rule table_epochs:
    input:
        res("tables/runs_compare.csv"),
    output:
        csv=res("tables/table_epochs.csv"),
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
        "gaher analysis table-epochs --runs {input} --resamples {params.resamples} --seed {params.seed} "
        "--confidence {params.confidence} --out {output.csv} --out {output.md} --out {output.tex} > {log} 2>&1"


ALL_TARGETS.extend(
    res(f"tables/{name}")
    for name in ("table_params.csv", "table_params.md", "table_params.tex", "table_epochs.csv",
                 "table_epochs.md", "table_epochs.tex")
)
