# windshear: the developer's entry points. Everything runs inside .venv.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
DEMO_STAMP := $(VENV)/.installed-demo

.PHONY: install test test-fast lint docs demo bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

# the demo needs the package alone, not the test extras (OpenTURNS, Sphinx, Jupyter)
$(DEMO_STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e .
	touch $(DEMO_STAMP)

install: $(STAMP)

test: $(STAMP)
	$(BIN)/ruff check windshear tests benchmarks examples notebooks docs/api
	$(BIN)/python -m pytest -q -n 2 --dist loadfile --durations=25

# the fast lane while developing: every test but those marked slow
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow"

lint: $(STAMP)
	$(BIN)/ruff check windshear tests benchmarks examples notebooks docs/api

# the HTML API reference from the numpydoc docstrings; any Sphinx warning fails the build
docs: $(STAMP)
	$(BIN)/python -m sphinx -E -q -W --keep-going -b html docs/api build/docs
	@echo "API reference: build/docs/index.html"

demo: $(DEMO_STAMP)
	$(BIN)/windshear demo --out demo-output

bench: $(STAMP)
	$(BIN)/python benchmarks/run_benchmarks.py
	$(BIN)/python benchmarks/targets.py

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .ruff_cache demo-output
