# Two commands do everything: `make run` (the default study) and `make test` (the test suite).
# Both create the virtual environment first if it is missing or older than pyproject.toml.
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed
CORES ?= 2
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

.PHONY: run test env benchmark clean-env

run: $(STAMP)
	snakemake --cores $(CORES)

test: $(STAMP)
	pytest

env: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet -e .
	touch $@

benchmark: $(STAMP)
	python benchmarks/dataset_generation.py

clean-env:
	rm -rf $(VENV)
