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
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from towerbench.harness.io import atomic_write_bytes  # noqa: E402
from towerbench.metrics.checks import fcl_clearance  # noqa: E402
from towerbench.harness.rundir import DamagedRunError, MissingRunError, load_run_and_flight  # noqa: E402
from towerbench.scenarios.draw import drone_colour, drone_legend  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402


class AnimateError(ValueError):
    pass


def check_rate(speed: float, fps: float) -> None:
    if not (speed > 0 and fps > 0):
        raise AnimateError(f"--speed and --fps must be > 0 (got {speed!r}, {fps!r})")


def frame_steps(t: np.ndarray, speed: float, fps: float) -> np.ndarray:
    """Sample indices of the frames: one every ``speed / fps`` simulated seconds, and the last sample."""
    check_rate(speed, fps)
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


class Movie:
    """The frames of an animation over a fixed camera: the scene is drawn once, and each frame puts only what
    moves (``animated``, set to sample ``k`` by ``update(k)``) over a copy of it, as matplotlib's blitting does
    on screen; ``fps`` frames a second, the rate the steps were spaced for.
    A frame costs a few line segments and a text instead of the whole 3-D axes with its ticks and labels;
    what moves is drawn over the scene rather than sorted into it by depth."""

    def __init__(self, fig, update, steps, animated, fps: float):
        self.fig, self.update, self.steps, self.animated, self.fps = fig, update, list(steps), list(animated), fps

    def __len__(self) -> int:
        return len(self.steps)

    def frames(self):
        """Each frame as an (height, width, 4) uint8 RGBA array, in order."""
        canvas = self.fig.canvas
        for a in self.animated:
            a.set_animated(True)  # left out of the full draw below
        canvas.draw()
        scene = canvas.copy_from_bbox(self.fig.bbox)
        for k in self.steps:
            canvas.restore_region(scene)
            self.update(k)
            for a in self.animated:
                self.fig.draw_artist(a)
            yield np.asarray(canvas.buffer_rgba()).copy()


def build(data, flight=None, *, speed: float = 4.0, fps: float = 10.0, dpi: int = 80, azim: float = -60):
    """The matplotlib Figure and the Movie of a run (its flight, when flown), ``fps`` frames a second."""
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
        c = drone_colour(d + 1, scn.n_drones)
        if flight is not None:
            ax.plot(*data.p[d].T, color=c, lw=0.8, ls=":", alpha=0.7)
        trails.append(ax.plot([], [], [], color=c, lw=2, label=f"drone {d + 1}")[0])
        dots.append(ax.plot([], [], [], "o", color=c, ms=7, mec="black")[0])
    drone_legend(ax, scn.n_drones)
    rob = data.row.get("robustness")
    fig.suptitle(f"{data.label}{' (flown; plan dotted)' if flight is not None else ''}\nexact robustness "
                 + (f"{rob:+.3f}" if isinstance(rob, (int, float)) else "n/a")
                 + f", {'a checked solution' if data.row.get('success') else 'not a solution'}", fontsize=9)
    label = fig.text(0.02, 0.02, "", fontsize=9, family="monospace", va="bottom")

    def update(k: int):
        for d in range(scn.n_drones):
            trails[d].set_data_3d(pos[d, :k + 1, 0], pos[d, :k + 1, 1], pos[d, :k + 1, 2])
            dots[d].set_data_3d(pos[d, k:k + 1, 0], pos[d, k:k + 1, 1], pos[d, k:k + 1, 2])
        lines = [f"t = {t[k]:5.1f} s"]
        lines.append("clearance now: " + "  ".join(f"d{d + 1} {clear[d, k]:5.2f} m" for d in range(scn.n_drones)))
        if scn.n_drones > 1:
            lines.append(f"separation now: {sep[k]:5.2f} m (>= {scn.params.delta_min:g})")
        label.set_text("\n".join(lines))

    return fig, Movie(fig, update, steps, trails + dots + [label], fps)


def check_out(out: Path) -> str:
    """The output's suffix (.gif or .mp4), or an AnimateError naming what is wrong with it."""
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise AnimateError(f"--out {out}: the file must end in .gif or .mp4")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise AnimateError(f"--out {out}: an MP4 needs ffmpeg, which is not installed (apt-get install ffmpeg); "
                           "a .gif needs nothing")
    return suffix


def write(movie: Movie, out: Path, progress: bool = True) -> None:
    """Render ``movie`` into ``out`` (.gif with Pillow, or .mp4 with ffmpeg) with a progress bar, atomically."""
    from tqdm import tqdm

    suffix = check_out(out)
    bar = tqdm(total=len(movie), desc=f"rendering {out.name}", unit="frame", disable=not progress, file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        part = Path(tmp) / f"render{suffix}"
        (_gif if suffix == ".gif" else _mp4)(movie, part, bar)
        bar.close()
        atomic_write_bytes(out, part.read_bytes())


def _gif(movie: Movie, path: Path, bar) -> None:
    from PIL import Image

    frames = []
    for rgba in movie.frames():
        frames.append(Image.fromarray(rgba[..., :3]))  # opaque: RGB quantizes to the GIF's palette better
        bar.update(1)
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=int(round(1000 / movie.fps)), loop=0)


def _mp4(movie: Movie, path: Path, bar) -> None:
    """ffmpeg reads the raw RGBA frames on its stdin; H.264 in yuv420p wants even sides, so odd ones are padded."""
    w, h = movie.fig.canvas.get_width_height()
    cmd = ["ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{w}x{h}",
           "-r", f"{movie.fps:g}", "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
           "-pix_fmt", "yuv420p", str(path)]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        for rgba in movie.frames():
            proc.stdin.write(rgba.tobytes())
            bar.update(1)
    except BrokenPipeError:
        pass  # ffmpeg stopped; its message follows
    finally:
        proc.stdin.close()
        err = proc.stderr.read().decode(errors="replace").strip()
        proc.wait()
    if proc.returncode != 0:
        raise AnimateError(f"--out {path.name}: ffmpeg failed (exit {proc.returncode}): {err[-500:]}")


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
    try:  # the options first: a bad one is refused before the run is read and drawn
        if args.out:
            check_out(Path(args.out))
        check_rate(args.speed, args.fps)
        if args.dpi <= 0:
            raise AnimateError(f"--dpi must be > 0 (got {args.dpi!r})")
        data, flight = load_run_and_flight(args.run_dir)
        out = Path(args.out) if args.out else data.path / "figures" / "fleet.gif"
        fig, movie = build(data, flight, speed=args.speed, fps=args.fps, dpi=args.dpi, azim=args.azim)
        write(movie, out, progress=not args.no_progress)
        plt.close(fig)
    except (MissingRunError, DamagedRunError, AnimateError, OSError) as e:
        print(f"animate: error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out} ({len(movie)} frames)")
    return 0


@figure("fleet_2d4t.gif", "needs `towerbench experiment=flight`", kind="animation")
def draw(rows: Rows):
    """The README's animation of the main result: power_tower_2d4t / stl, flown nominally."""
    flight = rows.flight("power_tower_2d4t", "stl", "flight=nominal")
    return None if flight is None else build(flight.run, flight, speed=6.0, fps=10.0, dpi=70)


if __name__ == "__main__":
    sys.exit(main())
