# Regenerate every figure and table from the committed reference raw logs, training nothing:
#   snakemake --cores 2 --configfile config/reference.yaml
# Snakemake merges this file over config/config.yaml (the Snakefile's configfile), so the
# experiments are exactly the default config's; only where the logs live and how they are read
# change. results/reference/PROVENANCE.md says which commit and command produced the logs.
results_dir: results/reference
raw_logs_only: true
