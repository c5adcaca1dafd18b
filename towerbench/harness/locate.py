"""Where a run lives: ``python -m towerbench.locate scenario=power_tower_2d4t method=stl seed=0``.

Prints the run directory that ``towerbench`` with the same overrides writes (or has written)
and exits 0 when a completed, verified run is there, 1 when not (the path is printed either
way), 2 on bad input.
"""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    from hydra import compose, initialize_config_dir

    from towerbench.harness import limits
    from towerbench.harness.config import CONF_DIR, ConfigError, check_top, run_dir_of
    from towerbench.harness.rundir import DamagedRunError, MissingRunError, read_row

    limits.install()
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] in (["-h"], ["--help"]):
        print(__doc__.strip())
        return 0
    try:
        with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
            cfg = compose(config_name="config", overrides=argv)
        check_top(cfg)
        path = run_dir_of(cfg)
    except (ConfigError, ValueError) as e:
        print(f"locate: error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # Hydra's override and composition errors
        print(f"locate: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 2
    print(path)
    try:
        read_row(path)
    except (MissingRunError, DamagedRunError) as e:
        print(f"locate: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
