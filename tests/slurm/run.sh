#!/usr/bin/env bash
# The cluster path, tested on a real one-node SLURM (docs/workflow.md, "On a SLURM cluster"):
#   sudo tests/slurm/run.sh            (from the repository root, with the project's venv active)
# 1. a one-node cluster (tests/slurm/setup_cluster.sh: slurm-wlm, munge, slurmdbd + MariaDB);
# 2. the tiny config through the project's profile (profiles/slurm) in a copy of the workflow;
# 3. sacct: every training ran as a SLURM job and COMPLETED;
# 4. the same config run locally in another copy; both trees agree (tests/slurm/compare_results.py).
set -euo pipefail
cd "$(dirname "$0")/../.."
repo=$(pwd)
tests/slurm/setup_cluster.sh
python -c "import snakemake_executor_plugin_slurm" 2>/dev/null || {
  echo "run.sh: the SLURM executor plugin is missing: pip install -e '.[slurm]'" >&2; exit 2; }
work=$(mktemp -d /tmp/gaher-slurm.XXXXXX)
copy() {
  mkdir -p "$1/tests/data"
  cp -r "$repo/Snakefile" "$repo/profiles" "$repo/workflow" "$repo/config" "$repo/paper" "$1/"
  cp "$repo/tests/data/tiny_config.yaml" "$1/tests/data/"
}
copy "$work/slurm"; copy "$work/local"
start=$(date +%s)
(cd "$work/slurm" && snakemake --workflow-profile profiles/slurm --configfile tests/data/tiny_config.yaml \
   --default-resources slurm_partition=debug --jobs 2 --local-cores 1 --latency-wait 5 > "$work/slurm.log" 2>&1) \
  || { tail -40 "$work/slurm.log"; echo "run.sh: the SLURM run failed ($work/slurm.log)" >&2; exit 1; }
slurm_s=$(( $(date +%s) - start ))
# Snakemake's log names each SLURM job id with its rule (.../slurm_logs/rule_<rule>/...); sacct gives its state.
python tests/slurm/sacct_check.py "$work/slurm.log" > "$work/sacct.txt" || { cat "$work/sacct.txt"; exit 1; }
(cd "$work/local" && snakemake --cores 2 --configfile tests/data/tiny_config.yaml > "$work/local.log" 2>&1) \
  || { tail -40 "$work/local.log"; echo "run.sh: the local run failed" >&2; exit 1; }
echo "SLURM run: $(grep -Eo '[0-9]+ of [0-9]+ steps \(100%\) done' "$work/slurm.log" | tail -1) in ${slurm_s} s; $(cat "$work/sacct.txt")"
python tests/slurm/compare_results.py "$work/local/results/tiny" "$work/slurm/results/tiny"
