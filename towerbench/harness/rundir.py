"""Run directories: where a run lives, how it is written (whole, at once) and read back (verified).

A run lives in ``RUNS_DIR/<scenario>/<method>/seed<seed>-<config hash>``: the hash decides
the directory, so two configs never share one, and the names are only for people (sanitised
to one path component each, never a path). A run is written into a staging directory under
``RUNS_DIR/.staging`` and renamed into place whole, so a reader sees the old run or the new
one, never a mix; a failed run (error, crashed, timeout) never replaces a completed one.
``result.json`` is written last in the staging directory: it carries a SHA-256 of every file
it vouches for and of its own content, and every reader (the cache, ``collect``, the figure
scripts) verifies them before trusting the run.

This is the one module that writes and reads run directories; ``paper_figs`` reads through it.
"""

from __future__ import annotations

import contextlib
import csv
import ctypes
import errno
import fcntl
import hashlib
import io
import json
import os
import platform
import re
import secrets
import shutil
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from towerbench.contract import ANYTIME_FIELDS
from towerbench.harness.io import _clean, atomic_write_bytes, atomic_write_json

STAGING = ".staging"
VOUCHED = ("config.yaml", "scenario.json", "trajectory.csv", "progress.csv", "flown.csv", "flight.json")
FAILED = ("error", "crashed", "timeout")  # rows that never replace a completed run
KEYS = ("scenario", "method", "seed", "status", "config_hash")
TRAJECTORY_COLUMNS = ["t", "drone", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]
FLOWN_COLUMNS = TRAJECTORY_COLUMNS + ["ref_x", "ref_y", "ref_z"]


class MissingRunError(FileNotFoundError):
    """No saved run (or not the files asked for) at a path."""


class DamagedRunError(ValueError):
    """A run directory whose files do not match what its result.json vouches for."""


# ------------------------------------------------------------------------------------------
# where a run lives
def safe_name(s, limit: int = 64) -> str:
    """One path component for people: letters, digits and ``_.=-`` kept, the rest ``_``, no leading dot."""
    out = re.sub(r"[^A-Za-z0-9_.=-]+", "_", str(s)).strip("._")[:limit]
    return out or "_"


def run_path(runs_dir: str | Path, scenario, method, seed, chash: str) -> Path:
    return Path(runs_dir) / safe_name(scenario) / safe_name(method) / f"seed{safe_name(seed, 24)}-{safe_name(chash)}"


# ------------------------------------------------------------------------------------------
# writing
def _host() -> str:
    return safe_name(platform.node() or "host", 32).replace("-", "_")


# The process that made a stage holds an exclusive flock on ``.staging/<stage>.lock`` until the stage is
# committed or discarded. The kernel drops the lock when the process dies (kill -9 included), in any PID
# namespace and over NFS, so "its owner is gone" is "its lock can be taken", never a guess from a pid.
_HELD: dict[str, int] = {}


def new_stage(runs_dir: str | Path) -> Path:
    """A fresh staging directory on the same filesystem as the runs (so the final rename is atomic), locked."""
    root = Path(runs_dir) / STAGING
    root.mkdir(parents=True, exist_ok=True)
    path = root / f"{_host()}-{os.getpid()}-{secrets.token_hex(4)}"
    fd = os.open(root / f"{path.name}.lock", os.O_RDWR | os.O_CREAT, 0o644)
    fcntl.flock(fd, fcntl.LOCK_EX)  # a new file: nobody else holds it
    _HELD[str(path)] = fd
    try:
        path.mkdir()
    except BaseException:
        release(path)
        raise
    return path


def release(stage: Path) -> None:
    """Give up the stage's lock (its directory has been committed or removed)."""
    fd = _HELD.pop(str(stage), None)
    lock = stage.with_name(stage.name + ".lock")
    if fd is not None:
        try:
            lock.unlink(missing_ok=True)
        finally:
            os.close(fd)


def discard(stage: Path) -> None:
    """Remove a stage that will not be committed, and its lock."""
    shutil.rmtree(stage, ignore_errors=True)
    release(stage)


