"""Fly a plan elsewhere: ``python -m towerbench.export RUN_DIR --format mrs|csv [--dt 0.2] [--out DIR] [--force]``.

Writes one file per drone, resampled at a fixed ``--dt`` from the run's trajectory.csv:

- ``--format mrs``: ``uav<k>.txt``, the layout of the MRS UAV System's trajectory loader
  (ctu-mrs/mrs_uav_trajectory_loader): one line per sample, ``x y z heading``, separated by
  spaces, no header, and ``trajectory_loader.yaml``, the loader's parameters for them (a file per
  UAV, ``frame_id``, ``dt`` = ``--dt``, no loop, heading used).
- ``--format csv``: ``drone<k>.csv`` with a header ``t,x,y,z,vx,vy,vz,ax,ay,az``.

Beside them ``export.json`` states the frame, the units, ``dt``, the heading rule and the run
it came from (scenario, method, seed, config hash, the row's SHA-256 and its checks).

Frame and units: the scenario's world frame (scenario.json), metres, seconds, radians; x and y
horizontal, z up; t = 0 is the plan's start. For MRS, every UAV's file is in one shared frame,
``--frame-id`` (default ``world_origin``), whose origin must be the scenario's origin (or shift
it with the loader's ``trajectory/offset``); a per-UAV frame such as ``local_origin`` would put
each UAV's coordinates at its own take-off point.
Between the Ts samples the trajectory is the quintic that matches position, velocity and
acceleration at both ends: exact for the jerk-limited primitives of the STL planners.
Heading: the direction of horizontal motion (atan2(vy, vx)), held while the horizontal speed
is below 0.2 m/s, unwrapped (no 2 pi jumps) and turning at most 1 rad/s; 0 (along +x) until
the drone first moves.

A run that is not a checked solution (``success`` false) is refused unless ``--force``; a run whose
row the harness's checks of its saved trajectory contradict (an edit, resealed) is refused always. The
files are written into a new folder and renamed into place whole; an existing export folder
is replaced, any other existing folder is refused. Exit codes: 0 written, 2 refused or bad input.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import sys
from pathlib import Path

import numpy as np

from towerbench.harness.io import atomic_write_json, ensure_dir
from towerbench.harness import judge
from towerbench.harness.rundir import DamagedRunError, MissingRunError, RunData, load_run

FORMATS = ("mrs", "csv")
HEADING_MIN_SPEED = 0.2  # m/s: below this the heading is held
HEADING_RATE_MAX = 1.0  # rad/s: the heading turns at most this fast (a reversal takes pi s, never one sample)
DEFAULT_FRAME_ID = "world_origin"  # one frame shared by every UAV (the loader prefixes a relative one per UAV)
LOADER_YAML = "trajectory_loader.yaml"
_MRS_LINE = re.compile(r"^-?\d+(\.\d+)?( -?\d+(\.\d+)?){3}$")  # the loader's rule: 4 numbers, spaces
MARKER = "export.json"


class ExportError(ValueError):
    """An export that cannot be made; the message names the option or the run's state."""


def sample_times(T: float, dt: float) -> np.ndarray:
    """0, dt, 2 dt, ... up to T (T itself when it is a multiple of dt, to 1e-9 s)."""
    n = int(math.floor(T / dt + 1e-9))
    return np.arange(n + 1) * dt


