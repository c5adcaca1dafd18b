"""``python -m towerbench.locate``: where a run lives. Kept where users type it; the code is ``towerbench.harness.locate``."""

import sys

from towerbench.harness.locate import main

if __name__ == "__main__":
    sys.exit(main())
