# The GA study's arm "race" (docs/ga.md, "The GA study"): the GA of plain.yaml with racing
# (race_factor 2), without its random search. An overlay of plain.yaml, which holds every other setting:
#   snakemake --cores 2 --configfile config/ga_study/plain.yaml config/ga_study/race.yaml
results_dir: results/ga_study/race
ga_all:
  ga:
    race_factor: 2.0
random_search:
  enabled: false
