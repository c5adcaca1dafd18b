#!/usr/bin/env bash
# Regenerate results/ from scratch at one commit: `make paper`.
#
# Refuses a tree with uncommitted changes to tracked files (the rows would not come from the
# commit they name). Runs every committed experiment, one job at a time (runtimes are not
# shared), into a scratch directory outside results/, then replaces results/runs with it whole
# and rebuilds runs.csv, the summary tables and the figures. An interrupted regeneration leaves
# results/ as it was.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
EXPERIMENTS=${EXPERIMENTS:-"paper energy energy_tradeoff allocation flight flight_4d8t disturbance replanner_sensitivity replanner_start replanner_hold"}
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then
  echo "make paper: tracked files have uncommitted changes; commit them first (results must name a clean commit)" >&2
  git status --short --untracked-files=no >&2
  exit 2
fi
sha=$(git rev-parse HEAD)
scratch=${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/towerbench-paper-XXXXXX")}
echo "make paper: commit $sha, experiments: $EXPERIMENTS -> $scratch"
for e in $EXPERIMENTS; do
  "$BIN/towerbench" "experiment=$e" "runs_dir=$scratch/runs"
done
"$BIN/python" -m towerbench.collect "$scratch/runs" --out "$scratch"
"$BIN/python" -m towerbench.check_runs "$scratch/runs.csv" --clean-at "$sha"
if [ -n "$(git status --porcelain --untracked-files=no)" ] || [ "$(git rev-parse HEAD)" != "$sha" ]; then
  echo "make paper: the tree changed while the experiments ran; results/ left as it was ($scratch kept)" >&2
  exit 2
fi
rm -rf results/runs.old
[ -d results/runs ] && mv results/runs results/runs.old
mv "$scratch/runs" results/runs
rm -rf results/runs.old
"$BIN/python" -m towerbench.collect results/runs --out results
"$BIN/python" -m paper_figs.make_all results
echo "make paper: results/ regenerated at $sha"
