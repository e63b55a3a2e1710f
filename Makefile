# cpnet_lab — the project's vocabulary.  See README.md.
#   make reproduce   rerun every notebook in order, regenerate figures/ and data/derived/
#   make test        unit tests, then every notebook under nbmake
#   make lab         JupyterLab on notebooks/ (token authentication on)
#   make bench       run benchmarks/, appending results to benchmarks/RESULTS.md
# Each target creates .venv from environment.txt if it is missing or stale
# (VENV=/some/dir puts the environment elsewhere; PYTHON=... picks the interpreter, 3.11 required).

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.cpnet_lab-installed
NOTEBOOKS := $(sort $(wildcard notebooks/[0-9][0-9]_*.ipynb))
export MPLBACKEND := Agg
export PYTHONHASHSEED := 0

.PHONY: venv test unit notebooks reproduce lab bench check-figures raw-data clean

venv: $(STAMP)

$(STAMP): environment.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || \
	    { echo "environment.txt is resolved for Python 3.11; $(PYTHON) is $$($(PYTHON) -V 2>&1). Set PYTHON=/path/to/python3.11."; exit 1; }
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip==24.3.1"
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	@touch $(STAMP)

test: unit notebooks

unit: $(STAMP)
	$(BIN)/python -m pytest tests cpnet_lab

notebooks: $(STAMP)
	$(BIN)/python -m pytest --nbmake --nbmake-timeout=1200 $(NOTEBOOKS)

reproduce: $(STAMP)
	@mkdir -p build/executed
	$(BIN)/jupyter nbconvert --to notebook --execute --ExecutePreprocessor.timeout=1200 \
	    --output-dir build/executed $(NOTEBOOKS)
	@echo "Executed copies are in build/executed/; figures are in figures/."

check-figures:
	@changed=$$(git status --porcelain -- figures data/derived); \
	if [ -n "$$changed" ]; then \
	    echo "Committed figures or derived data are stale after running the notebooks:"; \
	    echo "$$changed"; git --no-pager diff --stat -- figures data/derived; exit 1; \
	fi; echo "figures/ and data/derived/ are current."

# Token authentication stays on (the URL with the token is printed). As root (containers), Jupyter
# refuses to start without --allow-root; LAB_ARGS adds any other option, e.g. LAB_ARGS=--no-browser.
LAB_ARGS ?=
lab: $(STAMP)
	$(BIN)/jupyter lab --notebook-dir=notebooks $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

bench: $(STAMP)
	@set -e; for script in $(sort $(wildcard benchmarks/bench_*.py)); do \
	    echo "== $$script"; $(BIN)/python $$script; done

raw-data: $(STAMP)
	$(BIN)/python scripts/make_raw_data.py

clean:
	rm -rf build .pytest_cache
