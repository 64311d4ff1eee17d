# Everything a fresh machine with Python >= 3.11 and make needs. The virtual environment
# lives in .venv and is (re)built when pyproject.toml changes.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export MUJOCO_GL ?= disable

.PHONY: run demo test test-fast docs lint format models bench step-cost bench-logging bench-hardware oracle-worth socket-cost montecarlo convergence accuracy lock clean browser browser-check viewer-picture

# constraints.txt pins every package to the versions the suite was last run with (see
# docs/dependencies.md), so a fresh install next month gets the same, working set.
$(STAMP): pyproject.toml constraints.txt
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip>=24"
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev]"
	touch $(STAMP)

run: $(STAMP)  ## set up, then run Fig. 9 headless: metrics, JSON, Rerun recording and figure in out/
	$(BIN)/wbc-mujoco run scenarios/fig09_xy_translation.toml --json out/fig09_xy_translation.json \
		--rrd out/fig09.rrd --plot out/fig09.png

demo: run  ## the same as run (open the recording with: .venv/bin/rerun out/fig09.rrd)

# The suite runs on every core (pytest-xdist); tests of one scenario stay on one worker
# (--dist loadgroup), so the runs they share are made once. One BLAS thread per worker: the
# workers already fill the cores, and OpenBLAS's threads on a busy core made one 276x276
# eig 50x slower (13.5 s against 0.23 s).
PYTEST_WORKERS ?= auto
test: $(STAMP)  ## set up, then lint and run the whole test suite on every core
	$(BIN)/ruff check wbc_mujoco tests benchmarks tools
	OPENBLAS_NUM_THREADS=1 $(BIN)/python -m pytest -n $(PYTEST_WORKERS) --dist loadgroup -m "not browser"

test-fast: $(STAMP)  ## the inner loop: everything but the long physics runs (marked slow), on every core
	$(BIN)/ruff check wbc_mujoco tests benchmarks tools
	OPENBLAS_NUM_THREADS=1 $(BIN)/python -m pytest -n $(PYTEST_WORKERS) --dist loadgroup -m "not slow and not browser" -q

DOCS_STAMP := $(VENV)/.installed-docs
$(DOCS_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[docs]"
	touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)  ## set up, then build the documentation site (mkdocs.yml, docs/) with warnings as errors -> out/site/
	NO_MKDOCS_2_WARNING=1 $(BIN)/python -m mkdocs build --strict -d out/site

lint: $(STAMP)
	$(BIN)/ruff check wbc_mujoco tests benchmarks tools
	$(BIN)/ruff format --check wbc_mujoco tests benchmarks tools

format: $(STAMP)
	$(BIN)/ruff format wbc_mujoco tests benchmarks tools
	$(BIN)/ruff check --fix wbc_mujoco tests benchmarks tools

CHROMIUM ?= /usr/bin/chromium
browser: $(STAMP)  ## Python Playwright for tools/view_rrd.py (the browser itself: apt-get install chromium)
	@test -x $(CHROMIUM) || { echo "no Chromium at $(CHROMIUM): apt-get install chromium (or make CHROMIUM=/path ...)"; exit 2; }
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[browser]"

browser-check: browser  ## one recording of every kind in the real web viewer, asserted (tests/sinks/test_viewer_browser.py; KINDS=a,b: those only; FULL=1: sizes and load times of the full runs -> out/viewer/)
	$(if $(FULL),OPENBLAS_NUM_THREADS=1 CHROMIUM=$(CHROMIUM) $(BIN)/python tools/view_kinds.py out/viewer --full,OPENBLAS_NUM_THREADS=1 CHROMIUM=$(CHROMIUM) MUJOCO_GL=disable BROWSER_KINDS=$(KINDS) $(BIN)/python -m pytest -n 0 -m browser -q tests/sinks/test_viewer_browser.py)

viewer-picture: browser  ## the README's and docs' pictures of the recordings, from the real web viewer -> docs/rerun_fig09.png, docs/rerun_fig11.png
	mkdir -p out
	$(BIN)/wbc-mujoco run scenarios/fig09_xy_translation.toml --rrd out/fig09.rrd > /dev/null
	CHROMIUM=$(CHROMIUM) $(BIN)/python tools/view_rrd.py out/fig09.rrd --at 1.6 --png docs/rerun_fig09.png --json out/rerun_fig09.json
	$(BIN)/wbc-mujoco run scenarios/fig11_translate_and_slew.toml --rrd out/fig11.rrd > /dev/null
	CHROMIUM=$(CHROMIUM) $(BIN)/python tools/view_rrd.py out/fig11.rrd --at 1.4 --png docs/rerun_fig11.png --json out/rerun_fig11.json

models: $(STAMP)  ## regenerate models/*.xml from the scenario parameters
	$(BIN)/wbc-mujoco models

bench: $(STAMP)  ## the benchmark figures of docs/benchmarks.md (compiled engine; about 10 min on 2 cores, most of it the 1000-run Monte Carlo)
	$(BIN)/python benchmarks/run.py --json out/bench.json

step-cost: $(STAMP)  ## where a closed-loop step's time goes
	$(BIN)/python benchmarks/step_cost.py

bench-logging: $(STAMP)  ## cost of the Rerun recording against the Fig. 9 run
	$(BIN)/python benchmarks/logging_cost.py

bench-hardware: $(STAMP)  ## cost of the thrust allocation and the sensor-noise model per period
	$(BIN)/python benchmarks/hardware_cost.py

oracle-worth: $(STAMP)  ## every spacecraft scenario with M0 about the design mass centre instead of subtreecom
	$(BIN)/python benchmarks/oracle_worth.py

socket-cost: $(STAMP)  ## round-trip cost of the external-controller socket per control period (localhost)
	$(BIN)/python benchmarks/socket_cost.py

montecarlo: $(STAMP)  ## 1000-run Monte Carlo of Fig. 9 -> out/fig09_montecarlo/ (table, summary.md, settling.png)
	$(BIN)/wbc-mujoco sweep scenarios/sweeps/fig09_montecarlo.toml --out out/fig09_montecarlo

convergence: $(STAMP)  ## every controller type (Figs. 9, 5, 1 and every Fig. 3 case): metrics at the step, /2, /4
	$(BIN)/python benchmarks/convergence.py

accuracy: $(STAMP)  ## Fig. 9 metrics with Euler, implicitfast and RK4 at larger steps against RK4 at 1 ms
	$(BIN)/python benchmarks/accuracy.py --json out/accuracy.json

lock:  ## re-resolve the newest releases the pyproject ranges allow into constraints.txt (then run make test)
	rm -rf .lock-venv
	$(PYTHON) -m venv .lock-venv
	.lock-venv/bin/python -m pip install --quiet --upgrade "pip>=24"
	.lock-venv/bin/python -m pip install --quiet -e ".[dev,docs,browser]"
	{ echo "# Exact versions make and .ci/run install (pip -c). Regenerate with: make lock"; \
	  .lock-venv/bin/python -m pip freeze --exclude-editable | grep -v '^-e' | grep -iv '^wbc[-_]mujoco'; } > constraints.txt
	rm -rf .lock-venv

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache *.egg-info
