# cpnet_lab — the project's vocabulary.  See README.md.
#   make reproduce     rerun every notebook in order, regenerate figures/ and data/derived/
#   make test          unit tests, then every notebook under nbmake (says whether browser tests ran)
#   make lab           JupyterLab on notebooks/ (token authentication on, figures inline)
#   make browser-test  the notebooks in JupyterLab in a real Chromium (tests/browser/, a few minutes)
#   make figures ALPHA1=0.3 ALPHA2=0.8   notebook 04 at other thresholds; stamped files in build/figures/
#   make bench         run benchmarks/, appending results to benchmarks/RESULTS.md
# Each target creates .venv from environment.txt if it is missing or stale
# (VENV=/some/dir puts the environment elsewhere; PYTHON=... picks the interpreter, 3.11 required).

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.cpnet_lab-installed
NOTEBOOKS := $(sort $(wildcard notebooks/[0-9][0-9]_*.ipynb))
export PYTHONHASHSEED := 0
# The non-interactive backend only where nothing is looked at; `make lab` kernels get the
# inline backend, so figures show in JupyterLab.
unit notebooks reproduce figures bench raw-data: export MPLBACKEND := Agg
INLINE_BACKEND := module://matplotlib_inline.backend_inline
CHROMIUM ?= /usr/bin/chromium

.PHONY: venv test unit notebooks reproduce lab bench check-figures raw-data clean git-filters \
        browser-test browser-notice figures

venv: $(STAMP)

$(STAMP): environment.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || \
	    { echo "environment.txt is resolved for Python 3.11; $(PYTHON) is $$($(PYTHON) -V 2>&1). Set PYTHON=/path/to/python3.11."; exit 1; }
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip==24.3.1"
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	@touch $(STAMP)

test: unit notebooks browser-notice

unit: $(STAMP)
	$(BIN)/python -m pytest tests cpnet_lab

# tests/browser/ is collected only when CPNET_LAB_BROWSER=1 (see tests/browser/conftest.py).
browser-notice:
	@if [ -x "$(CHROMIUM)" ]; then \
	    echo "Browser tests skipped by make test (they take minutes): run 'make browser-test' (Chromium: $(CHROMIUM))."; \
	else \
	    echo "Browser tests SKIPPED: no Chromium at $(CHROMIUM) (install it: apt-get install chromium, or set CHROMIUM=...), then run 'make browser-test'."; \
	fi

browser-test: $(STAMP)
	@test -x "$(CHROMIUM)" || { echo "No Chromium at $(CHROMIUM): apt-get install chromium (or CHROMIUM=/path)"; exit 1; }
	@mkdir -p build/browser
	env -u MPLBACKEND CPNET_LAB_BROWSER=1 CPNET_LAB_CHROMIUM=$(CHROMIUM) CPNET_LAB_PYTHON=$(abspath $(BIN))/python \
	    $(BIN)/python -m pytest tests/browser -p no:cacheprovider -v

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
# Saves and autosaves write notebooks as the repository stores them (no outputs, no counts):
# cpnet_lab.notebook_conventions.strip_before_save, so `git status` stays clean after Run All.
lab: $(STAMP) git-filters
	MPLBACKEND=$(INLINE_BACKEND) $(BIN)/jupyter lab --notebook-dir=notebooks \
	    --ContentsManager.pre_save_hook=cpnet_lab.notebook_conventions.strip_before_save \
	    $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

# nbstripout as the repository's git filter (.gitattributes names it): outputs, execution counts and
# the kernel's language details never reach a commit, whatever JupyterLab autosaved.
NBSTRIPOUT_EXTRA := metadata.language_info.codemirror_mode metadata.language_info.file_extension \
    metadata.language_info.mimetype metadata.language_info.nbconvert_exporter \
    metadata.language_info.pygments_lexer metadata.language_info.version
git-filters: $(STAMP)
	@if git rev-parse --git-dir >/dev/null 2>&1; then \
	    git config filter.nbstripout.clean "'$(abspath $(BIN))/python' -m nbstripout --keep-id --extra-keys '$(NBSTRIPOUT_EXTRA)'" && \
	    git config filter.nbstripout.smudge cat && \
	    git config filter.nbstripout.required true && \
	    git config diff.ipynb.textconv "'$(abspath $(BIN))/python' -m nbstripout --keep-id -t" && \
	    echo "git filter nbstripout installed (notebooks are committed without outputs)."; \
	else echo "not a git checkout: no git filter to install"; fi

# Notebook 04 at other thresholds, executed by papermill into build/; a run whose parameters differ
# from the committed ones exports parameter-stamped files into build/figures/ (figures/ unchanged).
ALPHA1 ?=
ALPHA2 ?=
FIGURES_NOTEBOOK := notebooks/04_cpnet_structure_learning.ipynb
figures: $(STAMP)
	@mkdir -p build/figures
	$(BIN)/python -m papermill --cwd notebooks --log-level WARNING $(FIGURES_NOTEBOOK) \
	    build/figures/04_cpnet_structure_learning$(if $(ALPHA1),_a1-$(ALPHA1))$(if $(ALPHA2),_a2-$(ALPHA2)).ipynb \
	    $(if $(ALPHA1),-p ALPHA1 $(ALPHA1)) $(if $(ALPHA2),-p ALPHA2 $(ALPHA2))
	@$(BIN)/python -c "import json, sys; [print(line) for cell in json.load(open(sys.argv[1]))['cells'] \
	    for out in cell.get('outputs', []) if out.get('name') == 'stdout' \
	    for line in ''.join(out['text']).splitlines() if line.startswith('saved ')]" \
	    build/figures/04_cpnet_structure_learning$(if $(ALPHA1),_a1-$(ALPHA1))$(if $(ALPHA2),_a2-$(ALPHA2)).ipynb

bench: $(STAMP)
	@set -e; for script in $(sort $(wildcard benchmarks/bench_*.py)); do \
	    echo "== $$script"; $(BIN)/python $$script; done

raw-data: $(STAMP)
	$(BIN)/python scripts/make_raw_data.py

clean:
	rm -rf build .pytest_cache
