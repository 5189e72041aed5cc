"""Every training of a Snakemake log ran as a SLURM job that sacct reports COMPLETED.

Usage: python tests/slurm/sacct_check.py SNAKEMAKE_LOG
Prints one summary line; exit 1 if a training is missing from SLURM or did not complete.
"""

from __future__ import annotations

import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

TRAININGS = {"ga_evaluate", "tau_sweep_train", "compare_train_param_set", "compare_train_ga"}
SUBMITTED = re.compile(r"submitted with SLURM jobid (\d+) \(log: \S*/slurm_logs/rule_(\w+)/")


def main() -> int:
    log = Path(sys.argv[1]).read_text()
    rule_of = {job: rule for job, rule in SUBMITTED.findall(log)}
    if not rule_of:
        print("no job was submitted to SLURM")
        return 1
    out = subprocess.run(["sacct", "-X", "-n", "-P", "--format=JobID,State", "-j", ",".join(rule_of)],
                         capture_output=True, text=True, check=True).stdout
    state = dict(line.split("|", 1) for line in out.splitlines() if line)
    trainings = [job for job, rule in rule_of.items() if rule in TRAININGS]
    bad = [f"{job} ({rule_of[job]}): {state.get(job, 'not in sacct')}" for job in trainings
           if state.get(job) != "COMPLETED"]
    rules = ", ".join(f"{r} {n}" for r, n in sorted(Counter(rule_of[job] for job in trainings).items()))
    others = len(rule_of) - len(trainings)
    print(f"sacct: {len(trainings)} trainings as SLURM jobs ({rules}), {len(trainings) - len(bad)} COMPLETED; "
          f"{others} other SLURM jobs" + ("; " + "; ".join(bad) if bad else ""))
    return 1 if bad or not trainings else 0


if __name__ == "__main__":
    sys.exit(main())
