# Two entry points a fresh machine needs: `make run` and `make test`.
# Both create the virtual environment from environment.txt first (once).
PYTHON ?= python3
VENV ?= .venv
CORES ?= all
BIN := $(VENV)/bin

.PHONY: env browser run test test-fast lint format clean

env: $(VENV)/.installed

$(VENV)/.installed: environment.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --disable-pip-version-check -r environment.txt
	$(BIN)/pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

# The main job: the whole workflow on the default configuration.
run: env
	$(BIN)/snakemake --cores $(CORES) --printshellcmds

# Headless Chromium for the page tests and docs/screenshots.py: Debian's package, installed
# when missing and this runs as root with apt-get; otherwise those tests skip, saying why.
browser:
	@command -v chromium >/dev/null || { [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null \
		&& apt-get update -qq && apt-get install -y -qq chromium >/dev/null; } \
		|| echo "no chromium: the page tests will skip (apt-get install chromium)"

# Lint and format check, unit tests, the workflow's dry run and lint, a small end-to-end run.
test: env lint browser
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
