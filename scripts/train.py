"""Same as ``heligym train``: ``python scripts/train.py ppo heligym/Hover-v0 --timesteps 3000000
--seed 0 --out runs/ppo-hover`` (how the shipped ``ppo-hover`` policy was made)."""

import sys

from heligym.cli import main

if __name__ == "__main__":
    sys.exit(main(["train", *sys.argv[1:]]))
