"""``python -m towerbench.report RUNS_DIR_OR_CSV --out report.html``: any sweep in a browser (``towerbench.report.page``)."""

import sys

from towerbench.report.page import main

if __name__ == "__main__":
    sys.exit(main())
