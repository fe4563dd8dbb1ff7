# The two-command start:  `make study` runs the default study, `make test` the test suite.
# Both create the isolated environment .venv/ on first use (pinned by
# requirements/constraints.txt) and reuse it afterwards.

PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.claysed-installed
CORES  ?= 2
TEST_WORKERS ?= 2
export PATH := $(abspath $(BIN)):$(PATH)

.PHONY: study test env lock report clean-results

env: $(STAMP)

$(STAMP): pyproject.toml requirements/constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip>=24"
	$(BIN)/python -m pip install --quiet -c requirements/constraints.txt -e '.[test]'
	touch $(STAMP)

## Run the whole default study (config/config.yaml) and build results/report.html.
study: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --report-after-run --report results/report.html

## Rebuild only the HTML report from finished results.
report: $(STAMP)
	$(BIN)/snakemake --cores 1 --report results/report.html

## Run the test suite (fails on any failure, and on "no tests collected") in TEST_WORKERS
## pytest-xdist processes, whole test files per worker (tests/conftest.py: each worker's
## own Numba cache).  `make test TEST_WORKERS=0` runs it in this process, serially.
test: $(STAMP)
	$(BIN)/python -m pytest $(if $(filter 0,$(TEST_WORKERS)),,-n $(TEST_WORKERS) --dist loadfile)

## Re-resolve the pinned versions: a fresh environment from the unpinned ranges in
## pyproject.toml, then `pip freeze` into requirements/constraints.txt.
lock:
	rm -rf .venv-lock
	$(PYTHON) -m venv .venv-lock
	.venv-lock/bin/python -m pip install --quiet --upgrade "pip>=24"
	.venv-lock/bin/python -m pip install --quiet -e '.[test]'
	( echo "# Pinned versions for claysed; regenerate with 'make lock'."; \
	  .venv-lock/bin/python -m pip freeze --exclude-editable | grep -v '^claysed' ) > requirements/constraints.txt
	rm -rf .venv-lock

clean-results:
	rm -rf results .snakemake
