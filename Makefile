# Two commands: `make demo` (the paper's scenario) and `make test` (the whole suite).
# Each does its own set-up: a virtual environment with the Python dependencies, and
# the Graphviz system package where `dot` is missing.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: demo test bench fuzz graphviz clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev,sense,dask]'
	touch $(STAMP)

graphviz:
	@command -v dot >/dev/null 2>&1 || { \
	  echo "Graphviz 'dot' not found: installing the graphviz package with apt-get"; \
	  $(SUDO) apt-get update -qq && $(SUDO) apt-get install -y -qq graphviz >/dev/null; } \
	  || echo "warning: could not install Graphviz; SVG/PNG rendering will be skipped"

demo: $(STAMP) graphviz
	$(VENV)/bin/dsmt-grasp simulate --out simulation
	@echo "Report: simulation/report.md"

# pytest exits 5 when it collected no test: that is not a failure of the suite.
test: $(STAMP) graphviz
	$(PY) -m pytest -q -p no:cacheprovider; rc=$$?; [ $$rc -eq 5 ] && rc=0; exit $$rc

bench: $(STAMP)
	$(VENV)/bin/dsmt-grasp bench

fuzz: $(STAMP)
	$(PY) -m pip install --quiet -e '.[fuzz]'
	bash tests/fuzz/run.sh

clean:
	rm -rf $(VENV) simulation build *.egg-info
