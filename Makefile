# Two commands set everything up on a fresh machine: `make book` and `make test`.
# Both first make sure .venv holds exactly requirements.txt and the package (re-installed only when
# requirements.txt or pyproject.toml changed).

SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# The notebooks' "python3" kernel must be this environment's interpreter.
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)
export PYDEVD_DISABLE_FILE_VALIDATION := 1
# A non-inline matplotlib backend would leave every figure out of the notebooks and the book.
unexport MPLBACKEND

.PHONY: book test lint notebooks check-notebooks bench clean env

env: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	@command -v $(PYTHON) >/dev/null 2>&1 || command -v python3 >/dev/null 2>&1 || { \
	  echo "error: no Python 3.11 found: install python3.11 (with its venv module) and retry"; exit 1; }
	@py=$$(command -v $(PYTHON) || command -v python3); \
	  $$py -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || { \
	  echo "error: $$py is not Python 3.11; run 'make PYTHON=/path/to/python3.11 ...'"; exit 1; }; \
	  [ -x $(PY) ] || $$py -m venv $(VENV) || { \
	  echo "error: '$$py -m venv' failed: install the venv module (Debian: apt-get install python3-venv) and retry"; exit 1; }
	@echo "Installing the pinned environment into $(VENV) (requirements.txt) ..."
	@$(PY) -m pip install --quiet -r requirements.txt || { \
	  echo "error: installing requirements.txt failed (see pip's message above); check network access to PyPI and retry"; exit 1; }
	@$(PY) -m pip install --quiet --no-deps -e . || { \
	  echo "error: installing the replicate package failed (see pip's message above)"; exit 1; }
	@touch $(STAMP)

# Executes every chapter in place (as `make notebooks`), then renders the HTML.
book: $(STAMP)
	@start=$$(date +%s); \
	  $(PY) scripts/execute_notebooks.py --jobs 2 book || exit 1; \
	  $(VENV)/bin/jupyter-book build . -W -n --keep-going || exit 1; \
	  echo "Book built in $$(( $$(date +%s) - start )) s: open $(CURDIR)/_build/html/index.html"

# One style: ruff (pinned) checks and formats src, book/analysis, tests, benchmarks and scripts.
lint: $(STAMP)
	$(VENV)/bin/ruff check src book/analysis tests benchmarks scripts
	$(VENV)/bin/ruff format --check src book/analysis tests benchmarks scripts

# pytest runs last, so that its summary line closes the output.
test: lint check-notebooks
	$(PY) -m pytest

# The committed notebooks must be the executor's own output: re-executing them (in a scratch copy)
# must reproduce every committed cell, so that `make notebooks` leaves `git status` clean.
check-notebooks: $(STAMP)
	$(PY) scripts/execute_notebooks.py --jobs 2 --check book

notebooks: $(STAMP)
	$(PY) scripts/execute_notebooks.py --jobs 2 book

bench: $(STAMP)
	$(PY) benchmarks/bench.py

clean:
	rm -rf _build .pytest_cache .hypothesis
	find . -name __pycache__ -type d -prune -not -path './$(VENV)/*' -exec rm -rf {} +
