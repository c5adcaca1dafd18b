# Two commands do everything on a machine with only Python >= 3.10 and make:
#   make run    plan the default scenario, write its run directory and figures
#   make test   run the test suite
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
RUN_DIR := runs/power_tower_2d4t/stl/seed0

.PHONY: run test bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/towerbench scenario=power_tower_2d4t method=stl seed=0
	$(BIN)/python -m paper_figs.make_run_figs $(RUN_DIR)

test: $(STAMP)
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_planner.py

clean:
	rm -rf $(VENV) runs outputs multirun
