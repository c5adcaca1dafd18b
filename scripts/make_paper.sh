#!/usr/bin/env bash
# Regenerate results/ from scratch at one commit: `make paper` (COMMIT=<rev> for another).
#
# The experiments run in a detached git worktree of the commit, so every row records that
# commit and a clean tree whatever is being edited meanwhile. Every committed experiment runs
# one job at a time (runtimes are not shared) into a scratch directory; check_runs then
# requires every row to name that commit and a clean tree, and only then is results/runs
# replaced whole and runs.csv, the summary tables and the figures rebuilt. An interrupted or
# failed regeneration leaves results/ as it was.
set -euo pipefail
cd "$(dirname "$0")/.."
EXPERIMENTS=${EXPERIMENTS:-"paper rrtstar20 milp milp_4d8t energy energy_tradeoff allocation flight flight_4d8t disturbance replanner_sensitivity replanner_start replanner_hold"}
source scripts/at_commit.sh paper
echo "make paper: commit $sha, experiments: $EXPERIMENTS -> $scratch/runs"
for e in $EXPERIMENTS; do
  (cd "$tree" && PYTHONPATH="$tree" "$PY" -m towerbench "experiment=$e" "runs_dir=$scratch/runs")
done
(cd "$tree" && PYTHONPATH="$tree" "$PY" -m towerbench.collect "$scratch/runs" --out "$scratch")
(cd "$tree" && PYTHONPATH="$tree" "$PY" -m towerbench.check_runs "$scratch/runs.csv" --clean-at "$sha")
# edit nothing of this script while it runs: bash reads it as it goes
rm -rf results/runs.old
if [ -d results/runs ]; then mv results/runs results/runs.old; fi
mv "$scratch/runs" results/runs
rm -rf results/runs.old
# the tables, figures and claims by the same commit's code, into this tree's results/
in_tree -m towerbench.collect "$ROOT/results/runs" --out "$ROOT/results" --force
in_tree -m paper_figs.make_all "$ROOT/results"
in_tree -m towerbench.claims "$ROOT/results" --readme "$ROOT/README.md"
echo "make paper: results/ regenerated at $sha; commit results/ and README.md"
