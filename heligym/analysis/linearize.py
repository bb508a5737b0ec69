"""Linearization about a trim: x_dot = A x + B u with Padfield's state and control order.

States ``[u w q theta v p phi r]``, controls ``[theta0 theta1s theta1c theta0T]`` (SI units,
rad), rotor states quasi-steady, as in Padfield (2007) Appendix 4B tables. Derivatives by
central differences of the nonlinear model's state derivative.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..physics import conventions as cv
from ..physics.aircraft import Aircraft, load_aircraft
from ..physics.dynamics import derivative
from .trim import TrimResult

LIN_STATE_NAMES = ("u", "w", "q", "theta", "v", "p", "phi", "r")
LIN_STATE_INDEX = (cv.U, cv.W, cv.Q, cv.THETA, cv.V, cv.P, cv.PHI, cv.R)
LIN_CONTROL_NAMES = cv.CONTROL_NAMES
# perturbation sizes: velocities (m/s), rates (rad/s), angles (rad), controls (rad)
_STEP = {cv.U: 1e-3, cv.W: 1e-3, cv.V: 1e-3, cv.P: 1e-4, cv.Q: 1e-4, cv.R: 1e-4,
         cv.THETA: 1e-4, cv.PHI: 1e-4}
_STEP_U = 1e-5
_LONG = (0, 1, 2, 3)


@dataclass(frozen=True)
class LinearModel:
    """x_dot = A x + B u (+ B_wind w) about ``trim`` (states ``state_names``, inputs
    ``control_names``; ``w`` a uniform wind perturbation, earth axes NED, m/s)."""

    A: np.ndarray
    B: np.ndarray
    trim: TrimResult
    B_wind: np.ndarray | None = None  # (8, 3): response to a uniform wind, NED m/s
    state_names: tuple[str, ...] = LIN_STATE_NAMES
    control_names: tuple[str, ...] = LIN_CONTROL_NAMES

    @property
    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    def modes(self) -> list[dict]:
        """Eigenvalues with mode names (Padfield 2007 sec. 4.3), sorted by real part.

        One entry per real root and per complex pair: name, eigenvalue (complex, the one with
        positive imaginary part for a pair), natural frequency (rad/s), damping ratio, period
        (s, oscillatory modes), time to half (stable) or double amplitude (s), stable.
        Names come from the eigenvector: the largest state component for real roots; for
        oscillations the longitudinal share (u, w, q, theta against v, p, phi, r). Of the slow
        (< 1 rad/s) pairs the most longitudinal one is the phugoid.
        """
        lam, vec = np.linalg.eig(self.A)
        mag = np.abs(vec)
        entries = []
        pairs = []
        for i in range(lam.size):
            ev = lam[i]
            if ev.imag < -1e-9:
                continue  # keep one of each complex pair
            part = mag[:, i] / max(mag[:, i].sum(), 1e-300)
            long_share = float(part[list(_LONG)].sum())
            if ev.imag > 1e-9:
                name = None
                if abs(ev.imag) >= 1.0:
                    name = "short period" if long_share >= 0.5 else "dutch roll"
                else:
                    pairs.append((long_share, len(entries)))
            else:
                dom = LIN_STATE_NAMES[int(np.argmax(mag[:, i]))]
                name = {
                    "p": "roll subsidence", "q": "pitch subsidence", "theta": "pitch subsidence",
                    "w": "heave subsidence", "r": "yaw subsidence", "phi": "spiral", "v": "spiral",
                    "u": "speed divergence" if ev.real > 0 else "speed subsidence",
                }[dom]
            entries.append([name, complex(ev)])
        lateral = "lateral oscillation" if self.trim.speed_kt < 30.0 else "dutch roll"
        for rank, (_, k) in enumerate(sorted(pairs, reverse=True)):
            entries[k][0] = "phugoid" if rank == 0 else lateral
        out: list[dict] = []
        for name, ev in sorted(entries, key=lambda e: e[1].real):
            wn = abs(ev)
            out.append({
                "name": name,
                "eigenvalue": ev,
                "frequency_rad_s": float(wn),
                "damping_ratio": float(-ev.real / wn) if wn > 0 else 1.0,
                "period_s": float(2 * math.pi / abs(ev.imag)) if abs(ev.imag) > 1e-9 else math.inf,
                "time_to_half_or_double_s": float(math.log(2) / abs(ev.real)) if ev.real != 0 else math.inf,
                "stable": bool(ev.real < 0),
            })
        return out

    def mode(self, name: str) -> dict:
        """The first mode called ``name`` (KeyError naming the available ones if none)."""
        for m in self.modes():
            if m["name"] == name:
                return m
        raise KeyError(f"no mode {name!r}; modes are {[m['name'] for m in self.modes()]}")


def _jacobians(trim_result: TrimResult, cols, rows, wind_cols: bool):
    """Central differences of the state derivative (rows ``rows``) with respect to the states
    ``cols``, the four controls, and (``wind_cols``) a uniform NED wind."""
    x0 = trim_result.state
    u0 = trim_result.control_vector
    wind, prm = trim_result.wind, trim_result.params
    dxp = np.empty(cv.N_STATE)
    dxm = np.empty(cv.N_STATE)
    aux = np.empty(cv.N_AUX)
    rows = list(rows)

    def diff(plus, minus, h):
        derivative(*plus, prm, dxp, aux)
        derivative(*minus, prm, dxm, aux)
        return (dxp[rows] - dxm[rows]) / (2 * h)

    a = np.empty((len(rows), len(cols)))
    for j, sj in enumerate(cols):
        h = _STEP.get(sj, 1e-3)
        xp, xm = x0.copy(), x0.copy()
        xp[sj] += h
        xm[sj] -= h
        a[:, j] = diff((xp, u0, wind), (xm, u0, wind), h)
    b = np.empty((len(rows), 4))
    for j in range(4):
        up, um = u0.copy(), u0.copy()
        up[j] += _STEP_U
        um[j] -= _STEP_U
        b[:, j] = diff((x0, up, wind), (x0, um, wind), _STEP_U)
    bw = None
    if wind_cols:
        bw = np.empty((len(rows), 3))
        h = _STEP[cv.U]
        for j in range(3):
            wp, wm = wind.copy(), wind.copy()
            for base in (cv.WIND_N, cv.WIND_HUB, cv.WIND_TAIL, cv.WIND_EMP):
                wp[base + j] += h
                wm[base + j] -= h
            bw[:, j] = diff((x0, u0, wp), (x0, u0, wm), h)
    return a, b, bw


def linearize(aircraft: "Aircraft | str", trim_result: TrimResult) -> LinearModel:
    """Central-difference Jacobians of the 8 rigid-body states about a trim (quasi-steady rotor)."""
    ac = load_aircraft(aircraft)
    if ac.name != trim_result.aircraft:
        raise ValueError(f"aircraft={ac.name!r} does not match the trim's aircraft {trim_result.aircraft!r}")
    a, b, bw = _jacobians(trim_result, LIN_STATE_INDEX, LIN_STATE_INDEX, wind_cols=True)
    return LinearModel(A=a, B=b, trim=trim_result, B_wind=bw)


def linearize_full(trim_result: TrimResult) -> tuple[np.ndarray, np.ndarray]:
    """Central-difference Jacobians (A (12, 12), B (12, 4)) of the full state derivative,
    state order ``conventions.STATE_NAMES`` (with NED position and heading), about a trim.

    For controllers that regulate position and heading as well as the rigid-body states.
    """
    a, b, _ = _jacobians(trim_result, range(cv.N_STATE), range(cv.N_STATE), wind_cols=False)
    return a, b