@contextlib.contextmanager
def staged(runs_dir: str | Path):
    """A new stage (``new_stage``), removed when the block raises: no half-written stage stays behind."""
    stage = new_stage(runs_dir)
    try:
        yield stage
    except BaseException:
        discard(stage)
        raise


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


# the worker's job file and its method's last report_progress line (and that line's temp file)
_JOB_FILES = (".job.json.progress.tmp", ".job.json.progress", ".job.json")
_SUFFIXES = (".lock", ".dest", ".old", *_JOB_FILES)


def _base(name: str) -> str:
    """The stage an entry of .staging belongs to (its lock, sidecars, job file, or an atomic write's temp file)."""
    if name.startswith(".") and name.endswith(".tmp"):  # atomic_write_bytes' ".<name>.<random>.tmp"
        name = name[1:-len(".tmp")].rsplit(".", 1)[0]
    for suffix in _SUFFIXES:
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return name


def _owner_gone(root: Path, base: str):
    """The lock fd of a stage whose owner is gone (the caller closes it), True for an unlocked legacy stage of a
    dead process of this host, or None while its owner lives (or cannot be told)."""
    lock = root / f"{base}.lock"
    try:
        fd = os.open(lock, os.O_RDWR)
    except FileNotFoundError:  # a stage of a towerbench before locks (or one being created this instant)
        host, _, rest = base.partition("-")
        pid = rest.split("-", 1)[0]
        if (root / base).is_dir() and host == _host() and pid.isdigit() and int(pid) != os.getpid() \
                and not _alive(int(pid)):
            return True
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return None
    return fd


def clean_stale(runs_dir: str | Path) -> list[Path]:
    """Clear the staging entries of processes that are gone, without ever losing a sealed run.

    A stage that never reached ``commit`` is removed (the run at its destination is untouched). One
    caught inside ``commit`` (its ``.dest`` names where it was going) is finished: when the destination
    holds a whole run, the stage (the replaced run, or the new one not yet moved) goes, after its derived
    files are carried over; when it does not, the stage's whole run is moved there.
    """
    root, removed = Path(runs_dir) / STAGING, []
    if not root.is_dir():
        return removed
    for base in sorted({_base(e.name) for e in root.iterdir()}):
        gone = _owner_gone(root, base)
        if gone is None:
            continue
        try:
            removed += _finish(root, base)
        finally:
            if gone is not True:
                (root / f"{base}.lock").unlink(missing_ok=True)
                os.close(gone)
    return removed


def _row_or_none(path: Path) -> dict | None:
    try:
        return read_row(path)
    except (MissingRunError, DamagedRunError, OSError):
        return None


def _whole(path: Path) -> bool:
    return _row_or_none(path) is not None


def _finish(root: Path, base: str) -> list[Path]:
    side = root / f"{base}.dest"
    dest = Path(side.read_text().strip()) if side.is_file() else None
    out = []
    for entry in (root / base, root / f"{base}.old"):
        if not entry.is_dir():
            continue
        if dest is not None and not _whole(dest) and _whole(entry):
            if dest.exists():
                shutil.rmtree(dest, ignore_errors=True)
            os.rename(entry, dest)  # the only whole copy goes where a reader looks
            continue
        if dest is not None and _whole(dest):
            carry_over(entry, dest)
        shutil.rmtree(entry, ignore_errors=True)
        out.append(entry)
    leftovers = [root / f"{base}{j}" for j in _JOB_FILES] + [side] + [e for e in root.iterdir()
                                                    if e.name.startswith(f".{base}.") and e.name.endswith(".tmp")]
    for f in leftovers:
        if f.exists():
            f.unlink()
            out.append(f)
    return out


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _row_digest(doc: dict) -> str:
    body = {k: v for k, v in doc.items() if k != "row_sha256"}
    return hashlib.sha256(json.dumps(_clean(body), sort_keys=True, allow_nan=False).encode()).hexdigest()


