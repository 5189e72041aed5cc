# Figures from the tables of aggregate.smk only (docs/analysis.md). Each figure is a PDF (for the
# report) and a PNG (for `snakemake --report`, captions in workflow/report/), against epochs as in
# the paper and against env steps, which stay comparable across worker counts.

FIGURE_AXES = ("epochs", "env_steps")
CURVE_FIGURES = {
    "tau_sweep": ("tau_sweep", "plot-tau-sweep"),
    "polyak_gamma": ("compare", "plot-polyak-gamma"),
    "all_params": ("compare", "plot-all-params"),
    "param_sets": ("compare", "plot-param-sets"),
}
# figure -> (the curve summary it reads, its `gaher analysis` command)


def figure_summary(wildcards):
    return res(f"tables/curve_summary_{CURVE_FIGURES[wildcards.figure][0]}.csv")


def figure_command(wildcards):
    return CURVE_FIGURES[wildcards.figure][1]


rule plot_curves:
    # One job per figure draws it against both x axes: half the Python start-ups of one per axis.
    input:
        figure_summary,
    output:
        pdf=res("figures/{figure}_epochs.pdf"),
        png=report(res("figures/{figure}_epochs.png"), caption="../report/curves.rst", category="Figures",
                   labels={"figure": "{figure}", "x axis": "epochs"}),
        steps_pdf=res("figures/{figure}_env_steps.pdf"),
        steps_png=report(res("figures/{figure}_env_steps.png"), caption="../report/curves.rst",
                         category="Figures", labels={"figure": "{figure}", "x axis": "env steps"}),
    params:
        command=figure_command,
        scale_note=config["scale_note"],
    log:
        analysis_log("figures/{figure}"),
    benchmark:
        analysis_bench("figures/{figure}")
    wildcard_constraints:
        figure="|".join(CURVE_FIGURES),
    localrule: True
    shell:
        "gaher analysis {params.command} --summary {input} --scale-note {params.scale_note:q} "
        "--out {output.pdf} --out {output.png} --env-steps-out {output.steps_pdf} "
        "--env-steps-out {output.steps_png} > {log} 2>&1"


rule plot_ga_progress:
    input:
        res("tables/ga_progress.csv"),
    output:
        pdf=res("figures/ga_progress.pdf"),
        png=report(res("figures/ga_progress.png"), caption="../report/ga_progress.rst", category="Figures",
                   labels={"figure": "ga_progress", "x axis": "generation"}),
    params:
        scale_note=config["scale_note"],
    log:
        analysis_log("figures/ga_progress"),
    benchmark:
        analysis_bench("figures/ga_progress")
    localrule: True
    shell:
        "gaher analysis plot-ga-progress --progress {input} --scale-note {params.scale_note:q} "
        "--out {output.pdf} --out {output.png} > {log} 2>&1"


ALL_TARGETS.extend(
    res(f"figures/{figure}_{axis}.{ext}") for figure in CURVE_FIGURES for axis in FIGURE_AXES for ext in ("pdf", "png")
)
ALL_TARGETS.extend(res(f"figures/ga_progress.{ext}") for ext in ("pdf", "png"))
