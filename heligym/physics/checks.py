"""Input checks shared by every layer: errors name the field and the value."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def check_number(name: str, value: Any, *, positive: bool = False, nonneg: bool = False,
                 error: type[Exception] = ValueError, type_error: type[Exception] = TypeError) -> float:
    """``float(value)`` if it is a finite number (and positive / non-negative when asked);
    otherwise ``type_error`` (not a number) or ``error`` naming ``name`` and the value."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise type_error(f"{name}={value!r} must be a number")
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0) or (nonneg and v < 0):
        cond = " and positive" if positive else " and non-negative" if nonneg else ""
        raise error(f"{name}={value!r} must be finite{cond}")
    return v
