"""``python -m towerbench.claims``: the README's result numbers, from runs.csv. Kept where users type it; the code is ``towerbench.report.claims``."""

import sys

from towerbench.report.claims import main

if __name__ == "__main__":
    sys.exit(main())
