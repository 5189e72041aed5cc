# Overlay for any arm of the GA study: regenerate that arm's figures and tables from its committed
# raw logs (results/ga_study/<arm>/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/ga_study/plain.yaml config/ga_study/race.yaml config/ga_study/logs.yaml
# (likewise plain.yaml alone and fine.yaml over it). The study's table and figure, across the arms,
# are then config/ga_study/study.yaml's.
raw_logs_only: true
