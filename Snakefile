# gaher: Sehgal et al. (IRC 2019), a GA tuning DDPG+HER, as a Snakemake workflow.
# Run from the repository root: `snakemake --cores 2` (Snakemake picks up profiles/default beside
# this file). Stages: workflow/rules/*.smk; docs/workflow.md.

from pathlib import Path

from snakemake.utils import min_version, validate

from gaher.workflow_config import check_config

min_version("8.0")


configfile: "config/config.yaml"


# One line naming the field first (typos, 2.0 for an integer); then validate() fills the defaults.
check_config(config, Path(workflow.basedir) / "workflow/schemas/config.schema.yaml")
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"


wildcard_constraints:
    **WILDCARD_CONSTRAINTS,


rule all:
    default_target: True
    input:
        default_targets,


# With raw_logs_only the raw logs are plain inputs: no rule can train anything.
if not config["raw_logs_only"]:

    include: "workflow/rules/ga.smk"
    include: "workflow/rules/train.smk"


include: "workflow/rules/aggregate.smk"
include: "workflow/rules/plots.smk"
include: "workflow/rules/paper.smk"
