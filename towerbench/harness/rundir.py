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
import hashlib
import json
import os
import platform
import re
import secrets
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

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


def new_stage(runs_dir: str | Path) -> Path:
    """A fresh staging directory on the same filesystem as the runs (so the final rename is atomic)."""
    root = Path(runs_dir) / STAGING
    root.mkdir(parents=True, exist_ok=True)
    path = root / f"{_host()}-{os.getpid()}-{secrets.token_hex(4)}"
    path.mkdir()
    return path


@contextlib.contextmanager
def staged(runs_dir: str | Path):
    """A new stage (``new_stage``), removed when the block raises: no half-written stage stays behind."""
    stage = new_stage(runs_dir)
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale(runs_dir: str | Path) -> list[Path]:
    """Remove staging directories of this host whose process is gone (a ``kill -9`` leaves them)."""
    root, removed = Path(runs_dir) / STAGING, []
    if not root.is_dir():
        return removed
    for d in root.iterdir():
        host, _, rest = d.name.partition("-")
        pid = rest.split("-", 1)[0]
        if host == _host() and pid.isdigit() and int(pid) != os.getpid() and not _alive(int(pid)):
            shutil.rmtree(d, ignore_errors=True) if d.is_dir() else d.unlink(missing_ok=True)
            removed.append(d)
    return removed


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


def progress_csv(progress) -> str:
    """A method's anytime progress (PlanResult.progress) as CSV: time_s (since plan() began), claimed_robustness."""
    lines = ["time_s,claimed_robustness"] + [f"{float(t)!r},{float(v)!r}" for t, v in progress]
    return "\n".join(lines) + "\n"


def write_file(stage: Path, name: str, text: str) -> None:
    atomic_write_bytes(stage / name, text.encode())


def commit(stage: Path, dest: Path) -> bool:
    """Move a sealed staging directory to ``dest`` whole; False (and the stage removed) when kept out.

    A failed row (error, crashed, timeout) does not replace a completed run already at ``dest``.
    """
    new = read_row(stage)
    if dest.exists():
        try:
            old = read_row(dest)
        except (DamagedRunError, MissingRunError):
            old = None
        if old is not None and old["status"] not in FAILED and new["status"] in FAILED:
            shutil.rmtree(stage, ignore_errors=True)
            return False
        trash = stage.with_name(stage.name + ".old")
        os.rename(dest, trash)
        os.rename(stage, dest)
        shutil.rmtree(trash, ignore_errors=True)
    else:
        dest.parent.mkdir(parents=True, exist_ok=True)
        os.rename(stage, dest)
    return True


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
    """The verified result.json of ``run_dir``; DamagedRunError says what does not match."""
    from towerbench.harness.schema import type_errors

    run_dir = Path(run_dir)
    path = run_dir / "result.json"
    if not path.is_file():
        raise MissingRunError(f"{run_dir}: no saved run here (no result.json); run `towerbench` (or `make run`) "
                              f"first, and give the run directory it prints")
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise DamagedRunError(f"{run_dir}: result.json is not readable JSON ({e})") from None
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
            f = run_dir / name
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


def _states(path: Path, name: str, columns: list[str], n_drones: int) -> tuple[np.ndarray, dict]:
    try:
        df = pd.read_csv(path / name)
    except (OSError, ValueError) as e:
        raise DamagedRunError(f"{path}: {name} is not readable ({e})") from None
    lack = [c for c in columns if c not in df.columns]
    if lack:
        raise DamagedRunError(f"{path}: {name} lacks columns {', '.join(lack)}")
    if df.empty:
        raise DamagedRunError(f"{path}: {name} has a header and no rows")
    df = df.sort_values(["drone", "t"])
    drones = sorted(df["drone"].unique())
    if drones != list(range(1, n_drones + 1)):
        raise DamagedRunError(f"{path}: {name} has drones {drones}, the scenario has {n_drones}")
    per = [df[df["drone"] == d] for d in drones]
    if len({len(g) for g in per}) != 1:
        raise DamagedRunError(f"{path}: {name} has a different number of samples per drone")
    t = per[0]["t"].to_numpy()
    return t, {c: np.stack([g[c].to_numpy() for g in per]) for c in columns}


def _xyz(cols: dict, names: list[str]) -> np.ndarray:
    """Columns (n_drones, n_steps) stacked into (n_drones, n_steps, len(names))."""
    return np.stack([cols[c] for c in names], axis=-1)


def load_run(path: str | Path) -> RunData:
    """A saved run with its plan, verified against its checksums (MissingRunError when there is no plan)."""
    from towerbench.scenarios import scenario_from_json

    path = Path(path)
    row = read_row(path)
    missing = [f for f in ("scenario.json", "trajectory.csv") if f not in row["files"]]
    if missing:
        raise MissingRunError(f"{path}: this run has no {' or '.join(missing)} (status {row['status']}: no plan "
                              f"to draw)")
    scn = scenario_from_json(json.loads((path / "scenario.json").read_text()))
    t, cols = _states(path, "trajectory.csv", TRAJECTORY_COLUMNS, scn.n_drones)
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
    path = Path(path)
    run = load_run(path)
    missing = [f for f in ("flown.csv", "flight.json") if f not in run.row["files"]]
    if missing:
        raise MissingRunError(f"{path}: not a flown run (missing {', '.join(missing)}); run `towerbench ... "
                              f"flight=nominal` (or `towerbench experiment=flight`) first")
    _, cols = _states(path, "flown.csv", FLOWN_COLUMNS, run.scenario.n_drones)
    return FlightData(run, _xyz(cols, ["x", "y", "z"]), _xyz(cols, ["vx", "vy", "vz"]),
                      _xyz(cols, ["ref_x", "ref_y", "ref_z"]), json.loads((path / "flight.json").read_text()))


def load_run_and_flight(path: str | Path) -> tuple[RunData, FlightData | None]:
    """A saved run (``load_run``) and, when it was flown, its flight (``load_flight``)."""
    run = load_run(path)
    return run, (load_flight(run.path) if "flown.csv" in run.row["files"] else None)
