# pyamplify: `make demo` sets everything up and solves the acrobot; `make test` runs the tests.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: setup demo test bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

demo: setup
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/pyamplify run acrobot

test: setup
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python -m pytest -q -m "not slow"

bench: setup
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python benchmarks/run.py

clean:
	rm -rf $(VENV) build *.egg-info
