"""``python -m towerbench.collect``: gather run directories into runs.csv and summary tables. Kept where users type it; the code is ``towerbench.report.collect``."""

import sys

from towerbench.report.collect import main

if __name__ == "__main__":
    sys.exit(main())