def seal(stage: Path, row: dict, solver_info: dict | None = None) -> dict:
    """Write ``result.json`` last: the row, the SHA-256 of every file present, and its own digest."""
    files = {f: sha256_file(stage / f) for f in VOUCHED if (stage / f).is_file()}
    doc = _clean({**row, "solver_info": solver_info or {}, "files": files})
    doc["row_sha256"] = _row_digest(doc)
    atomic_write_json(stage / "result.json", doc)
    return doc


def progress_csv(points) -> str:
    """A plan's anytime data (``PlanResult.anytime``) as CSV: ``time_s`` (since plan() began), then
    ``contract.ANYTIME_FIELDS`` and ``phase``; a value the method did not give is an empty cell, never 0."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["time_s", *ANYTIME_FIELDS, "phase"])
    for p in points:
        w.writerow([f"{p.time_s:.6f}", *("" if getattr(p, k) is None else f"{getattr(p, k):.10g}" for k in ANYTIME_FIELDS),
                    p.phase])
    return buf.getvalue()


def write_file(stage: Path, name: str, text: str) -> None:
    atomic_write_bytes(stage / name, text.encode())


DERIVED_NOTE = "carried over from the run it replaced"


def commit(stage: Path, dest: Path) -> bool:
    """Move a sealed staging directory to ``dest`` whole; False (and the stage removed) when kept out.

    A reader finds the old run or the new one at ``dest``, never neither and never a mix: an absent
    destination is one rename; a present one is swapped with the stage in one step (Linux's
    ``renameat2(RENAME_EXCHANGE)``), and the replaced run is then removed from the stage's place.
    Concurrent commits of one destination each swap atomically; the last one stands. Files that
    tools wrote into the replaced run (figures, views, exports) are carried over into the new one.
    A failed row (error, crashed, timeout) does not replace a completed run already at ``dest``.
    """
    new = read_row(stage)
    dest = Path(os.path.abspath(dest))
    if new["status"] in FAILED and _completed(dest):
        discard(stage)
        return False
    dest.parent.mkdir(parents=True, exist_ok=True)
    side = stage.with_name(stage.name + ".dest")
    atomic_write_bytes(side, str(dest).encode())  # where it was going, for clean_stale after a crash
    try:
        try:
            os.rename(stage, dest)  # dest absent
            return True
        except OSError as e:
            if e.errno not in (errno.EEXIST, errno.ENOTEMPTY):
                raise
        replaced = _swap(stage, dest)
        if new["status"] in FAILED and _completed(replaced):  # a completed run arrived meanwhile: it stays
            _swap(replaced, dest)
            shutil.rmtree(replaced, ignore_errors=True)
            return False
        carry_over(replaced, dest)
        shutil.rmtree(replaced, ignore_errors=True)
        return True
    finally:
        side.unlink(missing_ok=True)
        release(stage)


def _completed(path: Path) -> bool:
    row = _row_or_none(path)
    return row is not None and row["status"] not in FAILED


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _swap(stage: Path, dest: Path) -> Path:
    """Exchange the stage and the run at ``dest`` atomically; returns where the replaced run now is.

    Without ``renameat2`` (not Linux, or a filesystem that lacks it) it is two renames, the replaced run
    kept as ``<stage>.old`` in between so that ``clean_stale`` can put it back after a crash.
    """
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        fn = None
    if fn is not None:
        if fn(_AT_FDCWD, os.fsencode(stage), _AT_FDCWD, os.fsencode(dest), _RENAME_EXCHANGE) == 0:
            return stage
        err = ctypes.get_errno()
        if err not in (errno.EINVAL, errno.ENOSYS, errno.EPERM):
            raise OSError(err, os.strerror(err), str(dest))
    old = stage.with_name(stage.name + ".old")
    os.rename(dest, old)
    os.rename(stage, dest)
    return old


def carry_over(old: Path, new: Path) -> list[str]:
    """Move what tools wrote into the replaced run ``old`` (anything it does not vouch for) into ``new``."""
    moved = []
    for entry in sorted(old.iterdir()) if old.is_dir() else []:
        if entry.name in VOUCHED or entry.name == "result.json" or (new / entry.name).exists():
            continue
        os.rename(entry, new / entry.name)
        moved.append(entry.name + ("/" if (new / entry.name).is_dir() else ""))
    if moved:
        import sys

        print(f"towerbench: {', '.join(moved)} {DERIVED_NOTE} into {new} (made from the replaced run's plan; "
              f"rebuild them for this one)", file=sys.stderr)
    return moved


def trajectory_csv(tr) -> str:
    lines = [",".join(TRAJECTORY_COLUMNS)]
    for d in range(tr.n_drones):
        block = np.column_stack([tr.t, np.full(tr.t.size, d + 1), tr.p[d], tr.v[d], tr.a[d]])
        for r in block:
            lines.append(f"{r[0]:.4f},{int(r[1])}," + ",".join(f"{x:.9g}" for x in r[2:]))
    return "\n".join(lines) + "\n"


def flown_csv(flight) -> str:
    """Flown states on the Ts grid beside the reference tracked (plan with replanned segments)."""
    fl, rf = flight.flown, flight.reference
    lines = [",".join(FLOWN_COLUMNS)]
    for d in range(fl.n_drones):
        block = np.column_stack([fl.p[d], fl.v[d], fl.a[d], rf.p[d]])
        for t, r in zip(fl.t, block):
            lines.append(f"{t:.4f},{d + 1}," + ",".join(f"{x:.9g}" for x in r))
    return "\n".join(lines) + "\n"


def flight_json(flight, row: dict) -> dict:
    """Disturbances, triggers and the replanned segments (knots), for the figures."""
    ref = flight.reference_ref
    segs = [{"drone": d + 1, "knot_t": s.knot_t.tolist(), "knots": s.knots.tolist()}
            for d in range(len(ref.segments)) for s in ref.segments[d] if s.knots is not None]
    return {"flight": row.get("flight"), "disturbances": json.loads(row["p_flight_disturbances"]),
            "triggers": [tr.to_json() for tr in flight.triggers], "segments": segs}


# ------------------------------------------------------------------------------------------
# reading
def read_row(run_dir: str | Path, *, verify_files: bool = True) -> dict:
    """The verified result.json of ``run_dir``; DamagedRunError says what does not match.

    A commit may swap a new run in while this reads (a different directory at the same path): every
    file is read from the one directory that was there when the read began (``_steady``), and a read
    that fails because that directory was swapped out and removed meanwhile is made again from the new
    one. Only a run that fails while it stays in place is damaged.
    """
    return _steady(Path(run_dir), lambda src, shown: _read_row(src, shown, verify_files))


def _identity(path: Path):
    try:
        st = os.stat(path)
    except OSError:
        return None
    return st.st_dev, st.st_ino


def _named(e: Exception, src: Path, path: Path) -> str:
    """An error's text with the held directory (``_steady``'s ``src``) named by the run's own path."""
    return str(e).replace(str(src), str(path))


