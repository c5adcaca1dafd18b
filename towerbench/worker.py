"""Child process of the harness: ``python -m towerbench.worker JOB.json OUT.pkl``.

Reads the resolved scenario and method configs and the seed, times ``plan()`` and writes
``(PlanResult, runtime_s)`` as a pickle. A native crash here kills only this process; the
harness turns it into a row with status ``crashed``.
"""

from __future__ import annotations

import json
import os
import pickle
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")


def main(argv: list[str]) -> int:
    from omegaconf import OmegaConf

    from towerbench.io import atomic_write_bytes
    from towerbench.run import _timed_plan, build_method_from_cfg, build_scenario_from_cfg

    job = json.loads(open(argv[0]).read())
    scn = build_scenario_from_cfg(OmegaConf.create(job["scenario"]))
    method = build_method_from_cfg(OmegaConf.create(job["method"]))
    atomic_write_bytes(argv[1], pickle.dumps(_timed_plan(scn, method, int(job["seed"]))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
