"""Gust-response experiment: a thin wrapper of ``heligym gust`` (same code, same options).

Usage::

    python scripts/gust_response.py AIRCRAFT [--speed-kt V] [--amplitude-mps A] [--length-m L] ...
    python scripts/gust_response.py bo105 --amplitude-mps 3 --length-m 40 --plot docs/img/gust_bo105_80kt.png
    python scripts/gust_response.py bo105 --monte-carlo 16 --intensity moderate --seconds 10

See ``heligym gust --help``, ``heligym.analysis.gust`` and ``heligym.analysis.monte_carlo``.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from heligym.cli import main as cli_main


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``heligym gust`` with ``argv`` (default: this script's arguments)."""
    return cli_main(["gust", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
