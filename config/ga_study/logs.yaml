# Overlay for any arm of the GA study: regenerate that arm's figures and tables from its committed
# raw logs (results/ga_study/<arm>/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/ga_study/race.yaml config/ga_study/logs.yaml
# (likewise plain.yaml and fine.yaml). The study's table, across the arms, is then
# `gaher analysis table-ga-study` (docs/ga.md).
raw_logs_only: true
