# cpnet_lab — the project's vocabulary.  See README.md.
#   make reproduce   rerun every notebook in order, regenerate figures/ and data/derived/
#   make test        unit tests, then every notebook under nbmake
#   make lab         JupyterLab on notebooks/ (token authentication on)
#   make bench       run benchmarks/, appending results to benchmarks/RESULTS.md
#   make lock        re-resolve environment.txt on every supported Python (needs all of them)
# Each target creates .venv from environment.txt if it is missing or stale
# (VENV=/some/dir puts the environment elsewhere).
#
# Interpreter: PYTHON=... if given (a name on PATH or a path), otherwise the newest supported
# python3.x on PATH that runs.  A pyenv shim of an installed but inactive version is followed
# to that version when named explicitly (PYTHON=python3.12).

SUPPORTED_PYTHONS := 3.13 3.12 3.11
SUPPORTED_TEXT := 3.11, 3.12 and 3.13

# $(call resolve_python,NAME): absolute path of a working interpreter called NAME, or nothing.
resolve_python = $(shell p='$(1)'; \
    if "$$p" -c '' >/dev/null 2>&1; then "$$p" -c 'import sys; print(sys.executable)'; \
    elif [ "$(2)" = follow-pyenv ] && command -v pyenv >/dev/null 2>&1; then \
        b="$${p##*/}"; for v in $$(pyenv whence "$$b" 2>/dev/null); do x="$$(pyenv root)/versions/$$v/bin/$$b"; \
            if "$$x" -c '' >/dev/null 2>&1; then echo "$$x"; break; fi; done; fi)

ifdef PYTHON
PYTHON_EXE := $(call resolve_python,$(PYTHON),follow-pyenv)
ifeq ($(PYTHON_EXE),)
$(error PYTHON=$(PYTHON) does not run here; cpnet_lab supports Python $(SUPPORTED_TEXT))
endif
else
PYTHON_EXE := $(firstword $(foreach v,$(SUPPORTED_PYTHONS),$(call resolve_python,python$(v))))
ifeq ($(PYTHON_EXE),)
$(error No supported Python on PATH: cpnet_lab supports Python $(SUPPORTED_TEXT); install one or set PYTHON=/path/to/python3.x)
endif
PYTHON := $(PYTHON_EXE)
endif
PYVER := $(shell "$(PYTHON_EXE)" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
ifeq ($(filter $(PYVER),$(SUPPORTED_PYTHONS)),)
$(error $(PYTHON) is Python $(PYVER); cpnet_lab supports Python $(SUPPORTED_TEXT) (environment.txt is resolved for those). Set PYTHON=python3.13, python3.12 or python3.11)
endif

VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.cpnet_lab-installed-$(PYVER)
PIP_VERSION := 24.3.1
NOTEBOOKS := $(sort $(wildcard notebooks/[0-9][0-9]_*.ipynb))
export MPLBACKEND := Agg
export PYTHONHASHSEED := 0

.PHONY: venv test unit notebooks reproduce lab bench check-figures raw-data clean lock which-python supported-pythons

venv: $(STAMP)

# "X.Y /path/to/python" of the interpreter this invocation uses; the supported versions (for .ci/).
which-python:
	@echo "$(PYVER) $(PYTHON_EXE)"
supported-pythons:
	@echo "$(SUPPORTED_PYTHONS)"

# The stamp names the Python version, so asking for another version rebuilds the venv (--clear).
$(STAMP): environment.txt pyproject.toml
	@echo "Python $(PYVER) ($(PYTHON_EXE)) -> $(VENV)"
	@if [ -x $(BIN)/python ] && [ "$$($(BIN)/python -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null)" != "$(PYVER)" ]; then \
	    echo "$(VENV) holds another Python version; rebuilding it for Python $(PYVER)."; \
	    "$(PYTHON_EXE)" -m venv --clear $(VENV); fi
	@test -x $(BIN)/python || "$(PYTHON_EXE)" -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip==$(PIP_VERSION)"
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	@touch $(STAMP)

# Re-resolve the pins: for each supported Python, a clean temporary venv gets pyproject.toml's
# dependencies and all its extras (the oldest Python the newest versions, the others the same pins
# where they install), and pip freeze is merged into environment.txt (a pin that differs between
# versions carries a python_version marker).  Needs every supported Python; name them with
# LOCK_PYTHONS="python3.11 /opt/py312/bin/python3.12 ..." if they are not on PATH.  About 5 min.
LOCK_PYTHONS ?= $(foreach v,$(SUPPORTED_PYTHONS),python$(v))
lock:
	"$(PYTHON_EXE)" .ci/lock.py --pip "$(PIP_VERSION)" --out environment.txt \
	    $(foreach p,$(LOCK_PYTHONS),"$(or $(call resolve_python,$(p),follow-pyenv),$(p))")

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
