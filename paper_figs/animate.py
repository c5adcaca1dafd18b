"""The fleet flying through the scene: ``python -m paper_figs.animate RUN_DIR [--out FILE.gif|FILE.mp4]``.

Options: ``--speed`` (simulated seconds per second of video, default 4), ``--fps`` (default 10),
``--dpi`` (default 80), ``--azim`` (default -60). Each frame shows the scene, every drone's path
so far and where it is, the time, and the margins at that time: each drone's FCL clearance to
the tower and obstacles and the smallest separation between drones, beside the mission's exact
robustness. For a flown run the drones are where they flew (the plan dotted).

Writes a GIF with Pillow, or an MP4 where ffmpeg is installed (an MP4 without ffmpeg is a
clear error). A progress bar with an ETA runs on stderr. It reads the run through
``towerbench.harness.rundir`` (checksums verified) and never plans; the file is written whole.
Default output: RUN_DIR/figures/fleet.gif.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402

from towerbench.harness.io import atomic_write_bytes  # noqa: E402
from towerbench.metrics.checks import fcl_clearance  # noqa: E402
from towerbench.harness.rundir import DamagedRunError, MissingRunError, load_run_and_flight  # noqa: E402
from towerbench.scenarios.draw import drone_colour  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402


class AnimateError(ValueError):
    pass


def frame_steps(t: np.ndarray, speed: float, fps: float) -> np.ndarray:
    """Sample indices of the frames: one every ``speed / fps`` simulated seconds, and the last sample."""
    if not (speed > 0 and fps > 0):
        raise AnimateError(f"--speed and --fps must be > 0 (got {speed!r}, {fps!r})")
    Ts = float(t[1] - t[0])
    every = max(1, int(round(speed / fps / Ts)))
    idx = np.arange(0, t.size, every)
    return idx if idx[-1] == t.size - 1 else np.append(idx, t.size - 1)


def margins(scn, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(n_drones, n_steps) clearance to the nearest obstacle and (n_steps,) smallest separation (NaN for one drone)."""
    clear = fcl_clearance(scn, p).min(axis=1) if scn.obstacles else np.full(p.shape[:2], np.inf)
    n = p.shape[0]
    sep = np.full(p.shape[1], np.nan)
    for i in range(n):
        for j in range(i + 1, n):
            sep = np.fmin(sep, np.linalg.norm(p[i] - p[j], axis=1))
    return clear, sep


def build(data, flight=None, *, speed: float = 4.0, fps: float = 10.0, dpi: int = 80, azim: float = -60):
    """The matplotlib Figure and FuncAnimation of a run (its flight, when flown)."""
    scn, t = data.scenario, data.t
    pos = flight.p if flight is not None else data.p
    clear, sep = margins(scn, pos)
    steps = frame_steps(t, speed, fps)
    fig = plt.figure(figsize=(7.5, 7.5), dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    scn.draw(ax, alpha=0.15)
    ax.view_init(elev=28, azim=azim)
    trails, dots = [], []
    for d in range(scn.n_drones):
        c = drone_colour(d + 1)
        if flight is not None:
            ax.plot(*data.p[d].T, color=c, lw=0.8, ls=":", alpha=0.7)
        trails.append(ax.plot([], [], [], color=c, lw=2, label=f"drone {d + 1}")[0])
        dots.append(ax.plot([], [], [], "o", color=c, ms=7, mec="black")[0])
    ax.legend(loc="upper left", fontsize=8)
    rob = data.row.get("robustness")
    fig.suptitle(f"{data.label}{' (flown; plan dotted)' if flight is not None else ''}\nexact robustness "
                 + (f"{rob:+.3f}" if isinstance(rob, (int, float)) else "n/a")
                 + f", {'a checked solution' if data.row.get('success') else 'not a solution'}", fontsize=9)
    label = fig.text(0.02, 0.02, "", fontsize=9, family="monospace", va="bottom")

    def draw(k: int):
        for d in range(scn.n_drones):
            trails[d].set_data_3d(pos[d, :k + 1, 0], pos[d, :k + 1, 1], pos[d, :k + 1, 2])
            dots[d].set_data_3d(pos[d, k:k + 1, 0], pos[d, k:k + 1, 1], pos[d, k:k + 1, 2])
        lines = [f"t = {t[k]:5.1f} s"]
        lines.append("clearance now: " + "  ".join(f"d{d + 1} {clear[d, k]:5.2f} m" for d in range(scn.n_drones)))
        if scn.n_drones > 1:
            lines.append(f"separation now: {sep[k]:5.2f} m (>= {scn.params.delta_min:g})")
        label.set_text("\n".join(lines))
        return trails + dots + [label]

    anim = animation.FuncAnimation(fig, draw, frames=list(steps), interval=1000 / fps, blit=False)
    return fig, anim, len(steps)


def write(anim, n_frames: int, out: Path, fps: float, dpi: int, progress: bool = True) -> None:
    """Render ``anim`` into ``out`` (.gif or .mp4) with a progress bar, atomically."""
    from tqdm import tqdm

    suffix = out.suffix.lower()
    if suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)
    elif suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise AnimateError(f"--out {out}: an MP4 needs ffmpeg, which is not installed (apt-get install ffmpeg); "
                               "a .gif needs nothing")
        writer = animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    else:
        raise AnimateError(f"--out {out}: the file must end in .gif or .mp4")
    bar = tqdm(total=n_frames, desc=f"rendering {out.name}", unit="frame", disable=not progress, file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        part = Path(tmp) / f"render{suffix}"
        anim.save(part, writer=writer, dpi=dpi, progress_callback=lambda i, n: bar.update(1))
        bar.close()
        atomic_write_bytes(out, part.read_bytes())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m paper_figs.animate", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None, help="a .gif or .mp4 file (default RUN_DIR/figures/fleet.gif)")
    ap.add_argument("--speed", type=float, default=4.0, help="simulated seconds per second of video (default 4)")
    ap.add_argument("--fps", type=float, default=10.0)
    ap.add_argument("--dpi", type=int, default=80)
    ap.add_argument("--azim", type=float, default=-60.0, help="camera azimuth in degrees")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    try:
        data, flight = load_run_and_flight(args.run_dir)
        out = Path(args.out) if args.out else data.path / "figures" / "fleet.gif"
        fig, anim, n = build(data, flight, speed=args.speed, fps=args.fps, dpi=args.dpi, azim=args.azim)
        write(anim, n, out, args.fps, args.dpi, progress=not args.no_progress)
        plt.close(fig)
    except (MissingRunError, DamagedRunError, AnimateError, OSError) as e:
        print(f"animate: error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out} ({n} frames)")
    return 0


@figure("fleet_2d4t.gif", "needs `towerbench experiment=flight`", kind="animation")
def draw(rows: Rows):
    """The README's animation of the main result: power_tower_2d4t / stl, flown nominally."""
    flight = rows.flight("power_tower_2d4t", "stl", "flight=nominal")
    return None if flight is None else build(flight.run, flight, speed=6.0, fps=10.0, dpi=70)


if __name__ == "__main__":
    sys.exit(main())
