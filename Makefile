# Two entry points a fresh machine needs: `make run` and `make test`.
# Both create the virtual environment from environment.txt first (once).
PYTHON ?= python3
VENV ?= .venv
CORES ?= all
BIN := $(VENV)/bin

.PHONY: env run test test-fast lint format clean

env: $(VENV)/.installed

$(VENV)/.installed: environment.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --disable-pip-version-check -r environment.txt
	$(BIN)/pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

# The main job: the whole workflow on the default configuration.
run: env
	$(BIN)/snakemake --cores $(CORES) --printshellcmds

# Lint and format check, unit tests, the workflow's dry run and lint, a small end-to-end run.
test: env lint
	$(BIN)/pytest

# The unit tests only (no simulator rollouts, no workflow run): about a minute.
test-fast: env lint
	$(BIN)/pytest -m "not slow"

lint: env
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: env
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

clean:
	rm -rf results logs benchmarks .snakemake
