# Two entry points a fresh machine needs: `make run` and `make test`.
# Both create the virtual environment from environment.txt first (once).
PYTHON ?= python3
VENV ?= .venv
CORES ?= all
BIN := $(VENV)/bin

.PHONY: env run test lint clean

env: $(VENV)/.installed

$(VENV)/.installed: environment.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --disable-pip-version-check -r environment.txt
	$(BIN)/pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

# The main job: the whole workflow on the default configuration.
run: env
	$(BIN)/snakemake --cores $(CORES) --printshellcmds

# Lint, unit tests, the workflow's dry run and lint, and a small end-to-end run.
test: env
	$(BIN)/ruff check .
	$(BIN)/pytest

clean:
	rm -rf results logs benchmarks .snakemake
