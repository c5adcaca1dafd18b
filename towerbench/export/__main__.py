"""``python -m towerbench.export RUN_DIR ...``: the MRS / csv export (``towerbench.export.mrs``)."""

import sys

from towerbench.export.mrs import main

if __name__ == "__main__":
    sys.exit(main())
