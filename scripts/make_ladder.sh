#!/usr/bin/env bash
# The committed problem suite, from scratch at one commit: `make ladder` (COMMIT=<rev> for another).
#
# conf/suite/ladder.yaml is made into its instances and run with stl, stl_energy and rrtstar
# (two runs at a time, one core each; harness.timeout_s=240 makes a run that takes longer a
# timeout row: where a method breaks is what the ladder shows), in a detached worktree of the
# commit, so every row names that commit and a clean tree. check_runs then requires exactly that,
# and only then is results/ladder replaced whole: runs/, runs.csv, the tables and the figures.
# stl_milp is not run: it proves 2d4t in seconds, but 4d8t can run to its 300 s limit (README, "The exact optimum").
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
SUITE=${SUITE:-ladder}   # a name in conf/suite, or a suite folder
OUT=${OUT:-results/ladder}
if [ -d "$SUITE" ]; then SUITE=$(cd "$SUITE" && pwd); fi
source scripts/at_commit.sh ladder
echo "make ladder: commit $sha -> $scratch/runs"
in_tree -m towerbench -m "suite=$SUITE" method=stl,stl_energy,rrtstar harness.timeout_s=240 \
  hydra/launcher=joblib "hydra.launcher.n_jobs=$JOBS" "runs_dir=$scratch/runs"
in_tree -m towerbench.collect "$scratch/runs" --out "$scratch"
if [ -d "$SUITE" ]; then manifest=$SUITE/manifest.json; else manifest=$scratch/runs/suites/$SUITE/manifest.json; fi
n=$(in_tree -c "import json,sys; print(3 * len(json.load(open(sys.argv[1]))['instances']))" "$manifest")
in_tree -m towerbench.check_runs "$scratch/runs.csv" --clean-at "$sha" --expect "$n"
publish_runs "$OUT"
in_tree -m towerbench.collect "$OUT/runs" --out "$OUT" --force
in_tree -m paper_figs.make_all "$OUT"
echo "make ladder: $OUT regenerated at $sha; commit it"
