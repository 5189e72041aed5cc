# Two commands from a fresh machine (README, "Quick start"). Each sets up .venv when it is missing
# or pyproject.toml changed (the stamp .venv/.installed), then runs:
#   make run     the default pipeline, `snakemake --cores 2` (config/config.yaml)
#   make test    the test command, `pytest` (CI's .ci/run calls it too)
# EXTRAS picks the install's extras (CI: make test EXTRAS=test,slurm). TORCH_INDEX, where set, is
# the index the torch wheel comes from (elsewhere: https://download.pytorch.org/whl/cpu, README).
PYTHON ?= python3
EXTRAS ?= test
TORCH_INDEX ?=
VENV := .venv
comma := ,
STAMP := $(VENV)/.installed-$(subst $(comma),-,$(EXTRAS))
# The jobs' shell commands call `gaher` and `snakemake` from the venv.
ENV := PATH="$(CURDIR)/$(VENV)/bin:$$PATH"

.PHONY: run test

run: $(STAMP)
	$(ENV) snakemake --cores 2

test: $(STAMP)
	$(ENV) pytest

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	# torch first, so the project's torch requirement installs nothing more. It is the CPU build only
	# where pip finds one first (this project's machines hold it on local disk); elsewhere set TORCH_INDEX.
	$(VENV)/bin/python -m pip install --quiet torch==2.13.0 $(if $(TORCH_INDEX),--index-url $(TORCH_INDEX))
	$(VENV)/bin/python -m pip install --quiet -e ".[$(EXTRAS)]"
	touch $@
