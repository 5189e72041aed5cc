# The paper's scale on a SLURM cluster (needs `pip install snakemake-executor-plugin-slurm`):
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/paper.yaml
# (--workflow-profile replaces workflow/profiles/default; with --profile both would apply and the
# default's keys would win.) Set slurm_partition (and slurm_account if your site needs one).
executor: slurm
# Jobs queued or running at once.
jobs: 200
local-cores: 4             # for the GA bookkeeping steps, which run on the submit host (localrule)
rerun-incomplete: true
printshellcmds: true
# A GA generation needs every one of its trainings; the other GA runs may go on meanwhile.
keep-going: true
# Outputs written on a compute node take a while to show on the submit host.
latency-wait: 120
show-failed-logs: true
# Retry a training killed by a node failure or preemption once.
retries: 1
default-resources:
  slurm_partition: "CHANGE-ME"
  runtime: 30
  mem_mb: 2000
# One training = the paper's 4 CPUs (config/paper.yaml: train.workers 4, train.threads 4).
set-threads:
  ga_evaluate: 4
  tau_sweep_train: 4
  compare_train_original: 4
  compare_train_ga: 4
# These override resources.train of the config (runtime in minutes): 50 epochs of 4 workers on
# FetchPush take hours; DoorOpening's physics is about 7x slower than Fetch's.
set-resources:
  ga_evaluate:
    runtime: 720
    mem_mb: 6000
  tau_sweep_train:
    runtime: 720
    mem_mb: 6000
  compare_train_original:
    runtime: 720
    mem_mb: 6000
  compare_train_ga:
    runtime: 720
    mem_mb: 6000
