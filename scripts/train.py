"""Same as ``heligym train``: ``python scripts/train.py ppo heligym/Hover-v0 --timesteps 6000000
--out runs/ppo-hover``."""

import sys

from agents.cli import main

if __name__ == "__main__":
    sys.exit(main(["train", *sys.argv[1:]]))
