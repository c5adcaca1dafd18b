"""``python -m towerbench.check_runs``: check a collected runs.csv. Kept where users type it; the code is ``towerbench.report.check_runs``."""

import sys

from towerbench.report.check_runs import main

if __name__ == "__main__":
    sys.exit(main())
