"""``python scripts/evaluate.py pid heligym/Hover-v0 --episodes 10`` (same as ``heligym eval``)."""

import sys

from heligym.cli import main

if __name__ == "__main__":
    sys.exit(main(["eval", *sys.argv[1:]]))