def resample(run: RunData, t_new: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """p, v, a of every drone at ``t_new``: the quintic Hermite interpolant of the Ts samples."""
    from scipy.interpolate import BPoly

    n_drones = run.p.shape[0]
    out = [np.empty((n_drones, t_new.size, 3)) for _ in range(3)]
    for d in range(n_drones):
        for k in range(3):
            y = np.stack([run.p[d, :, k], run.v[d, :, k], run.a[d, :, k]], axis=1)
            poly = BPoly.from_derivatives(run.t, y)
            for i in range(3):
                out[i][d, :, k] = poly.derivative(i)(t_new) if i else poly(t_new)
    return out[0], out[1], out[2]


def headings(v: np.ndarray, dt: float) -> np.ndarray:
    """(n_steps,) heading of one drone from its velocities (n_steps, 3) every ``dt`` s: continuous.

    The direction of horizontal motion, held while the speed is below HEADING_MIN_SPEED, unwrapped
    (no jump of 2 pi), and turning at most HEADING_RATE_MAX rad/s toward it (a reversal is a turn).
    """
    h = np.zeros(v.shape[0])
    current = 0.0
    step = HEADING_RATE_MAX * dt
    for i, (vx, vy) in enumerate(v[:, :2]):
        if math.hypot(vx, vy) >= HEADING_MIN_SPEED:
            want = math.atan2(vy, vx)
            want = current + (want - current + math.pi) % (2 * math.pi) - math.pi  # the nearest equal angle
            current += min(step, max(-step, want - current))
        h[i] = current
    return h


def _files(fmt: str, t: np.ndarray, p: np.ndarray, v: np.ndarray, a: np.ndarray, frame_id: str = DEFAULT_FRAME_ID
           ) -> dict[str, str]:
    files = {}
    dt = float(t[1] - t[0]) if t.size > 1 else 1.0
    for d in range(p.shape[0]):
        if fmt == "mrs":
            cols = np.column_stack([p[d], headings(v[d], dt)])
            files[f"uav{d + 1}.txt"] = "".join(" ".join(f"{x:.6f}" for x in row) + "\n" for row in cols)
        else:
            cols = np.column_stack([t, p[d], v[d], a[d]])
            files[f"drone{d + 1}.csv"] = "t,x,y,z,vx,vy,vz,ax,ay,az\n" + "".join(
                ",".join(f"{x:.6f}" for x in row) + "\n" for row in cols)
    if fmt == "mrs":
        files[LOADER_YAML] = loader_yaml(p.shape[0], dt, frame_id)
    return files


def loader_yaml(n_drones: int, dt: float, frame_id: str) -> str:
    """The MRS trajectory loader's parameters for these files: one file per UAV, one frame, ``dt``, no loop."""
    uavs = "".join(f"    uav{d}:\n      filename: \"uav{d}.txt\"\n" for d in range(1, n_drones + 1))
    return ("# towerbench export for ctu-mrs/mrs_uav_trajectory_loader: every UAV's file is in one frame,\n"
            f"# {frame_id!r}, whose origin is the scenario's origin (scenario.json); x, y horizontal, z up, metres.\n"
            "trajectory:\n"
            f"  frame_id: \"{frame_id}\"\n"
            f"  dt: {dt:g}\n"
            "  delay: 0.0\n"
            "  loop: false\n"
            "  use_heading: true\n"
            "  fly_now: false\n"
            "  offset: [0.0, 0.0, 0.0, 0.0]\n"
            "  dynamic_uav_name: false\n"
            "  uavs:\n" + uavs)


def export(run_dir: str | Path, fmt: str, dt: float, out: str | Path | None = None, force: bool = False,
           frame_id: str = DEFAULT_FRAME_ID) -> Path:
    """Write the export of ``run_dir`` and return its folder; ExportError when it cannot be made."""
    if fmt not in FORMATS:
        raise ExportError(f"--format must be one of {', '.join(FORMATS)} (got {fmt!r})")
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_/]*", frame_id or ""):
        raise ExportError(f"--frame-id must be a ROS frame name (letters, digits, _ and /) (got {frame_id!r})")
    try:
        run = load_run(run_dir)
        judge.check(run_dir)  # the row's verdict, judged again on the saved trajectory: an edit is refused
    except (MissingRunError, DamagedRunError) as e:
        raise ExportError(str(e)) from None
    T = float(run.t[-1])
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and 1e-3 <= dt <= T):
        raise ExportError(f"--dt must be a number of seconds in [0.001, T = {T:g}] (got {dt!r})")
    row = run.row
    if not row.get("success") and not force:
        failed = [k for k in ("stl_satisfied", "collision_free", "in_workspace", "separated", "within_bounds",
                              "consistent") if row.get(k) is False]
        raise ExportError(f"{run.path} is not a checked solution (status {row['status']}"
                          + (f"; failed: {', '.join(failed)}" if failed else "") + "); --force exports it anyway")
    out = Path(out) if out is not None else run.path / "export" / f"{fmt}-dt{dt:g}"
    if out.exists() and not (out / MARKER).is_file():
        raise ExportError(f"--out {out} exists and is not an export folder; nothing was written")
    t = sample_times(T, float(dt))
    p, v, a = resample(run, t)
    files = _files(fmt, t, p, v, a, frame_id)
    meta = {
        "format": fmt,
        "files": sorted(files),
        "frame_id": frame_id if fmt == "mrs" else None,
        "layout": "x y z heading, space-separated, no header, one line per dt (MRS trajectory loader)"
                  if fmt == "mrs" else "t,x,y,z,vx,vy,vz,ax,ay,az with a header, one row per dt",
        "dt_s": float(dt),
        "samples": int(t.size),
        "duration_s": float(t[-1]),
        "frame": "the scenario's world frame (scenario.json): x, y horizontal, z up; t = 0 "
                 "the plan's start",
        "units": {"position": "m", "velocity": "m/s", "acceleration": "m/s^2", "heading": "rad", "time": "s"},
        "heading": f"atan2(vy, vx), held while the horizontal speed is below {HEADING_MIN_SPEED} m/s, "
                   f"unwrapped and turning at most {HEADING_RATE_MAX} rad/s; 0 until the drone first moves"
                   if fmt == "mrs" else None,
        "interpolation": "quintic Hermite of the Ts samples (position, velocity, acceleration at both ends)",
        "source": {k: row.get(k) for k in ("scenario", "method", "seed", "config_hash", "overrides", "status",
                                           "success", "robustness", "git_sha")}
        | {"run_dir": str(run.path), "row_sha256": row.get("row_sha256"), "Ts_s": float(run.t[1] - run.t[0])},
        "forced": bool(force and not row.get("success")),
    }
    ensure_dir(out.parent)
    tmp = out.parent / f".{out.name}.tmp-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        tmp.mkdir()
        for name, text in files.items():
            (tmp / name).write_text(text)
        atomic_write_json(tmp / MARKER, meta)
        old = out.parent / f".{out.name}.old-{os.getpid()}"
        if out.exists():
            os.rename(out, old)
        os.rename(tmp, out)
        shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def read_mrs(path: str | Path) -> np.ndarray:
    """(n, 4) rows x, y, z, heading of an MRS trajectory file, read by the loader's rules: every line exactly
    4 decimal numbers separated by single spaces, no header, no commas, no extra column (ValueError naming
    the first line that breaks them)."""
    lines = Path(path).read_text().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if not lines:
        raise ValueError(f"{path}: empty")
    for k, line in enumerate(lines, 1):
        if not _MRS_LINE.match(line):
            raise ValueError(f"{path}, line {k}: not 4 space-separated numbers: {line[:60]!r}")
    return np.array([line.split(" ") for line in lines], dtype=float)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m towerbench.export", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--format", required=True, choices=FORMATS)
    ap.add_argument("--dt", type=float, default=0.2, help="sample period in seconds (default 0.2)")
    ap.add_argument("--out", default=None, help="folder to write (default RUN_DIR/export/<format>-dt<dt>)")
    ap.add_argument("--force", action="store_true", help="export a run that is not a checked solution")
    ap.add_argument("--frame-id", default=DEFAULT_FRAME_ID,
                    help=f"the MRS frame every UAV's file is in (default {DEFAULT_FRAME_ID}; its origin must be the "
                         f"scenario's)")
    args = ap.parse_args(argv)
    try:
        out = export(args.run_dir, args.format, args.dt, args.out, args.force, args.frame_id)
    except (ExportError, OSError) as e:
        print(f"towerbench.export: error: {e}", file=sys.stderr)
        return 2
    meta = json.loads((out / MARKER).read_text())
    frame = f"frame {meta['frame_id']}" if meta.get("frame_id") else meta["frame"].split(":")[0]
    print(f"wrote {len(meta['files'])} files ({meta['samples']} samples each, dt {meta['dt_s']:g} s, "
          f"{frame}, metres) to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
