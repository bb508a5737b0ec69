"""``python -m heligym``: exactly the ``heligym`` console script (``heligym.cli.main``)."""

import sys

from heligym.cli import main

if __name__ == "__main__":
    sys.exit(main())
