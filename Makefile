# Two commands do everything: `make run` (the default study) and `make test` (the test suite).
# Both create the virtual environment first if it is missing or older than pyproject.toml.
# `make test-slurm` (as root) runs the smoke study on a one-node SLURM cluster it brings up.
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed
SLURM_STAMP := $(VENV)/.installed-slurm
CORES ?= 2
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

.PHONY: run test test-slurm env benchmark clean-env

run: $(STAMP)
	snakemake --cores $(CORES)

test: $(STAMP)
	pytest

test-slurm: $(SLURM_STAMP)
	tests/slurm/cluster.sh pytest -m slurm tests/slurm

env: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet -e .
	touch $@

$(SLURM_STAMP): $(STAMP)
	$(VENV)/bin/python -m pip install --quiet -e ".[slurm]"
	touch $@

benchmark: $(STAMP)
	python benchmarks/dataset_generation.py

clean-env:
	rm -rf $(VENV)
