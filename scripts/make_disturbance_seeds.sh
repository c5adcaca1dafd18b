#!/usr/bin/env bash
# The seeded-disturbance pairs, from scratch at one commit: `make disturbance-seeds` (COMMIT=<rev>).
#
# experiment=disturbance_seeds (power_tower_2d4t / stl, seeds 0-19), disturbance_seeds_4d8t (stl,
# 0-9) and disturbance_seeds_rrtstar (2d4t / rrtstar, 0-9): each seed flown with the replanner on
# and off under the same seeded pushes (flight=random_pushes). dropout_seeds (2d4t /
# stl, 0-19) and dropout_seeds_4d8t (stl, 0-9) fly seeded link dropouts (flight=random_dropouts) on and
# off, the disturbance under which the controller alone fails: the 140 committed rows. EXPERIMENTS and
# EXPECT (the row count check_runs requires) choose another set: disturbance_seeds_paper flies the 2d4t /
# stl seeds once more with the paper's replanner (accept=always, no hold; 20 rows more, EXPECT=160).
# In a detached worktree of the commit (every row names it and a clean tree), JOBS runs at a time; check_runs requires exactly that,
# and only then is results/disturbance_seeds replaced whole (runs/, runs.csv, tables). The claims
# (towerbench.claims) read these rows beside results/runs.csv. An interrupted run leaves it as it was.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-1}
OUT=${OUT:-results/disturbance_seeds}
EXPERIMENTS=${EXPERIMENTS:-"disturbance_seeds disturbance_seeds_4d8t disturbance_seeds_rrtstar dropout_seeds dropout_seeds_4d8t"}
source scripts/at_commit.sh seeds
echo "make disturbance-seeds: commit $sha, experiments: $EXPERIMENTS -> $scratch/runs"
for e in $EXPERIMENTS; do
  in_tree -m towerbench "experiment=$e" "runs_dir=$scratch/runs" hydra/launcher=joblib "hydra.launcher.n_jobs=$JOBS"
done
in_tree -m towerbench.collect "$scratch/runs" --out "$scratch"
in_tree -m towerbench.check_runs "$scratch/runs.csv" --clean-at "$sha" --expect ${EXPECT:-140}
publish_runs "$OUT"
in_tree -m towerbench.collect "$OUT/runs" --out "$OUT" --force
in_tree -m towerbench.claims "$ROOT/results" --readme "$ROOT/README.md"
echo "make disturbance-seeds: $OUT regenerated at $sha; commit it with results/claims.md and README.md"
