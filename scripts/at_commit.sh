# Sourced by the make_*.sh scripts: a detached git worktree of COMMIT (default HEAD) in a scratch
# folder, removed on exit, and in_tree to run PY there, so every row records that commit and a
# clean tree whatever is being edited meanwhile. Sets ROOT, PY, sha, scratch, tree; defines in_tree and
# publish_runs.
# Usage: source scripts/at_commit.sh NAME   (NAME names the scratch folder)
ROOT=$(pwd)
PY=${PY:-$ROOT/.venv/bin/python}
COMMIT=${COMMIT:-HEAD}
sha=$(git rev-parse "$COMMIT^{commit}")
scratch=${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/towerbench-$1-XXXXXX")}
tree="$scratch/tree"
cleanup() { git -C "$ROOT" worktree remove --force "$tree" 2>/dev/null || true; }
trap cleanup EXIT
git worktree add --quiet --detach "$tree" "$sha"
in_tree() { (cd "$tree" && PYTHONPATH="$tree" "$PY" "$@"); }
# publish_runs OUT: replace the folder OUT (relative to ROOT, or absolute) whole by one holding the
# scratch runs as OUT/runs; sets OUT to its absolute path. An interrupted move leaves OUT.old, never half.
publish_runs() {
  OUT=$1
  case "$OUT" in /*) ;; *) OUT="$ROOT/$OUT" ;; esac
  rm -rf "$OUT.old"
  if [ -e "$OUT" ]; then mv "$OUT" "$OUT.old"; fi
  mkdir -p "$OUT"
  mv "$scratch/runs" "$OUT/runs"
  rm -rf "$OUT.old"
}
