"""Rebuild the figures of one saved run: ``python -m paper_figs.make_run_figs RUN_DIR [OUT_DIR]``.

Reads result.json, trajectory.csv and scenario.json, verified against the checksums in
result.json (a damaged run is an error, exit 2); never plans. Writes scene.png (Fig. 3)
and states.png (Figs. 10/11) into OUT_DIR (default RUN_DIR/figures); for a flown run (flown.csv,
flight.json) also flight.png (Fig. 6: flown paths, disturbances, replanned segments) and
tracking.png (Fig. 12: planned against flown positions).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt

from paper_figs import fig_disturbances, fig_scene, fig_states, fig_tracking
from towerbench.harness.rundir import DamagedRunError, MissingRunError, load_run_and_flight
from towerbench.harness.io import atomic_save_figure


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    try:
        data, flight = load_run_and_flight(argv[0])
    except (MissingRunError, DamagedRunError) as e:
        print(f"make_run_figs: error: {e}", file=sys.stderr)
        return 2
    if len(argv) > 2 or (len(argv) == 2 and argv[1].startswith("-")):
        print(f"make_run_figs: error: takes RUN_DIR [OUT_DIR] (got {' '.join(argv[1:])!r})", file=sys.stderr)
        return 2
    out = Path(argv[1]) if len(argv) > 1 else data.path / "figures"
    figs = [("scene", lambda: fig_scene.make(data)), ("states", lambda: fig_states.make(data))]
    if flight is not None:
        figs += [("flight", lambda: fig_disturbances.make(flight)),
                 ("tracking", lambda: fig_tracking.make({data.row["method"]: flight}))]
    for name, make in figs:
        fig = make()
        path = out / f"{name}.png"
        try:
            atomic_save_figure(path, fig, dpi=130)
        except OSError as e:
            print(f"make_run_figs: error: {e}", file=sys.stderr)
            return 2
        finally:
            plt.close(fig)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
