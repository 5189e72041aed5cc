# Plain trainings: the tau sweep (Fig. 1) and the comparison of named parameter sets (original,
# the paper's Table 1) vs GA parameters (Fig. 2-4). The sweep trains every epoch (--no-stop) so
# that its curves are complete; the comparison too unless compare.stop is true.

rule tau_sweep_train:
    output:
        run=res(TAU_SWEEP_RUN, RUN_JSON),
        progress=res(TAU_SWEEP_RUN, PROGRESS_CSV),
    params:
        run_dir=res(TAU_SWEEP_RUN),
        checkpoint=checkpoint_of(TAU_SWEEP_RUN),
        flags=tau_sweep_flags,
    log:
        log_of(TAU_SWEEP_RUN),
    benchmark:
        bench_of(TAU_SWEEP_RUN)
    priority: resume_first(TAU_SWEEP_RUN)
    threads: tau_sweep_threads
    resources:
        runtime=train_runtime,
        mem_mb=train_mem_mb,
    shell:
        "rm -rf {params.run_dir:q} && "
        "gaher train --task {wildcards.task} --seed {wildcards.seed} --polyak {wildcards.polyak} "
        "{params.flags} --no-stop --checkpoint {params.checkpoint:q} --out {params.run_dir:q} > {log:q} 2>&1"


rule compare_train_param_set:
    output:
        run=res(COMPARE_SET_RUN, RUN_JSON),
        progress=res(COMPARE_SET_RUN, PROGRESS_CSV),
    params:
        run_dir=res(COMPARE_SET_RUN),
        checkpoint=checkpoint_of(COMPARE_SET_RUN),
        flags=compare_flags,
        param_set=param_set_flags,
    log:
        log_of(COMPARE_SET_RUN),
    benchmark:
        bench_of(COMPARE_SET_RUN)
    priority: resume_first(COMPARE_SET_RUN)
    threads: compare_threads
    resources:
        runtime=train_runtime,
        mem_mb=train_mem_mb,
    shell:
        "rm -rf {params.run_dir:q} && "
        "gaher train --task {wildcards.task} --seed {wildcards.seed} {params.param_set} "
        "{params.flags} --checkpoint {params.checkpoint:q} --out {params.run_dir:q} > {log:q} 2>&1"


rule compare_train_ga:
    input:
        best=compare_best_input,
    output:
        run=res(COMPARE_GA_RUN, RUN_JSON),
        progress=res(COMPARE_GA_RUN, PROGRESS_CSV),
    params:
        run_dir=res(COMPARE_GA_RUN),
        checkpoint=checkpoint_of(COMPARE_GA_RUN),
        flags=compare_flags,
    log:
        log_of(COMPARE_GA_RUN),
    benchmark:
        bench_of(COMPARE_GA_RUN)
    priority: resume_first(COMPARE_GA_RUN)
    threads: compare_threads
    resources:
        runtime=train_runtime,
        mem_mb=train_mem_mb,
    shell:
        "rm -rf {params.run_dir:q} && "
        "gaher train --task {wildcards.task} --seed {wildcards.seed} --params-from {input.best:q} "
        "{params.flags} --checkpoint {params.checkpoint:q} --out {params.run_dir:q} > {log:q} 2>&1"
