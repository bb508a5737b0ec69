"""``python -m heligym``: the command line of ``heligym.cli``."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
