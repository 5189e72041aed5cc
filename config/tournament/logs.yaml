# Overlay for any arm of the FetchReach tournament: regenerate that arm's figures and tables from
# its committed raw logs (results/tournament/PROVENANCE.md), training nothing:
#   snakemake --cores 2 --configfile config/tournament/paper_ga.yaml config/tournament/logs.yaml
# (likewise random.yaml, tpe.yaml and seeds3.yaml once their runs are committed). The tournament's
# table and figure, across the arms, are then config/tournament/study.yaml's.
raw_logs_only: true
