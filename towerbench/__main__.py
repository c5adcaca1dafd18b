"""Hydra app: ``towerbench scenario=power_tower_2d4t method=stl seed=0`` (or ``python -m towerbench``).

Exit codes: 0 the plan passed every check; 3 the run completed and wrote its row but the plan
is not a checked solution; 2 bad input (nothing written).
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")  # MUMPS' threads only add system time on this size

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from towerbench.run import ConfigError, run, summary
from towerbench.scenarios import ScenarioError

CONF_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")


@hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="config")
def app(cfg: DictConfig) -> None:
    run_dir = HydraConfig.get().runtime.output_dir
    try:
        row = run(cfg, run_dir)
    except (ScenarioError, ConfigError, ValueError) as e:
        print(f"towerbench: error: {e}", file=sys.stderr)
        sys.exit(2)
    print(summary(row, run_dir))
    if not row.get("success"):
        sys.exit(3)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
