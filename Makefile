# Two commands do everything: `make run` (the default study) and `make test` (the test suite).
# Both create the virtual environment first if it is missing or older than pyproject.toml:
# `make run` installs what the study needs, `make test` and `make lint` add the `dev` tools.
# `make test-slurm` (as root) runs the smoke study on a one-node SLURM cluster it brings up.
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed
DEV_STAMP := $(VENV)/.installed-dev
SLURM_STAMP := $(VENV)/.installed-slurm
CORES ?= 2
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

.PHONY: run test lint format test-slurm env benchmark clean-env browser

run: $(STAMP)
	snakemake --cores $(CORES)

test: $(DEV_STAMP) browser
	pytest --numprocesses $(CORES) --dist loadgroup

# The same five checks as .pre-commit-config.yaml; `make format` applies the two formatters.
# mypy checks src/armvae (pyproject.toml's [tool.mypy]: every function annotated).
lint: $(DEV_STAMP)
	ruff check .
	ruff format --check .
	snakefmt --check Snakefile workflow/rules/
	snakemake --lint
	mypy

format: $(DEV_STAMP)
	ruff check --fix .
	ruff format .
	snakefmt Snakefile workflow/rules/

test-slurm: $(SLURM_STAMP)
	tests/slurm/cluster.sh pytest -m slurm tests/slurm

env: $(STAMP)

# The report's first-view test renders it in Debian's chromium, installed here where it is missing
# and we are root (as CI is); elsewhere that test says how to install it
browser:
	@command -v chromium >/dev/null || [ "$$(id -u)" != 0 ] || { \
		echo "installing chromium (Debian package) for the report's test"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }

$(STAMP): pyproject.toml
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet -e .
	touch $@

$(DEV_STAMP): $(STAMP)
	$(VENV)/bin/python -m pip install --quiet -e ".[dev]"
	touch $@

$(SLURM_STAMP): $(DEV_STAMP)
	$(VENV)/bin/python -m pip install --quiet -e ".[dev,slurm]"
	touch $@

benchmark: $(STAMP)
	python benchmarks/dataset_generation.py

clean-env:
	rm -rf $(VENV)