def _read_row(src: Path, run_dir: Path, verify_files: bool) -> dict:
    """The checks of ``read_row`` on the files under ``src``; messages name ``run_dir``."""
    from towerbench.harness.schema import type_errors

    path = src / "result.json"
    if not path.is_file():
        raise MissingRunError(f"{run_dir}: no saved run here (no result.json); run `towerbench` (or `make run`) "
                              f"first, and give the run directory it prints")
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise DamagedRunError(f"{run_dir}: result.json is not readable JSON ({_named(e, src, run_dir)})") from None
    if not isinstance(doc, dict):
        raise DamagedRunError(f"{run_dir}: result.json is not a JSON object")
    missing = [k for k in KEYS if k not in doc]
    if missing:
        raise DamagedRunError(f"{run_dir}: result.json lacks {', '.join(missing)}")
    if "row_sha256" not in doc or not isinstance(doc.get("files"), dict):
        raise DamagedRunError(f"{run_dir}: result.json carries no checksums (written by an older towerbench); "
                              f"re-run it")
    if doc["row_sha256"] != _row_digest(doc):
        raise DamagedRunError(f"{run_dir}: result.json was changed after it was written (its checksum differs)")
    bad = type_errors({k: v for k, v in doc.items() if k not in ("solver_info", "files", "row_sha256")})
    if bad:
        raise DamagedRunError(f"{run_dir}: result.json: {bad[0]}")
    if verify_files:
        for name, digest in doc["files"].items():
            f = src / name
            if not f.is_file():
                raise DamagedRunError(f"{run_dir}: {name} is missing (result.json vouches for it)")
            if sha256_file(f) != digest:
                raise DamagedRunError(f"{run_dir}: {name} differs from what result.json vouches for (checksum)")
    return doc


