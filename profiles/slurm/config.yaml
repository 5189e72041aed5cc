# The paper's scale on a SLURM cluster (Python >= 3.11; `pip install -e ".[slurm]"`):
#   snakemake --workflow-profile profiles/slurm --configfile config/paper.yaml
# (--workflow-profile replaces profiles/default; with --profile both would apply and the
# default's keys would win.) Only what is the cluster's is set here: the executor, your partition
# (and account, if your site needs one), how many jobs at once, the file system's latency. Each
# job's threads, runtime and memory come from the config (train.threads, resources.*), so a
# config that fits your nodes runs unchanged.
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
# A training killed by its time limit, a node failure or a preemption is submitted again, up to 3
# times; each attempt resumes from the training's checkpoint (results/<...>/checkpoints/), so it
# loses at most one epoch. docs/workflow.md, "Checkpoints and resume".
retries: 3
# sbatch --requeue: SLURM itself requeues a preempted or node-failed job (the same command, which
# resumes from the checkpoint too).
slurm-requeue: true
default-resources:
  slurm_partition: "CHANGE-ME"
  # slurm_account: "CHANGE-ME"
