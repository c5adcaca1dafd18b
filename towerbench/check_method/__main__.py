import sys

from towerbench.harness.conformance import main

if __name__ == "__main__":
    sys.exit(main())
