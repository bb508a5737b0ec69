"""Continuous turbulence: MIL-F-8785C intensities and scale lengths, Dryden and von Karman
spectra and shaping filters, and their exact discretization for the agent step."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..physics.units import FT_TO_M as FT
from ..physics.units import KT_TO_MPS as KT

if TYPE_CHECKING:
    from .config import Turbulence

W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
# MIL-F-8785C Fig. 7 / MIL-HDBK-1797 exceedance table (sigma in ft/s vs altitude in ft), as in
# tests/data/formulas_reference.json; columns keyed by probability of exceedance.
EXCEEDANCE_ALT_FT = np.array([500, 1750, 3750, 7500, 15000, 25000, 35000, 45000, 55000, 65000, 75000, 80000.0])
EXCEEDANCE_SIGMA_FTPS = {
    2e-1: [3.2, 2.2, 1.5, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    1e-1: [4.2, 3.6, 3.3, 1.6, 0, 0, 0, 0, 0, 0, 0, 0],
    1e-2: [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0, 0, 0, 0, 0],
    1e-3: [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0, 0, 0],
    1e-4: [11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1],
    1e-5: [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1],
    1e-6: [18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2],
}
# intensity names -> probability of exceedance, MIL-F-8785C sec. 3.7.2.2 (light 10^-2, moderate
# 10^-3, severe 10^-5; MATLAB's Aerospace Blockset uses the same). The column labels in the
# reference file (copied from heli-gym's code, marked "recalled") pair the names with
# 2e-1/1e-2/1e-4 instead; the specification is followed here.
INTENSITY_EXCEEDANCE = {"light": 1e-2, "moderate": 1e-3, "severe": 1e-5}

def turbulence_parameters(height_m: float, turb: Turbulence) -> tuple[np.ndarray, np.ndarray]:
    """(sigma_u, sigma_v, sigma_w) in m/s and (L_u, L_v, L_w) in m, MIL-F-8785C sec. 3.7.

    Low altitude (h <= 1000 ft, floor 10 ft): L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2,
    sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w/(0.177 + 0.000823 h)^0.4 (h in ft).
    Medium/high (h >= 2000 ft): L = 1750 ft (Dryden) or 2500 ft (von Karman) on all axes,
    sigma from the exceedance table. Linear interpolation in between.
    """
    h_ft = max(height_m / FT, 10.0)
    w20 = turb.w20_mps if turb.w20_mps is not None else W20_KT[turb.intensity or "moderate"] * KT
    exc = turb.exceedance if turb.exceedance is not None else INTENSITY_EXCEEDANCE[turb.intensity or "moderate"]

    def low(h):
        k = 0.177 + 0.000823 * h
        sw = 0.1 * w20
        su = sw / k**0.4
        lu = h / k**1.2
        return np.array([su, su, sw]), np.array([lu, lu, h]) * FT

    def high(h):
        s = float(np.interp(h, EXCEEDANCE_ALT_FT, EXCEEDANCE_SIGMA_FTPS[exc])) * FT
        lval = (1750.0 if turb.model == "dryden" else 2500.0) * FT
        return np.array([s, s, s]), np.array([lval, lval, lval])

    if h_ft <= 1000.0:
        sig, ls = low(h_ft)
    elif h_ft >= 2000.0:
        sig, ls = high(h_ft)
    else:
        f = (h_ft - 1000.0) / 1000.0
        s1, l1 = low(1000.0)
        s2, l2 = high(2000.0)
        sig, ls = (1 - f) * s1 + f * s2, (1 - f) * l1 + f * l2
    if turb.sigma_mps is not None:
        sig = np.full(3, turb.sigma_mps)
    return sig, ls


def dryden_psd(omega: np.ndarray, sigma: float, length: float, axis: str) -> np.ndarray:
    """One-sided spatial spectrum Phi(Omega) of MIL-F-8785C Dryden (rad/m -> m^3/s^2/rad)."""
    x = (length * omega) ** 2
    if axis == "u":
        return sigma**2 * 2 * length / math.pi / (1 + x)
    return sigma**2 * length / math.pi * (1 + 3 * x) / (1 + x) ** 2


def von_karman_psd(omega: np.ndarray, sigma: float, length: float, axis: str) -> np.ndarray:
    """One-sided spatial spectrum of MIL-F-8785C von Karman turbulence."""
    x = (1.339 * length * omega) ** 2
    if axis == "u":
        return sigma**2 * 2 * length / math.pi / (1 + x) ** (5 / 6)
    return sigma**2 * length / math.pi * (1 + 8 / 3 * x) / (1 + x) ** (11 / 6)


def _tf_ss(num: list[float], den: list[float]):
    from scipy.signal import tf2ss

    a, b, c, d = tf2ss(num, den)
    assert abs(float(d.ravel()[0])) < 1e-14
    return a, b[:, 0], c[0]


def turbulence_filters(model: str, sigma: np.ndarray, lengths: np.ndarray, v: float, span_m: float):
    """Continuous (A, B, C): x' = A x + B n (4 unit-intensity-pi white noises), y = C x.

    Outputs y = (u_g, v_g, w_g, p_g, q_g, r_g). Translational filters: Dryden
    H_u = s_u sqrt(2L/(pi V))/(1 + T s), H_v,w = s sqrt(L/(pi V))(1 + sqrt3 T s)/(1 + T s)^2,
    T = L/V (MIL-F-8785C); von Karman by the rational approximations
    H_u = s_u sqrt(2L/(pi V))(1 + 0.25 T s)/(1 + 1.357 T s + 0.1987 T^2 s^2),
    H_v,w = s sqrt(L/(pi V))(1 + 2.7478 T s + 0.3398 T^2 s^2)/(1 + 2.9958 T s + 1.9754 T^2 s^2
    + 0.1539 T^3 s^3). Rotational (MIL-F-8785C, both models), b = rotor diameter:
    H_p = s_w sqrt(0.8/V)(pi/(4b))^(1/6)/(L_w^(1/3)(1 + 4b s/(pi V))),
    q_g = (s/V)/(1 + 4b s/(pi V)) w_g, r_g = (-s/V)/(1 + 3b s/(pi V)) v_g.
    """
    su, sv, sw = sigma
    lu, lv, lw = lengths
    blocks = []
    for axis, s, length in (("u", su, lu), ("v", sv, lv), ("w", sw, lw)):
        t = length / v
        if model == "dryden":
            if axis == "u":
                num, den = [s * math.sqrt(2 * length / (math.pi * v))], [t, 1.0]
            else:
                g = s * math.sqrt(length / (math.pi * v))
                num, den = [g * math.sqrt(3) * t, g], [t * t, 2 * t, 1.0]
        else:
            if axis == "u":
                g = s * math.sqrt(2 * length / (math.pi * v))
                num, den = [g * 0.25 * t, g], [0.1987 * t * t, 1.357 * t, 1.0]
            else:
                g = s * math.sqrt(length / (math.pi * v))
                num, den = [g * 0.3398 * t * t, g * 2.7478 * t, g], [0.1539 * t**3, 1.9754 * t * t, 2.9958 * t, 1.0]
        blocks.append(_tf_ss(num, den))
    tp = 4 * span_m / (math.pi * v)
    gp = sw * math.sqrt(0.8 / v) * (math.pi / (4 * span_m)) ** (1 / 6) / lw ** (1 / 3)
    sizes = [b[0].shape[0] for b in blocks]
    n = sum(sizes) + 3  # + p filter, q lag, r lag
    a = np.zeros((n, n))
    bmat = np.zeros((n, 4))
    c = np.zeros((6, n))
    off = 0
    offs = []
    for k, (ak, bk, ck) in enumerate(blocks):
        m = ak.shape[0]
        a[off:off + m, off:off + m] = ak
        bmat[off:off + m, k] = bk
        c[k, off:off + m] = ck
        offs.append((off, m))
        off += m
    ip_, iq, ir = off, off + 1, off + 2
    a[ip_, ip_] = -1.0 / tp
    bmat[ip_, 3] = gp / tp
    c[3, ip_] = 1.0
    # q: z' = (w_g - z)/tq, q_g = (w_g - z)/(V tq); r: y' = (v_g - y)/tr, r_g = -(v_g - y)/(V tr)
    tq = 4 * span_m / (math.pi * v)
    tr = 3 * span_m / (math.pi * v)
    ow, mw = offs[2]
    ov, mv = offs[1]
    a[iq, ow:ow + mw] = c[2, ow:ow + mw] / tq
    a[iq, iq] = -1.0 / tq
    c[4, ow:ow + mw] = c[2, ow:ow + mw] / (v * tq)
    c[4, iq] = -1.0 / (v * tq)
    a[ir, ov:ov + mv] = c[1, ov:ov + mv] / tr
    a[ir, ir] = -1.0 / tr
    c[5, ov:ov + mv] = -c[1, ov:ov + mv] / (v * tr)
    c[5, ir] = 1.0 / (v * tr)
    return a, bmat, c


def discretize(a: np.ndarray, b: np.ndarray, dt: float):
    """Exact zero-order discretization of x' = A x + B n with white n of intensity pi:
    Ad = exp(A dt), Qd = int_0^dt exp(A s) pi B B^T exp(A^T s) ds (Van Loan 1978), and the
    stationary covariance P = Ad P Ad^T + Qd. Returns (Ad, chol(Qd), chol(P))."""
    from scipy.linalg import expm, solve_discrete_lyapunov

    n = a.shape[0]
    q = math.pi * b @ b.T
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = q
    m[n:, n:] = a.T
    e = expm(m * dt)
    ad = e[n:, n:].T
    qd = ad @ e[:n, n:]
    qd = 0.5 * (qd + qd.T)
    p = solve_discrete_lyapunov(ad, qd)
    p = 0.5 * (p + p.T)

    def chol(mat):
        w, v = np.linalg.eigh(mat)
        return v * np.sqrt(np.clip(w, 0.0, None))  # L with L L^T = mat (PSD-safe)

    return ad, chol(qd), chol(p)

