#!/usr/bin/env bash
# CI's Slurm stage (make slurm-check): bring a single-node cluster up, run the smoke sweep through
# the Slurm launcher (every method on the short scenario, one job array, at most 2 jobs at once),
# collect and check its rows, then a two-instance problem suite the same way, then run the Slurm tests (tests/harness/test_slurm.py: cancellation, the
# time limit, preemption). The cluster is taken down whatever happens.
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=${TOWERBENCH_SLURM_DIR:-$(mktemp -d /tmp/towerbench-slurm.XXXXXX)}
RUNS=runs/slurm_smoke
BIN=.venv/bin
trap 'scripts/slurm_cluster.sh down "$DIR"' EXIT
scripts/slurm_cluster.sh up "$DIR"
export SLURM_CONF=$DIR/etc/slurm.conf

fail() { echo "slurm-check: $*" >&2; exit 1; }

rm -rf "$RUNS"
if ! $BIN/towerbench experiment=smoke hydra/launcher=slurm hydra.launcher.array_parallelism=2 \
        runs_dir="$RUNS" 2>"$DIR/sweep.err"; then
    cat "$DIR/sweep.err" >&2
    fail "the smoke sweep on Slurm failed"
fi
cat "$DIR/sweep.err" >&2
if grep -i sacct "$DIR/sweep.err"; then fail "submitit warned about sacct while polling (above)"; fi
ls "$RUNS"/.submitit/*/*_submission.sh >/dev/null 2>&1 || fail "no submitit submission script in $RUNS/.submitit"
grep -h -- '--array=' "$RUNS"/.submitit/*/*_submission.sh | grep -qx '#SBATCH --array=0-5%2' ||
    fail "the sweep was not one array of 6 jobs with at most 2 at once: $(grep -h -- '--array' "$RUNS"/.submitit/*/*_submission.sh)"
states=$(sacct -X -n -P -o State | sort | uniq -c)
echo "slurm-check: job states: $(echo $states)"
[[ $(sacct -X -n -P -o State | sort -u) == COMPLETED ]] || fail "not every job completed: $states"
$BIN/python -m towerbench.collect "$RUNS" --out "$RUNS/tables"
$BIN/python -m towerbench.check_runs "$RUNS/tables/runs.csv" --expect 6 --must-succeed stl,stl_energy
# a problem suite is a sweep like any other: its instances through the same launcher
SUITE_RUNS=runs/slurm_suite
rm -rf "$SUITE_RUNS"
printf 'name: slurm_mini\nseeds: 0-1\ncases:\n  - {n_drones: 1, tightness: 2.5}\n' > "$DIR/suite.yaml"
$BIN/towerbench -m "suite=$DIR/suite.yaml" method=stl hydra/launcher=slurm hydra.launcher.array_parallelism=2 \
    runs_dir="$SUITE_RUNS" || fail "the suite sweep on Slurm failed"
$BIN/python -m towerbench.collect "$SUITE_RUNS" --out "$SUITE_RUNS/tables"
$BIN/python -m towerbench.check_runs "$SUITE_RUNS/tables/runs.csv" --expect 2 --must-succeed stl
$BIN/python -m pytest -q -m slurm tests/harness/test_slurm.py
