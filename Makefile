# Two commands do everything on a machine with only Python >= 3.10 and make:
#   make run    plan the default scenario, write its run directory and figures
#   make test   run the test suite
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
RUN := scenario=power_tower_2d4t method=stl seed=0

.PHONY: run test smoke wheel wheel-check docs paper ladder disturbance-seeds figures bench clean slurm-deps slurm-up slurm-down slurm-check browser-deps

$(STAMP): pyproject.toml setup.py
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/towerbench $(RUN)
	$(BIN)/python -m paper_figs.make_run_figs "$$($(BIN)/python -m towerbench.locate $(RUN))"

# the tests on TEST_JOBS worker processes (pytest-xdist; default: one more than the cores, as with one per core
# the cores idle for about an eighth of the run, while tests wait on a hung method's timeout, a signal or a child:
# 6:06 against 6:40 on 2 cores), the slowest ten named
# Bytecode is written (PYTHONDONTWRITEBYTECODE emptied, where the machine sets it): the suite starts about 150 Python
# processes and four pytest workers, which otherwise compile the package from source, and pytest's
# assertion rewriting of Hydra (a pytest plugin's package), every time. Tests marked xdist_group("name") share
# what they compute once (a flight, a sweep) and run on one worker (--dist loadgroup; the rest as -n's "load").
TEST_JOBS ?= $(shell n=$$(nproc 2>/dev/null) && echo $$((n + 1)) || echo auto)
test: $(STAMP)
	PYTHONDONTWRITEBYTECODE= $(BIN)/python -m pytest -q -n $(TEST_JOBS) --dist loadgroup --durations=10

# every method on the reduced-horizon scenario, in parallel, and one flown run; collected and checked
smoke: $(STAMP)
	$(BIN)/towerbench experiment=smoke hydra/launcher=joblib hydra.launcher.n_jobs=2
	$(BIN)/towerbench scenario=power_tower_2d4t_short method=stl flight=nominal runs_dir=runs/smoke
	$(BIN)/python -m towerbench.collect runs/smoke --out runs/smoke/tables
	$(BIN)/python -m towerbench.check_runs runs/smoke/tables/runs.csv --expect 7 --must-succeed stl,stl_energy

DOCS_STAMP := $(VENV)/.docs-stamp
$(DOCS_STAMP): $(STAMP)
	$(BIN)/python -m pip install -q -e '.[test,docs]'
	touch $(DOCS_STAMP)

# the docs site (mkdocs.yml) into site/; --strict: a broken link or include fails the build
docs: $(DOCS_STAMP)
	$(BIN)/mkdocs build --strict

# the wheel, into dist/ (configs and figure, viewer, export tools included)
wheel: $(STAMP)
	$(BIN)/python -m pip wheel -q --no-deps -w dist .

# the wheel is the product: built, installed into a fresh venv outside the checkout, and used from
# an empty folder (plan, locate, view, animate, export, collect, report, the API)
wheel-check:
	PY=$(PY) scripts/wheel_check.sh

# A single-node Slurm cluster on this machine (scripts/slurm_cluster.sh): its Debian packages
# (as root), up and down, and CI's Slurm stage: the smoke sweep through hydra/launcher=slurm,
# collected and checked, then tests/harness/test_slurm.py; the cluster goes down whatever happens.
SLURM_PKGS := slurm-wlm slurmdbd munge mariadb-server mariadb-client
SLURM_DIR ?= /tmp/towerbench-slurm
slurm-deps:
	@if [ "$$(id -u)" != 0 ]; then echo "make slurm-deps installs Debian packages and must run as root: apt-get install $(SLURM_PKGS)" >&2; exit 1; fi
	apt-get install -y -q $(SLURM_PKGS) >/dev/null || { apt-get update -q >/dev/null && apt-get install -y -q $(SLURM_PKGS) >/dev/null; }

# Debian's Chromium, for tests/figures/test_view.py (the 3-D viewer in a real headless browser), as root
browser-deps:
	@if [ "$$(id -u)" != 0 ]; then echo "make browser-deps installs Debian's chromium and must run as root" >&2; exit 1; fi
	apt-get install -y -q chromium >/dev/null || { apt-get update -q >/dev/null && apt-get install -y -q chromium >/dev/null; }

slurm-up:
	scripts/slurm_cluster.sh up $(SLURM_DIR)

slurm-down:
	scripts/slurm_cluster.sh down $(SLURM_DIR)

slurm-check: $(STAMP)
	scripts/slurm_check.sh

# every committed experiment, from scratch, at one clean commit (scripts/make_paper.sh, 49 min on one
# core at 5a4f2ec), then runs.csv, the tables and the figures; then the seeded-disturbance pairs and the committed suite
paper: $(STAMP)
	scripts/make_paper.sh
	scripts/make_disturbance_seeds.sh
	scripts/make_ladder.sh

# the seeded-disturbance pairs (replanner on and off, same pushes) at one clean commit, into
# results/disturbance_seeds (scripts/make_disturbance_seeds.sh; the 140 committed runs: 52 min on one core at 5a4f2ec)
disturbance-seeds: $(STAMP)
	scripts/make_disturbance_seeds.sh

# the committed problem suite conf/suite/ladder.yaml with stl, stl_energy and rrtstar, at one clean
# commit, into results/ladder (scripts/make_ladder.sh; about 40 min on 2 cores)
ladder: $(STAMP)
	scripts/make_ladder.sh

figures: $(STAMP)
	$(BIN)/python -m paper_figs.make_all results
	$(BIN)/python -m paper_figs.make_all results/ladder

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_planner.py
	$(BIN)/python benchmarks/bench_replan.py

clean:
	rm -rf $(VENV) runs outputs multirun
