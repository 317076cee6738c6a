# Two commands: `make demo` (the paper's scenario) and `make test` (the whole suite).
# Each does its own set-up: a virtual environment with the Python dependencies, and
# the system packages where they are missing: Graphviz (`dot`), and chromium with
# chromium-driver (the headless browser the trace viewer's test drives through selenium).
# `make docs-images` redraws the pictures in docs/img/ from the code.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: demo test bench bytecode fuzz graphviz chromium docs-images clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev,sense,dask]'
	$(MAKE) --no-print-directory bytecode
	touch $(STAMP)

# The project's own modules compiled once: a shell with PYTHONDONTWRITEBYTECODE=1 (as here)
# would otherwise recompile them on every command start (about 0.5 s of a short run).
bytecode:
	$(PY) -m compileall -q dsmt petri cli nets >/dev/null

graphviz:
	@command -v dot >/dev/null 2>&1 || { \
	  echo "Graphviz 'dot' not found: installing the graphviz package with apt-get"; \
	  $(SUDO) apt-get update -qq && $(SUDO) apt-get install -y -qq graphviz >/dev/null; } \
	  || echo "warning: could not install Graphviz; SVG/PNG rendering will be skipped"

chromium:
	@{ command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; } || { \
	  echo "chromium or chromedriver not found: installing chromium and chromium-driver with apt-get"; \
	  $(SUDO) apt-get update -qq && $(SUDO) apt-get install -y -qq chromium chromium-driver >/dev/null; } \
	  || echo "warning: could not install chromium; the viewer's browser test will be skipped"

docs-images: $(STAMP) graphviz
	$(PY) -m cli.report.docs_images docs/img

demo: $(STAMP) bytecode graphviz chromium
	$(VENV)/bin/dsmt-grasp simulate --out simulation
	@echo "Report: simulation/report.md"

# pytest exits 5 when it collected no test: that is not a failure of the suite.
# TEST_WORKERS: pytest-xdist workers (auto: one per core; 0: one process, no workers);
# --dist loadfile keeps a file's tests, and the kernels they compile, in one worker.
TEST_WORKERS ?= auto
test: $(STAMP) graphviz chromium
	$(PY) -m pytest -q -p no:cacheprovider -n $(TEST_WORKERS) --dist loadfile; \
	  rc=$$?; [ $$rc -eq 5 ] && rc=0; exit $$rc

bench: $(STAMP) bytecode
	$(VENV)/bin/dsmt-grasp bench

fuzz: $(STAMP)
	$(PY) -m pip install --quiet -e '.[fuzz]'
	bash tests/fuzz/run.sh

clean:
	rm -rf $(VENV) simulation build *.egg-info
