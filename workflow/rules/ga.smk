# The GA experiments: per GA run, config.json -> gen000 -> evaluate each individual -> assess ->
# breed gen001 -> ... -> best.json. Every generation's size is known from the config, so the whole
# DAG is static and `snakemake -n` lists every training.

rule ga_config:
    output:
        res(GA_RUN, GA_CONFIG_FILE),
    params:
        # The config itself is a param, so changing any GA setting re-runs this GA run.
        ga_config=ga_config_params,
    log:
        log_of(GA_RUN, stem(GA_CONFIG_FILE)),
    benchmark:
        bench_of(GA_RUN, stem(GA_CONFIG_FILE))
    resources:
        runtime=STEP_RUNTIME,
        mem_mb=STEP_MEM_MB,
    localrule: True
    run:
        from gaher.atomic import write_json_atomic

        write_json_atomic(output[0], params.ga_config)
        with open(log[0], "w") as handle:
            print(f"wrote {output[0]}", file=handle)


rule ga_init:
    input:
        res(GA_RUN, GA_CONFIG_FILE),
    output:
        res(GA_RUN, ga_population_file(0)),
    log:
        log_of(GA_RUN, stem(ga_population_file(0))),
    benchmark:
        bench_of(GA_RUN, stem(ga_population_file(0)))
    resources:
        runtime=STEP_RUNTIME,
        mem_mb=STEP_MEM_MB,
    localrule: True
    shell:
        "gaher ga init --config {input:q} --out {output:q} > {log:q} 2>&1"


rule ga_evaluate:
    # One training per individual (or, for a fitness-cache hit, only the cached run.json).
    input:
        res(GA_RUN, GA_POPULATION_FILE),
    output:
        res(GA_RUN, GA_TRAINING, RUN_JSON),
    params:
        run_dir=res(GA_RUN, GA_TRAINING),
        checkpoint=checkpoint_of(GA_RUN, GA_TRAINING),
        index=ga_evaluate_index,
    log:
        log_of(GA_RUN, GA_TRAINING),
    benchmark:
        bench_of(GA_RUN, GA_TRAINING)
    priority: resume_first(GA_RUN, GA_TRAINING)
    threads: ga_train_threads
    resources:
        runtime=train_runtime,
        mem_mb=train_mem_mb,
    shell:
        # A clean directory: an interrupted attempt may have left a progress.csv behind (its
        # checkpoint, elsewhere, carries the epochs it trained).
        "rm -rf {params.run_dir:q} && "
        "gaher ga evaluate --population {input:q} --index {params.index} --checkpoint {params.checkpoint:q} "
        "--out {params.run_dir:q} > {log:q} 2>&1"


rule ga_evaluate_seed:
    # With the GA's train_seeds: one training per individual and seed, after the individual's earlier
    # seeds, whose results may race this one off (a stub run.json, no training).
    input:
        population=res(GA_RUN, GA_POPULATION_FILE),
        earlier=ga_earlier_seed_runs,
    output:
        res(GA_RUN, GA_SEED_TRAINING, RUN_JSON),
    params:
        run_dir=res(GA_RUN, GA_SEED_TRAINING),
        checkpoint=checkpoint_of(GA_RUN, GA_SEED_TRAINING),
        index=ga_evaluate_index,
        seed_index=ga_seed_index,
        earlier=ga_earlier_seed_dirs,
    log:
        log_of(GA_RUN, GA_SEED_TRAINING),
    benchmark:
        bench_of(GA_RUN, GA_SEED_TRAINING)
    priority: resume_first(GA_RUN, GA_SEED_TRAINING)
    threads: ga_train_threads
    resources:
        runtime=train_runtime,
        mem_mb=train_mem_mb,
    shell:
        "rm -rf {params.run_dir:q} && "
        "gaher ga evaluate --population {input.population:q} --index {params.index} "
        "--seed-index {params.seed_index} --previous {params.earlier:q} --checkpoint {params.checkpoint:q} "
        "--out {params.run_dir:q} > {log:q} 2>&1"


rule ga_assess:
    input:
        population=res(GA_RUN, GA_POPULATION_FILE),
        runs=ga_generation_runs,
    output:
        res(GA_RUN, GA_ASSESSED_FILE),
    params:
        run_dirs=ga_generation_run_dirs,
    log:
        log_of(GA_RUN, stem(GA_ASSESSED_FILE)),
    benchmark:
        bench_of(GA_RUN, stem(GA_ASSESSED_FILE))
    resources:
        runtime=STEP_RUNTIME,
        mem_mb=STEP_MEM_MB,
    localrule: True
    shell:
        "gaher ga assess --population {input.population:q} --runs {params.run_dirs:q} --out {output:q} > {log:q} 2>&1"


rule ga_breed:
    input:
        ga_previous_assessed,
    output:
        res(GA_RUN, GA_POPULATION_FILE),
    wildcard_constraints:
        # gen000 comes from ga_init.
        gen=r"(?!000)\d{3}",
    log:
        log_of(GA_RUN, stem(GA_POPULATION_FILE)),
    benchmark:
        bench_of(GA_RUN, stem(GA_POPULATION_FILE))
    resources:
        runtime=STEP_RUNTIME,
        mem_mb=STEP_MEM_MB,
    localrule: True
    shell:
        "gaher ga breed --assessed {input:q} --out {output:q} > {log:q} 2>&1"


rule ga_best:
    input:
        ga_run_assessed,
    output:
        res(GA_RUN, GA_BEST_FILE),
    log:
        log_of(GA_RUN, stem(GA_BEST_FILE)),
    benchmark:
        bench_of(GA_RUN, stem(GA_BEST_FILE))
    resources:
        runtime=STEP_RUNTIME,
        mem_mb=STEP_MEM_MB,
    localrule: True
    shell:
        "gaher ga best --assessed {input:q} --out {output:q} > {log:q} 2>&1"
