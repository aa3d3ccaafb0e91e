# Two entry points for a fresh machine (README "Quick start"):
#   make replicate   set up .venv and run the full Snakemake replication
#   make test        set up .venv and run the test suite
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache

.PHONY: setup test replicate bench lint clean

$(BIN)/activate: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[test,workflow]"
	touch $(BIN)/activate

setup: $(BIN)/activate

test: setup
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

replicate: setup
	$(BIN)/snakemake --cores 2

# bench: run-time benchmarks in their own numba cache, then the compile cost of each kernel
# family into empty caches (benchmarks/compile.py: one fresh process per family)
bench: setup
	$(BIN)/pip install --quiet -e ".[bench]"
	NUMBA_CACHE_DIR=$(CURDIR)/.numba_cache/bench $(BIN)/python benchmarks/bench_all.py
	$(BIN)/python benchmarks/compile.py

# ruff, and snakemake's linter with its one piece of advice we decline (per-rule conda
# environments: every rule runs in the package's own environment, see docs/workflow.md)
lint: setup
	$(BIN)/ruff check .
	@! $(BIN)/snakemake --lint 2>&1 | grep '^ *\* ' | grep -v 'Specify a conda environment'
	@echo "snakemake --lint: only the per-rule conda advice"

# generated files and every numba cache (the checkout's, and any numba wrote beside the code)
clean:
	rm -rf results .snakemake .numba_cache report.html
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
