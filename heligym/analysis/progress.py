"""A plain text progress bar for long analysis runs (no dependencies, stderr by default)."""

from __future__ import annotations

import sys


class Progress:
    """A text progress bar on a stream (stderr), redrawn in place with ``\\r`` every 5 %."""

    def __init__(self, total: int, label: str, stream=None, width: int = 30, enabled: bool = True) -> None:
        self.total, self.label, self.width = max(int(total), 1), label, width
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self._last = -1

    def update(self, done: int) -> None:
        """Show ``done`` of ``total`` (redrawn only when the percentage crosses a 5 % step)."""
        if not self.enabled:
            return
        frac = min(max(done / self.total, 0.0), 1.0)
        pct = int(frac * 100)
        if pct // 5 == self._last // 5 and done < self.total:
            return  # redraw every 5 % (a captured stderr stays short)
        self._last = pct
        n = int(round(frac * self.width))
        self.stream.write(f"\r{self.label} [{'#' * n}{'.' * (self.width - n)}] {pct:3d}% ({done}/{self.total})")
        self.stream.flush()

    def close(self) -> None:
        """End the bar's line."""
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
