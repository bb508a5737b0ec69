"""The stick mapping of every heligym env, written once.

Sticks (collective, longitudinal, lateral, pedal) in [-1, 1] map linearly onto the aircraft
file's control ranges (theta0, theta1s, theta1c, theta0T in rad):
``control = mid + stick * half`` with ``mid = (max + min) / 2`` and ``half = (max - min) / 2``,
so +1 is each control's maximum. The compiled step calls ``sticks_to_controls``; agents use
``ControlMapping`` (``env.unwrapped.controls``), which calls the same function.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit

from ..physics import conventions as cv

STICK_NAMES = ("collective", "longitudinal", "lateral", "pedal")
N_CTRL_ROW = 2 * cv.N_CONTROL  # per-row layout read by the kernel: mid (4 slots), half (4 slots)


@njit(cache=True, error_model="numpy")
def sticks_to_controls(ctrl_row, sticks, controls):
    """controls (4,) rad = mid + sticks * half, with ``ctrl_row`` = (mid (4), half (4))."""
    for k in range(cv.N_CONTROL):
        controls[k] = ctrl_row[k] + sticks[k] * ctrl_row[cv.N_CONTROL + k]


@dataclass(frozen=True)
class ControlMapping:
    """Sticks <-> controls for one aircraft. ``ranges``: (4, 2) [min, max] in rad."""

    ranges: np.ndarray

    @classmethod
    def from_aircraft(cls, aircraft) -> "ControlMapping":
        return cls(np.asarray(aircraft.control_ranges, dtype=float))

    @cached_property
    def mid(self) -> np.ndarray:
        """(4,) control at zero stick, rad (computed once, read-only: every reset asks for it)."""
        out = self.ranges.mean(axis=1)
        out.flags.writeable = False
        return out

    @cached_property
    def half(self) -> np.ndarray:
        """(4,) control change per unit stick, rad (computed once, read-only)."""
        out = 0.5 * (self.ranges[:, 1] - self.ranges[:, 0])
        out.flags.writeable = False
        return out

    @property
    def row(self) -> np.ndarray:
        """(8,) mid and half, the layout ``sticks_to_controls`` reads."""
        return np.concatenate([self.mid, self.half])

    def to_controls(self, sticks) -> np.ndarray:
        """Controls (..., 4) in rad for sticks (..., 4); not clipped."""
        s = np.asarray(sticks, dtype=float)
        flat = s.reshape(-1, cv.N_CONTROL)
        out = np.empty_like(flat)
        row = self.row
        for i in range(flat.shape[0]):
            sticks_to_controls(row, flat[i], out[i])
        return out.reshape(s.shape)

    def to_sticks(self, controls) -> np.ndarray:
        """Sticks (..., 4) for controls (..., 4) in rad (the inverse map); not clipped."""
        return (np.asarray(controls, dtype=float) - self.mid) / self.half


@njit(cache=True)
def clip_sticks(a, out) -> int:
    """``out`` = ``a`` clipped to [-1, 1] (flat arrays, float32 or float64); the index of the
    first non-finite element, or -1. ``out`` is written only when every element is finite
    (one compiled pass instead of four numpy calls on the step path)."""
    for i in range(a.size):
        if not math.isfinite(a[i]):
            return i
    for i in range(a.size):
        v = a[i]
        out[i] = -1.0 if v < -1.0 else (1.0 if v > 1.0 else v)
    return -1
