# Two entry points for a fresh machine (README "Quick start"):
#   make replicate   set up .venv and run the full Snakemake replication
#   make test        set up .venv and run the test suite (and build the docs, strictly)
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache

.PHONY: setup test test-portable replicate bench docs lint lock lock-check clean

# Every install comes from a lock in requirements/ (pinned ==, sha256-hashed, wheels only: no
# source build, ever), then the project itself without its dependencies; pyproject.toml's
# ranges are for people who install plectrum as a library. `make lock` resolves the locks
# anew, `make lock-check` checks them against pyproject.toml (docs/testing.md, "Locked
# environments"). A stamp per lock: the smaller locks are subsets of the larger ones with the
# same pins, so one .venv holds any of them.
LOCKED_INSTALL := $(BIN)/pip install --quiet --require-hashes --only-binary :all:

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(VENV)/.lock-%: requirements/%.txt pyproject.toml | $(BIN)/python
	$(LOCKED_INSTALL) -r $<
	$(BIN)/pip install --quiet --no-deps --no-build-isolation -e .
	touch $@

setup: $(VENV)/.lock-test

# the numerics whose digits depend on the CPU's kernels (the Pade's SVD in mdtm, closed-form
# limits) again under another OpenBLAS kernel family than this CPU's own (docs/testing.md)
BLAS_SENSITIVE := tests/test_mdtm.py tests/test_validation.py
NUMERIC_TESTS := tests/test_kernels.py tests/test_rk_oracle.py tests/test_mdtm.py \
	tests/test_validation.py tests/test_linear.py tests/test_batch.py \
	tests/test_contact_law.py tests/test_design.py tests/test_physical.py \
	tests/test_vocabulary.py

test: setup lock-check
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q
	OPENBLAS_CORETYPE=Prescott $(BIN)/python -m pytest -q -p no:cacheprovider $(BLAS_SENSITIVE)
	$(MAKE) --no-print-directory docs

# the documentation site into site/ (mkdocs.yml): strict, so a warning, a broken internal link
# or anchor, a page left out of the nav or a tutorial cell that fails stops the build; the
# tutorials execute here (their outputs are not kept in git)
docs: setup
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet

# the numeric suite as another x86-64 CPU would run it: numba compiling for a generic x86-64
# (no AVX-512 or FMA) and OpenBLAS forced to two other kernel families
test-portable: setup
	for core in Haswell Prescott; do \
	  NUMBA_CPU_NAME=generic OPENBLAS_CORETYPE=$$core \
	    $(BIN)/python -m pytest -q -p no:cacheprovider $(NUMERIC_TESTS) || exit 1; \
	done

replicate: $(VENV)/.lock-replicate
	$(BIN)/snakemake --cores 2

# bench: run-time benchmarks in their own numba cache, then the compile cost of each kernel
# family into empty caches (benchmarks/compile.py: one fresh process per family), then
# benchmarks/publish.py (docs/benchmarks.md's tables and the README's speed paragraph from
# this run)
bench: $(VENV)/.lock-bench
	NUMBA_CACHE_DIR=$(CURDIR)/.numba_cache/bench $(BIN)/python benchmarks/bench_all.py
	NUMBA_CACHE_DIR=$(CURDIR)/.numba_cache/bench $(BIN)/python benchmarks/robust_map.py
	NUMBA_CACHE_DIR=$(CURDIR)/.numba_cache/bench $(BIN)/python benchmarks/circuits.py
	NUMBA_CACHE_DIR=$(CURDIR)/.numba_cache/bench $(BIN)/python benchmarks/modes.py
	$(BIN)/python benchmarks/compile.py
	$(BIN)/python benchmarks/publish.py

# ruff, and snakemake's linter with its one piece of advice we decline (per-rule conda
# environments: every rule runs in the package's own environment, see docs/workflow.md)
lint: setup
	$(BIN)/ruff check .
	@! $(BIN)/snakemake --lint 2>&1 | grep '^ *\* ' | grep -v 'Specify a conda environment'
	@echo "snakemake --lint: only the per-rule conda advice"

# resolve every lock anew with uv (the newest versions the index serves), then check them
lock: setup
	$(BIN)/python requirements/locks.py write --uv $(BIN)/uv

# the locks against pyproject.toml: a dependency in one and not the other fails (in CI)
lock-check: $(VENV)/.lock-replicate
	$(BIN)/python requirements/locks.py check

# generated files and every numba cache (the checkout's, and any numba wrote beside the code)
clean:
	rm -rf results .snakemake .numba_cache report.html site
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
