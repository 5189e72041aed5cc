# The GA study's arm "fine" (docs/ga.md, "The GA study"): the GA of plain.yaml with the finer
# fitness (1 / env steps to the threshold, tests every cycle), without its random search. An overlay
# of plain.yaml, which holds every other setting:
#   snakemake --cores 2 --configfile config/ga_study/plain.yaml config/ga_study/fine.yaml
results_dir: results/ga_study/fine
ga_all:
  ga:
    fitness: env_steps
    fine_test_cycles: 1
random_search:
  enabled: false
