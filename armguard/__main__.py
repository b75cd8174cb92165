"""`python -m armguard` is the `armguard` command."""

import sys

from armguard.cli import main

if __name__ == "__main__":
    sys.exit(main())
