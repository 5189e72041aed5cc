# Figures from the tables of aggregate.smk only (docs/analysis.md). Each figure is a PDF (for the
# report) and a PNG (for `snakemake --report`, captions in workflow/report/), against epochs as in
# the paper and against env steps, which stay comparable across worker counts.

rule plot_curves:
    # One job per figure draws it against both x axes: half the Python start-ups of one per axis.
    input:
        figure_summary,
    output:
        pdf=res("figures/{figure}_epochs.pdf"),
        png=report(res("figures/{figure}_epochs.png"), caption="../report/curves.rst", category="Figures",
                   subcategory="{figure}", labels={"figure": "{figure}", "x axis": "epochs"}),
        steps_pdf=res("figures/{figure}_env_steps.pdf"),
        steps_png=report(res("figures/{figure}_env_steps.png"), caption="../report/curves.rst",
                         category="Figures", subcategory="{figure}",
                         labels={"figure": "{figure}", "x axis": "env steps"}),
    params:
        command=figure_command,
        scale_note=config["scale_note"],
        searches=search_names(),
    log:
        analysis_log("figures/{figure}"),
    benchmark:
        analysis_bench("figures/{figure}")
    wildcard_constraints:
        figure="|".join(CURVE_FIGURES),
    localrule: True
    shell:
        "gaher analysis {params.command} --summary {input:q} --scale-note {params.scale_note:q} "
        "--out {output.pdf:q} --out {output.png:q} --env-steps-out {output.steps_pdf:q} "
        "--env-steps-out {output.steps_png:q} > {log:q} 2>&1"


rule plot_ga_progress:
    input:
        res(TABLES, GA_PROGRESS_TABLE),
    output:
        pdf=res("figures/ga_progress.pdf"),
        png=report(res("figures/ga_progress.png"), caption="../report/ga_progress.rst", category="Figures",
                   labels={"figure": "ga_progress", "x axis": "generation"}),
    params:
        scale_note=config["scale_note"],
        schemes=scheme_flags(),
    log:
        analysis_log("figures/ga_progress"),
    benchmark:
        analysis_bench("figures/ga_progress")
    localrule: True
    shell:
        "gaher analysis plot-ga-progress --progress {input:q} --scale-note {params.scale_note:q} {params.schemes} "
        "--out {output.pdf:q} --out {output.png:q} > {log:q} 2>&1"


rule plot_reached:
    input:
        res(TABLES, family_table("runs", COMPARE)),
    output:
        pdf=res("figures/reached_share.pdf"),
        png=report(res("figures/reached_share.png"), caption="../report/reached_share.rst", category="Comparison",
                   labels={"figure": "reached_share", "x axis": "epochs"}),
    params:
        scale_note=config["scale_note"],
        schemes=scheme_flags(),
    log:
        analysis_log("figures/reached_share"),
    benchmark:
        analysis_bench("figures/reached_share")
    localrule: True
    shell:
        "gaher analysis plot-reached --runs {input:q} --scale-note {params.scale_note:q} {params.schemes} "
        "--out {output.pdf:q} --out {output.png:q} > {log:q} 2>&1"


rule plot_study:
    # The study's figure across its arms (config `study.arms`), from their tables only.
    input:
        study_arm_tables(STUDY_FIGURE_INPUTS),
    output:
        png=report(res(f"{STUDY}.png"), caption="../report/study_figure.rst", category="Study",
                   labels={"figure": "the study's arms"}),
        pdf=res(f"{STUDY}.pdf"),
    params:
        arms=study_arm_flags(),
        scale_note=config["scale_note"],
    log:
        analysis_log(f"{STUDY}_figure"),
    benchmark:
        analysis_bench(f"{STUDY}_figure")
    localrule: True
    shell:
        "gaher analysis plot-ga-study {params.arms} --scale-note {params.scale_note:q} "
        "--out {output.png:q} --out {output.pdf:q} > {log:q} 2>&1"
