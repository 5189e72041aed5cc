# Overlay for plain.yaml: its GA without the random-search arm, for a machine that cannot train both
# in one go. Random search can be added later in the same results directory (plain.yaml alone):
# nothing already trained is redone.
#   snakemake --cores 2 --configfile config/ga_study/plain.yaml config/ga_study/no_random.yaml
random_search:
  enabled: false
  runs: []
  ga: {}