@dataclass(frozen=True)
class RunData:
    path: Path
    row: dict
    scenario: object  # towerbench.scenarios.Scenario
    t: np.ndarray  # (n_steps,)
    p: np.ndarray  # (n_drones, n_steps, 3)
    v: np.ndarray
    a: np.ndarray

    @property
    def label(self) -> str:
        return f"{self.row['scenario']} / {self.row['method']} / seed {self.row['seed']}"


def _states(src: Path, path: Path, name: str, columns: list[str], n_drones: int) -> tuple[np.ndarray, dict]:
    """The columns of a saved states file (t, drone, ...) per drone: {column: (n_drones, n_samples)}, and t.

    Parsed by numpy (correctly rounded, as float() is), not pandas: the CLI's cache, export and the figures
    read runs back in processes that need nothing else of pandas, whose import costs them a fifth of a
    second. A field that is no number makes the file unreadable."""
    def unreadable(why) -> DamagedRunError:
        return DamagedRunError(f"{path}: {name} is not readable ({why})")

    try:
        with open(src / name, newline="") as f:
            header = [h.strip() for h in next(csv.reader([f.readline()]), [])]
            lack = [c for c in columns if c not in header]
            if header and not lack:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", UserWarning)  # numpy's "input contained no data": said below
                    data = np.loadtxt(f, delimiter=",", usecols=[header.index(c) for c in columns], ndmin=2)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise unreadable(_named(e, src, path)) from None
    if not header:
        raise unreadable("no columns to parse from file")
    if lack:
        raise DamagedRunError(f"{path}: {name} lacks columns {', '.join(lack)}")
    if data.shape[0] == 0:
        raise DamagedRunError(f"{path}: {name} has a header and no rows")
    col = {c: data[:, j] for j, c in enumerate(columns)}
    if not np.array_equal(col["drone"], np.round(col["drone"])):
        raise DamagedRunError(f"{path}: {name} has drone numbers that are not whole")
    col["drone"] = col["drone"].astype(np.int64)
    order = np.lexsort((col["t"], col["drone"]))  # by drone, then t (stable)
    col = {c: v[order] for c, v in col.items()}
    drones = np.unique(col["drone"]).tolist()
    if drones != list(range(1, n_drones + 1)):
        raise DamagedRunError(f"{path}: {name} has drones {drones}, the scenario has {n_drones}")
    counts = np.bincount(col["drone"])[1:]
    if len(set(counts.tolist())) != 1:
        raise DamagedRunError(f"{path}: {name} has a different number of samples per drone")
    per = int(counts[0])
    return col["t"][:per], {c: v.reshape(n_drones, per) for c, v in col.items()}


def _xyz(cols: dict, names: list[str]) -> np.ndarray:
    """Columns (n_drones, n_steps) stacked into (n_drones, n_steps, len(names))."""
    return np.stack([cols[c] for c in names], axis=-1)


