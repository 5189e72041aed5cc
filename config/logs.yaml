# Overlay for any study whose runs are all committed: regenerate its figures and tables from the
# raw logs in its results directory, training nothing (raw_logs_only: a run missing from there is
# an error that names it, never a training). Put it last, after the study's own configs:
#   snakemake --cores 2 --configfile config/ga_study/plain.yaml config/ga_study/race.yaml config/logs.yaml
#   snakemake --cores 2 --configfile config/tournament/paper_ga.yaml config/logs.yaml
# (likewise the other GA-study and tournament arms, and config/push_ga.yaml once its runs are all
# committed). The five-task comparison, still under way, has its own overlay naming the runs
# committed so far: config/hard_tasks_logs.yaml.
raw_logs_only: true
