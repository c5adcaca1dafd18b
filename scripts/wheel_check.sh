#!/usr/bin/env bash
# CI's wheel stage (make wheel-check): the wheel is the product. Builds the wheel from this checkout,
# installs it into a fresh venv outside the checkout, and from an empty folder plans, locates, views,
# animates, exports, collects, reports and calls the API, as a new user would. Nothing here may read
# the checkout: the folder is empty and the venv holds only the wheel and its dependencies.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
PY="${PY:-python3}"
WORK="$(mktemp -d /tmp/towerbench-wheel.XXXXXX)"
trap 'rm -rf "$WORK"' EXIT
step() { echo "wheel-check: $*"; }

step "build the wheel from $ROOT"
"$PY" -m pip wheel -q --no-deps -w "$WORK/dist" "$ROOT" >/dev/null
WHEEL="$(ls "$WORK"/dist/towerbench-*.whl)"
for member in towerbench/conf/config.yaml towerbench/conf/scenario/power_tower_2d4t.yaml \
              paper_figs/view.py paper_figs/animate.py paper_figs/make_all.py towerbench/report/collect.py \
              towerbench/export/mrs.py towerbench/report/page.py towerbench/report/__main__.py \
              towerbench/conf/suite/ladder.yaml towerbench/suite/__main__.py paper_figs/fig_suite.py \
              hydra_plugins/towerbench_launcher/slurm.py hydra_plugins/towerbench_launcher/sweeper.py \
              towerbench/conf/hydra/sweeper/towerbench.yaml; do
  "$PY" -c "import sys, zipfile; sys.exit(0 if sys.argv[2] in zipfile.ZipFile(sys.argv[1]).namelist() else 1)" \
    "$WHEEL" "$member" || { echo "wheel-check: $member is not in $(basename "$WHEEL")" >&2; exit 1; }
done

step "install $(basename "$WHEEL") into a fresh venv"
"$PY" -m venv "$WORK/venv"
"$WORK/venv/bin/python" -m pip install -q "$WHEEL" 2>&1 | grep -v "^WARNING: Location" || true
"$WORK/venv/bin/python" -c "import towerbench" || { echo "wheel-check: the wheel did not install" >&2; exit 1; }
BIN="$WORK/venv/bin"
mkdir "$WORK/empty"
# a project of one's own under git, the venv inside it (as a .venv in a project is): the rows must not name the
# project's commit as towerbench's
git -C "$WORK" init -q && git -C "$WORK" -c user.name=w -c user.email=w@w commit -q --allow-empty -m project
cd "$WORK/empty"
export PATH="$BIN:$PATH"
export PYTHONPATH=  # nothing of the checkout on the path

step "the package is the installed one, not the checkout"
python - "$ROOT" <<'EOF'
import sys, towerbench, paper_figs
from towerbench.harness.config import CONF_DIR
for where in (towerbench.__file__, paper_figs.__file__, CONF_DIR):
    assert not where.startswith(sys.argv[1]), f"{where} is in the checkout"
print("  towerbench", towerbench.__version__, "from", towerbench.__file__)
EOF

step "towerbench --help and --version"
towerbench --help | grep -q "power_tower_2d4t_short" || { echo "wheel-check: --help lists no scenario" >&2; exit 1; }
towerbench --version
rc=0; towerbench method=stll 2>err.txt || rc=$?
[ "$rc" = 2 ] && grep -q "did you mean stl" err.txt || { echo "wheel-check: a misspelt method gave exit $rc" >&2; exit 1; }

RUN=(scenario=power_tower_2d4t_short method=stl seed=3)
step "towerbench ${RUN[*]}"
towerbench "${RUN[@]}"
step "python -m towerbench.locate"
RUN_DIR="$(python -m towerbench.locate "${RUN[@]}")"
step "python -m paper_figs.view|make_run_figs|animate $RUN_DIR"
python -m paper_figs.view "$RUN_DIR" --out view.html
python -m paper_figs.make_run_figs "$RUN_DIR" figs
python -m paper_figs.animate "$RUN_DIR" --out fleet.gif --fps 4 --dpi 40 --no-progress
step "python -m towerbench.export|export_ompl|collect|claims"
python -m towerbench.export "$RUN_DIR" --format mrs --out mrs
# OMPL from the wheel, on a fifth of rrtstar's default budget (as the tests' rrtstar_quick): the same code, in
# about 3 s instead of 25
rc=0; towerbench scenario=power_tower_2d4t_short method=rrtstar seed=3 method.motion_checks_per_leg=300 >/dev/null || rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ] || { echo "wheel-check: towerbench method=rrtstar exited $rc" >&2; exit 1; }
python -m towerbench.collect runs --out tables
python - <<'EOF'
import pandas as pd, towerbench
d = pd.read_csv("tables/runs.csv")
assert (d["git_sha"] == "unknown").all() and d["git_dirty"].isna().all(), d[["git_sha", "git_dirty"]]
assert (d["v_towerbench"] == towerbench.__version__).all(), d["v_towerbench"]
EOF
python -m towerbench.export_ompl tables/runs.csv --out tb.log
python -m towerbench.claims tables >/dev/null
step "python -m towerbench.report runs"
python -m towerbench.report runs --out report.html
step "python -m paper_figs.make_all tables"
python -m paper_figs.make_all tables
step "python -m towerbench.suite make (a spec of one's own) and towerbench -m suite=DIR, then again (all cached)"
printf 'name: mine\nseeds: 41\ncases:\n  - {n_drones: 1, towers: [1, 2], tightness: 2.0}\n' > spec.yaml
python -m towerbench.suite make spec.yaml --out mine
towerbench -m suite=mine method=stl runs_dir=suite_runs
# resumed from the wheel: both runs are on disk (the installed sweeper and its config), nothing is planned again
towerbench -m suite=mine method=stl runs_dir=suite_runs > resumed.txt
grep -q "2 runs: 2 cached, 0 to run" resumed.txt && grep -q "statuses: 2 cached:solved" resumed.txt \
  && ! grep -q "SUCCESS" resumed.txt || { echo "wheel-check: the resumed suite sweep ran again:" >&2; cat resumed.txt >&2; exit 1; }
python -m towerbench.collect suite_runs --out suite_tables
python -c "import pandas as pd; d = pd.read_csv('suite_tables/runs.csv'); assert len(d) == 2 and set(d['suite']) == {'mine'}, d"
step "the API"
python - <<'EOF'
import towerbench.api as tb
res = tb.plan("power_tower_2d4t_short", method="stl", seed=5)
assert res.success, res
assert res.trajectory is not None and len(res.trajectory) > 0
print("  ", res)
EOF
for f in view.html figs fleet.gif mrs/trajectory_loader.yaml tables/runs.csv tb.log report.html tables/figures/sweep_success.png \
         mine/manifest.json suite_tables/runs.csv; do
  [ -e "$f" ] || { echo "wheel-check: $f was not written" >&2; exit 1; }
done
step "ok: planned, located, viewed, animated, exported, collected, reported, made and ran a suite, and called from the wheel alone"