def _steady(path: Path, load):
    """``load(src, path)`` of the run at ``path``: every file read under ``src``, messages naming ``path``.

    Where Linux's ``/proc/self/fd`` is at hand, ``src`` is the directory that is at ``path`` when the
    read begins, held open: a commit that swaps another run in meanwhile changes nothing that is read,
    and its number cannot be given to a new directory while it is held (a path compared by device and
    inode number alone would be fooled by a run swapped in under a reused number, and read as a mix
    of two). A read that fails while another directory has taken ``path`` is made again from that
    one (a file of the held directory may vanish as the replaced run is removed); one that fails while
    its directory stays is the run's own failure. Elsewhere ``src`` is
    ``path``, and a read is made again when the directory at ``path`` changed while it read."""
    for attempt in range(16):
        try:
            fd = os.open(path, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        except OSError:  # nothing (or no directory) there: the loader says so in its own words
            return load(path, path)
        try:
            held = Path(f"/proc/self/fd/{fd}")
            pinned = held.is_dir()
            src = held if pinned else path
            mine = os.fstat(fd)
            try:
                out = load(src, path)
            except (DamagedRunError, MissingRunError, OSError):  # OSError: a file removed with the swapped-out run
                if attempt == 15 or _identity(path) == (mine.st_dev, mine.st_ino):
                    raise
                continue
            if pinned or _identity(path) == (mine.st_dev, mine.st_ino):
                return out
        finally:
            os.close(fd)
    return load(path, path)


def load_run(path: str | Path) -> RunData:
    """A saved run with its plan, verified against its checksums (MissingRunError when there is no plan)."""
    return _steady(Path(path), _load_run)


def _load_run(src: Path, path: Path) -> RunData:
    from towerbench.scenarios import scenario_from_json

    row = _read_row(src, path, True)
    missing = [f for f in ("scenario.json", "trajectory.csv") if f not in row["files"]]
    if missing:
        raise MissingRunError(f"{path}: this run has no {' or '.join(missing)} (status {row['status']}: no plan "
                              f"to draw)")
    scn = scenario_from_json(json.loads((src / "scenario.json").read_text()))
    t, cols = _states(src, path, "trajectory.csv", TRAJECTORY_COLUMNS, scn.n_drones)
    if t.size != scn.params.n_steps:
        raise DamagedRunError(f"{path}: trajectory.csv has {t.size} samples per drone, the scenario's Ts grid "
                              f"{scn.params.n_steps}")
    return RunData(path, row, scn, t, _xyz(cols, ["x", "y", "z"]), _xyz(cols, ["vx", "vy", "vz"]),
                   _xyz(cols, ["ax", "ay", "az"]))


@dataclass(frozen=True)
class FlightData:
    """A flown run: the plan (RunData), the flown states and the reference tracked, and flight.json."""

    run: RunData
    p: np.ndarray  # flown positions (n_drones, n_steps, 3)
    v: np.ndarray
    ref: np.ndarray  # reference tracked (plan with replanned segments)
    events: dict  # flight.json: disturbances, triggers, segments


def load_flight(path: str | Path) -> FlightData:
    """A flown run: its plan (``load_run``), the flown states and flight.json, all of one run."""
    return _steady(Path(path), _load_flight)


def _load_flight(src: Path, path: Path, run: RunData | None = None) -> FlightData:
    run = _load_run(src, path) if run is None else run
    missing = [f for f in ("flown.csv", "flight.json") if f not in run.row["files"]]
    if missing:
        raise MissingRunError(f"{path}: not a flown run (missing {', '.join(missing)}); run `towerbench ... "
                              f"flight=nominal` (or `towerbench experiment=flight`) first")
    _, cols = _states(src, path, "flown.csv", FLOWN_COLUMNS, run.scenario.n_drones)
    return FlightData(run, _xyz(cols, ["x", "y", "z"]), _xyz(cols, ["vx", "vy", "vz"]),
                      _xyz(cols, ["ref_x", "ref_y", "ref_z"]), json.loads((src / "flight.json").read_text()))


def load_run_and_flight(path: str | Path) -> tuple[RunData, FlightData | None]:
    """A saved run (``load_run``) and, when it was flown, its flight (``load_flight``), both read in one
    steady read: of one run, whatever a commit swaps in meanwhile."""
    return _steady(Path(path), _load_run_and_flight)


def _load_run_and_flight(src: Path, path: Path) -> tuple[RunData, FlightData | None]:
    run = _load_run(src, path)
    return run, (_load_flight(src, path, run) if "flown.csv" in run.row["files"] else None)
