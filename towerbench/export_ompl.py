"""``python -m towerbench.export_ompl``: sweeps in OMPL's benchmark log format. Kept where users type it; the code is ``towerbench.export.ompl``."""

import sys

from towerbench.export.ompl import main

if __name__ == "__main__":
    sys.exit(main())
