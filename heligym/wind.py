"""Wind: steady wind with shear, discrete gusts, Dryden and von Karman turbulence.

One module, composable, seeded, off by default. The environments build a ``WindField`` from a
config (``parse_wind``) and ask it, once per agent step, for the wind input of the kernel
(``conventions.WIND_*``: air velocity at the c.g., rotor hub, tail rotor and empennage in earth
axes, plus rotational turbulence in body axes). The same code runs one row or N rows.

Conventions (state them, do not mix them): **MIL-F-8785C** (1980, sec. 3.7) forms throughout:
the scale lengths L_u, L_v, L_w enter the v and w spectra as L (MIL-HDBK-1797 writes 2L_v,
2L_w with L_v = L_u/2); one-sided spatial spectra Phi(Omega) with integral sigma^2.

* Steady wind: an earth-frame vector, or a speed and the direction it blows *from*
  (meteorological, deg from north); optional shear with height, power law
  W(h) = W_ref (h/h_ref)^alpha or logarithmic W(h) = W_ref ln(h/z0)/ln(h_ref/z0).
* Discrete gusts (any direction, several per episode): ``1-cosine`` as MIL-F-8785C sec.
  3.7.4, v = (V_m/2)(1 - cos(pi x/d_m)) for 0 <= x <= d_m and V_m beyond; ``full-cosine``,
  (V_m/2)(1 - cos(2 pi x/d_m)) returning to zero at d_m; ``step``; ``ramp`` (V_m x/d_m up to
  d_m). Lengths in metres are converted with the episode's reference airspeed.
* Continuous turbulence: Dryden (u, v, w and p, q, r) and von Karman (rational
  approximations of its filters, the same as MATLAB's Aerospace Blockset), low-altitude scale
  lengths and intensities from the wind at 20 ft, medium/high altitude from the exceedance
  table, linear interpolation between 1000 and 2000 ft. Filters are discretized exactly for the
  agent step (matrix exponential and Van Loan's noise covariance), driven by the env's seeded
  generator, and start from their stationary distribution; their states live in the field.
* Gust penetration (``penetration=True``, default on): the gust front reaches each part at its
  own time, t - x_part / V_ref; turbulence is applied uniformly with its rotational terms.
  V_ref is the episode's trim airspeed with a floor of ``V_FLOOR_MPS`` (a hover has no
  convection speed; the floor keeps the filters and delays finite).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit

from . import conventions as cv

FT = 0.3048
KT = 1852.0 / 3600.0
V_FLOOR_MPS = 5.0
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
TURBULENCE_MODELS = ("dryden", "von_karman")
GUST_SHAPES = ("1-cosine", "full-cosine", "step", "ramp")
DIRECTIONS = {
    "up": (0.0, 0.0, -1.0), "down": (0.0, 0.0, 1.0), "north": (1.0, 0.0, 0.0),
    "south": (-1.0, 0.0, 0.0), "east": (0.0, 1.0, 0.0), "west": (0.0, -1.0, 0.0),
}
_SHAPE_CODE = {s: i for i, s in enumerate(GUST_SHAPES)}
MAX_GUSTS = 8  # gusts per episode (fixed + random)


class WindError(ValueError):
    """A wind configuration is invalid; the message names the field and the value."""


# ----------------------------------------------------------------------------- configuration
@dataclass(frozen=True)
class Gust:
    shape: str
    amplitude_mps: float
    direction_ned: tuple[float, float, float]
    start_s: float
    duration_s: float | None = None
    length_m: float | None = None


@dataclass(frozen=True)
class Turbulence:
    model: str = "dryden"
    intensity: str | None = "moderate"
    w20_mps: float | None = None
    exceedance: float | None = None
    sigma_mps: float | None = None  # override: the same sigma on u, v, w


@dataclass(frozen=True)
class RandomGusts:
    count: tuple[int, int] = (1, 3)
    amplitude_mps: tuple[float, float] = (1.0, 4.0)
    length_m: tuple[float, float] = (15.0, 60.0)
    start_s: tuple[float, float] = (2.0, 25.0)
    directions: tuple[str, ...] = ("up", "down", "north", "south", "east", "west")
    shape: str = "1-cosine"


@dataclass(frozen=True)
class WindConfig:
    steady_ned_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    shear: str | None = None  # None, "power" or "log"
    shear_exponent: float = 1.0 / 7.0
    roughness_m: float = 0.03
    reference_height_m: float = 20.0 * FT
    gusts: tuple[Gust, ...] = ()
    turbulence: Turbulence | None = None
    random_gusts: RandomGusts | None = None
    penetration: bool = True

    @property
    def is_calm(self) -> bool:
        return (not any(self.steady_ned_mps) and not self.gusts and self.turbulence is None
                and self.random_gusts is None)


def _num(where: str, value: Any, positive: bool = False, nonneg: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise WindError(f"{where}={value!r} must be a number")
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0) or (nonneg and v < 0):
        cond = " and positive" if positive else " and non-negative" if nonneg else ""
        raise WindError(f"{where}={value!r} must be finite{cond}")
    return v


def _keys(where: str, d: Any, allowed: tuple[str, ...]) -> dict:
    if not isinstance(d, dict):
        raise WindError(f"{where}={d!r} must be a dict")
    for k in d:
        if k not in allowed:
            raise WindError(f"{where}: unknown key {k!r}; expected one of {allowed}")
    return d


def _direction(where: str, value: Any) -> tuple[float, float, float]:
    if isinstance(value, str):
        if value not in DIRECTIONS:
            raise WindError(f"{where}={value!r} is unknown; use one of {tuple(DIRECTIONS)} or a NED 3-vector")
        return DIRECTIONS[value]
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise WindError(f"{where}={value!r} must be a direction name or a NED 3-vector") from exc
    if v.shape != (3,) or not np.all(np.isfinite(v)) or np.linalg.norm(v) == 0:
        raise WindError(f"{where}={value!r} must be a non-zero finite NED 3-vector")
    v = v / np.linalg.norm(v)
    return (float(v[0]), float(v[1]), float(v[2]))


def _range(where: str, value: Any, positive: bool = False) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise WindError(f"{where}={value!r} must be (low, high)")
    lo, hi = _num(f"{where}[0]", value[0], positive=positive), _num(f"{where}[1]", value[1], positive=positive)
    if lo > hi:
        raise WindError(f"{where}={value!r} needs low <= high")
    return lo, hi


def parse_gust(where: str, g: Any) -> Gust:
    g = _keys(where, g, ("shape", "amplitude_mps", "direction", "start_s", "duration_s", "length_m"))
    shape = g.get("shape", "1-cosine")
    if shape not in GUST_SHAPES:
        raise WindError(f"{where}.shape={shape!r} is unknown; expected one of {GUST_SHAPES}")
    amp = _num(f"{where}.amplitude_mps", g.get("amplitude_mps", 0.0))
    start = _num(f"{where}.start_s", g.get("start_s", 0.0), nonneg=True)
    dur = g.get("duration_s")
    length = g.get("length_m")
    if dur is not None and length is not None:
        raise WindError(f"{where}: give exactly one of duration_s or length_m, not both")
    if dur is not None:
        dur = _num(f"{where}.duration_s", dur, positive=True)
    if length is not None:
        length = _num(f"{where}.length_m", length, positive=True)
    if shape != "step" and dur is None and length is None:
        raise WindError(f"{where}: give exactly one of duration_s or length_m for a {shape!r} gust")
    return Gust(shape, amp, _direction(f"{where}.direction", g.get("direction", "up")), start, dur, length)


def parse_wind(config: "WindConfig | dict | None") -> WindConfig | None:
    """Validate a wind config dict (or pass a ``WindConfig`` through). ``None``: calm air.

    Keys: ``steady`` {``ned_mps``: [n, e, d] | ``speed_mps`` + ``from_deg``; ``shear``: None |
    "power" | "log"; ``exponent``; ``roughness_m``; ``reference_height_m``}; ``gusts``: list of
    {``shape``, ``amplitude_mps``, ``direction`` (name or NED vector), ``start_s``,
    ``duration_s`` | ``length_m``}; ``turbulence`` {``model``: "dryden" | "von_karman";
    ``intensity``: "light" | "moderate" | "severe"; or ``w20_mps``, ``exceedance``,
    ``sigma_mps``}; ``random_gusts`` {``count``, ``amplitude_mps``, ``length_m``, ``start_s``
    ranges, ``directions``, ``shape``}; ``penetration``: bool.
    """
    if config is None or isinstance(config, WindConfig):
        return config
    c = _keys("wind", config, ("steady", "gusts", "turbulence", "random_gusts", "penetration"))
    kw: dict[str, Any] = {}
    if "steady" in c and c["steady"] is not None:
        s = _keys("wind.steady", c["steady"], ("ned_mps", "speed_mps", "from_deg", "shear", "exponent",
                                               "roughness_m", "reference_height_m"))
        if "ned_mps" in s:
            if "speed_mps" in s or "from_deg" in s:
                raise WindError("wind.steady: give ned_mps or speed_mps/from_deg, not both")
            try:
                v = np.asarray(s["ned_mps"], dtype=float)
            except (TypeError, ValueError):
                v = np.full(1, np.nan)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise WindError(f"wind.steady.ned_mps={s['ned_mps']!r} must be 3 finite numbers (m/s)")
            kw["steady_ned_mps"] = tuple(float(x) for x in v)
        else:
            spd = _num("wind.steady.speed_mps", s.get("speed_mps", 0.0), nonneg=True)
            frm = math.radians(_num("wind.steady.from_deg", s.get("from_deg", 0.0)))
            # blowing FROM `from_deg`: the air moves towards from_deg + 180
            kw["steady_ned_mps"] = (-spd * math.cos(frm), -spd * math.sin(frm), 0.0)
        shear = s.get("shear")
        if shear not in (None, "power", "log"):
            raise WindError(f"wind.steady.shear={shear!r} is unknown; expected None, 'power' or 'log'")
        kw["shear"] = shear
        if "exponent" in s:
            kw["shear_exponent"] = _num("wind.steady.exponent", s["exponent"], positive=True)
        if "roughness_m" in s:
            kw["roughness_m"] = _num("wind.steady.roughness_m", s["roughness_m"], positive=True)
        if "reference_height_m" in s:
            kw["reference_height_m"] = _num("wind.steady.reference_height_m", s["reference_height_m"], positive=True)
    gusts = c.get("gusts") or []
    if not isinstance(gusts, (list, tuple)):
        raise WindError(f"wind.gusts={gusts!r} must be a list of gust dicts")
    kw["gusts"] = tuple(parse_gust(f"wind.gusts[{i}]", g) for i, g in enumerate(gusts))
    if c.get("turbulence") is not None:
        t = _keys("wind.turbulence", c["turbulence"], ("model", "intensity", "w20_mps", "exceedance", "sigma_mps"))
        model = t.get("model", "dryden")
        if model not in TURBULENCE_MODELS:
            raise WindError(f"wind.turbulence.model={model!r} is unknown; expected one of {TURBULENCE_MODELS}")
        intensity = t.get("intensity", None if ("w20_mps" in t or "sigma_mps" in t) else "moderate")
        if intensity is not None and (not isinstance(intensity, str) or intensity not in W20_KT):
            raise WindError(f"wind.turbulence.intensity={intensity!r} is unknown; expected one of {tuple(W20_KT)}")
        w20 = None if t.get("w20_mps") is None else _num("wind.turbulence.w20_mps", t["w20_mps"], nonneg=True)
        sig = None if t.get("sigma_mps") is None else _num("wind.turbulence.sigma_mps", t["sigma_mps"], nonneg=True)
        exc = t.get("exceedance")
        if exc is not None and (isinstance(exc, (list, dict)) or exc not in EXCEEDANCE_SIGMA_FTPS):
            raise WindError(f"wind.turbulence.exceedance={exc!r}; expected one of {tuple(EXCEEDANCE_SIGMA_FTPS)}")
        kw["turbulence"] = Turbulence(model, intensity, w20, exc, sig)
    if c.get("random_gusts") is not None:
        r = _keys("wind.random_gusts", c["random_gusts"], ("count", "amplitude_mps", "length_m", "start_s",
                                                          "directions", "shape"))
        d = RandomGusts()
        cnt = r.get("count", d.count)
        if not isinstance(cnt, (list, tuple)) or len(cnt) != 2 or not all(isinstance(k, int) for k in cnt) \
                or not 0 <= cnt[0] <= cnt[1]:
            raise WindError(f"wind.random_gusts.count={cnt!r} must be (low, high) integers, 0 <= low <= high")
        dirs = tuple(r.get("directions", d.directions))
        for k, name in enumerate(dirs):
            _direction(f"wind.random_gusts.directions[{k}]", name)
        shape = r.get("shape", d.shape)
        if shape not in GUST_SHAPES:
            raise WindError(f"wind.random_gusts.shape={shape!r} is unknown; expected one of {GUST_SHAPES}")
        kw["random_gusts"] = RandomGusts(
            (int(cnt[0]), int(cnt[1])),
            _range("wind.random_gusts.amplitude_mps", r.get("amplitude_mps", d.amplitude_mps)),
            _range("wind.random_gusts.length_m", r.get("length_m", d.length_m), positive=True),
            _range("wind.random_gusts.start_s", r.get("start_s", d.start_s)), dirs, shape)
        if kw["random_gusts"].start_s[0] < 0:
            raise WindError(f"wind.random_gusts.start_s={r.get('start_s')!r} must be >= 0")
    n_max = len(kw["gusts"]) + (kw["random_gusts"].count[1] if "random_gusts" in kw else 0)
    if n_max > MAX_GUSTS:
        raise WindError(f"wind: up to {n_max} gusts in one episode (gusts + random_gusts.count), at most {MAX_GUSTS}")
    if "penetration" in c:
        if not isinstance(c["penetration"], bool):
            raise WindError(f"wind.penetration={c['penetration']!r} must be a bool")
        kw["penetration"] = c["penetration"]
    return WindConfig(**kw)


# ----------------------------------------------------------------------------- turbulence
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


# ----------------------------------------------------------------------------- gusts
@njit(cache=True, error_model="numpy")
def gust_value(code: float, tau: float, dur: float) -> float:
    """Normalized gust in [0, 1] at time ``tau`` after the front (same closed forms)."""
    if code < 0 or tau < 0.0:
        return 0.0
    if code == 2:  # step
        return 1.0
    x = tau / dur if dur > 0 else 1.0e300
    if code == 0:  # 1-cosine, MIL-F-8785C: rise over d_m, then hold V_m
        return 0.5 * (1.0 - math.cos(math.pi * x)) if x <= 1.0 else 1.0
    if code == 1:  # full-cosine
        return 0.5 * (1.0 - math.cos(2.0 * math.pi * x)) if x <= 1.0 else 0.0
    return min(x, 1.0)  # ramp


@njit(cache=True, error_model="numpy")
def _wind_rows(t, v_ref, heading, gusts, tx, c, part_x, part_z, steady, shear_kind, shear_a, shear_z0,
               shear_href, penetration, height, has_turb, out):
    n = t.shape[0]
    bases = (cv.WIND_N, cv.WIND_HUB, cv.WIND_TAIL, cv.WIND_EMP)
    for i in range(n):
        un = 0.0
        ue = 0.0
        ud = 0.0
        p = 0.0
        q = 0.0
        r = 0.0
        if has_turb:
            y = np.zeros(6)
            for a in range(6):
                acc = 0.0
                for b in range(tx.shape[1]):
                    acc += c[i, a, b] * tx[i, b]
                y[a] = acc
            ch, sh = math.cos(heading[i]), math.sin(heading[i])
            un = ch * y[0] - sh * y[1]
            ue = sh * y[0] + ch * y[1]
            ud = y[2]
            p, q, r = y[3], y[4], y[5]
        for k in range(4):
            f = 1.0
            if shear_kind > 0:
                h = max(height[i] - part_z[k], shear_z0 * 1.01)
                if shear_kind == 1:
                    f = (h / shear_href) ** shear_a
                else:
                    f = math.log(h / shear_z0) / math.log(shear_href / shear_z0)
            wn = steady[0] * f + un
            we = steady[1] * f + ue
            wd = steady[2] * f + ud
            delay = -part_x[k] / v_ref[i] if penetration else 0.0
            for g in range(gusts.shape[1]):
                code = gusts[i, g, 0]
                if code < 0:
                    continue
                v = gusts[i, g, 1] * gust_value(code, t[i] - delay - gusts[i, g, 5], gusts[i, g, 6])
                wn += v * gusts[i, g, 2]
                we += v * gusts[i, g, 3]
                wd += v * gusts[i, g, 4]
            base = bases[k]
            out[i, base] = wn
            out[i, base + 1] = we
            out[i, base + 2] = wd
        out[i, cv.WIND_P] = p
        out[i, cv.WIND_Q] = q
        out[i, cv.WIND_R] = r


@njit(cache=True, error_model="numpy")
def _advance_rows(tx, ad, lq, noise, noise_i):
    n, nx = tx.shape
    new = np.empty(nx)
    for i in range(n):
        j = noise_i[i]
        for a in range(nx):
            acc = 0.0
            for b in range(nx):
                acc += ad[i, a, b] * tx[i, b] + lq[i, a, b] * noise[i, j, b]
            new[a] = acc
        for a in range(nx):
            tx[i, a] = new[a]
        noise_i[i] = j + 1


# ----------------------------------------------------------------------------- runtime field
NOISE_BLOCK = 256


@dataclass
class WindField:
    """Wind for N environment rows; ``reset_row`` per episode, ``wind`` and ``advance`` per step.

    Everything random comes from the generator passed to ``reset_row`` (the env's
    ``np_random``), in a fixed order, so a row replays bit for bit.
    """

    config: WindConfig
    n: int
    dt: float
    span_m: float
    part_x: np.ndarray  # (4,) body x of c.g. (0), hub, tail rotor, empennage, m
    part_z: np.ndarray  # (4,) body z of the same parts, m
    t: np.ndarray = field(init=False)
    v_ref: np.ndarray = field(init=False)
    heading: np.ndarray = field(init=False)
    gusts: np.ndarray = field(init=False)  # (N, MAX_GUSTS, 7): code, amp, dn, de, dd, start, dur
    nx: int = field(init=False)

    def __post_init__(self) -> None:
        n = self.n
        self.t = np.zeros(n)
        self.v_ref = np.full(n, V_FLOOR_MPS)
        self.heading = np.zeros(n)
        self.gusts = np.zeros((n, MAX_GUSTS, 7))
        self.gusts[:, :, 0] = -1
        turb = self.config.turbulence
        self.nx = 0
        if turb is not None:
            nx = 3 + (5 if turb.model == "dryden" else 8)  # u, v, w filter orders + p, q, r
            self.nx = nx
            self.tx = np.zeros((n, nx))
            self.ad = np.zeros((n, nx, nx))
            self.lq = np.zeros((n, nx, nx))
            self.c = np.zeros((n, 6, nx))
            self.noise = np.zeros((n, NOISE_BLOCK, nx))
            self.noise_i = np.full(n, NOISE_BLOCK, dtype=np.int64)
            self._rngs: list = [None] * n
        self._cache: dict = {}
        self.sigma = np.zeros((n, 3))
        self.lengths = np.zeros((n, 3))

    def reset_row(self, i: int, rng: np.random.Generator, v_ref_mps: float, height_m: float, heading: float) -> None:
        cfg = self.config
        v = max(float(v_ref_mps), V_FLOOR_MPS)
        self.t[i] = 0.0
        self.v_ref[i] = v
        self.heading[i] = heading
        gl = list(cfg.gusts)
        rg = cfg.random_gusts
        if rg is not None:
            k = int(rng.integers(rg.count[0], rg.count[1] + 1))
            for _ in range(k):
                amp = float(rng.uniform(*rg.amplitude_mps))
                length = float(rng.uniform(*rg.length_m))
                start = float(rng.uniform(*rg.start_s))
                name = rg.directions[int(rng.integers(len(rg.directions)))]
                gl.append(Gust(rg.shape, amp, _direction("direction", name), start, None, length))
        if len(gl) > MAX_GUSTS:
            raise WindError(f"wind.gusts: {len(gl)} gusts in one episode, at most {MAX_GUSTS}")
        self.gusts[i] = 0.0
        self.gusts[i, :, 0] = -1
        for k, g in enumerate(gl):
            dur = g.duration_s if g.duration_s is not None else (g.length_m / v if g.length_m is not None else 0.0)
            self.gusts[i, k] = (_SHAPE_CODE[g.shape], g.amplitude_mps, *g.direction_ned, g.start_s, dur)
        turb = cfg.turbulence
        if turb is not None:
            key = (round(v, 9), round(height_m, 9))
            if key not in self._cache:
                sig, ls = turbulence_parameters(height_m, turb)
                a, b, c = turbulence_filters(turb.model, sig, ls, v, self.span_m)
                ad, lq, lp = discretize(a, b, self.dt)
                self._cache[key] = (ad, lq, lp, c, sig, ls)
            ad, lq, lp, c, sig, ls = self._cache[key]
            self.ad[i], self.lq[i], self.c[i] = ad, lq, c
            self.sigma[i], self.lengths[i] = sig, ls
            self._rngs[i] = rng
            self.tx[i] = lp @ rng.standard_normal(self.nx)  # stationary start
            self.noise_i[i] = NOISE_BLOCK

    def _steady(self, height_m: np.ndarray) -> np.ndarray:
        """Steady wind (N, 3) at heights (N,) with the configured shear."""
        cfg = self.config
        w = np.asarray(cfg.steady_ned_mps, dtype=float)
        if cfg.shear is None:
            return np.broadcast_to(w, (height_m.size, 3))
        h = np.maximum(height_m, cfg.roughness_m * 1.01)
        if cfg.shear == "power":
            f = (h / cfg.reference_height_m) ** cfg.shear_exponent
        else:
            f = np.log(h / cfg.roughness_m) / math.log(cfg.reference_height_m / cfg.roughness_m)
        return w[None, :] * f[:, None]

    def wind(self, height_agl_m: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Fill ``out`` (N, N_WIND) with the wind at the current time of each row."""
        cfg = self.config
        shear = {None: 0, "power": 1, "log": 2}[cfg.shear]
        has_turb = cfg.turbulence is not None
        tx = self.tx if has_turb else np.zeros((self.n, 1))
        c = self.c if has_turb else np.zeros((self.n, 6, 1))
        _wind_rows(self.t, self.v_ref, self.heading, self.gusts, tx, c, self.part_x, self.part_z,
                   np.asarray(cfg.steady_ned_mps, dtype=float), shear, cfg.shear_exponent, cfg.roughness_m,
                   cfg.reference_height_m, cfg.penetration, np.asarray(height_agl_m, dtype=float), has_turb, out)
        return out

    def advance(self) -> None:
        """Advance time and the turbulence filters by one step of ``dt``."""
        self.t += self.dt
        if self.config.turbulence is None:
            return
        for i in np.flatnonzero(self.noise_i >= NOISE_BLOCK):
            self.noise[i] = self._rngs[i].standard_normal((NOISE_BLOCK, self.nx))
            self.noise_i[i] = 0
        _advance_rows(self.tx, self.ad, self.lq, self.noise, self.noise_i)


def make_field(config: WindConfig, n: int, dt: float, params: np.ndarray) -> WindField:
    """A ``WindField`` for aircraft ``params`` (packed): part positions and rotor span."""
    from . import params as ip

    part_x = np.array([0.0, params[ip.MR_X], params[ip.TR_X], 0.5 * (params[ip.HT_X] + params[ip.VF_X])])
    part_z = np.array([0.0, params[ip.MR_Z], params[ip.TR_Z], 0.5 * (params[ip.HT_Z] + params[ip.VF_Z])])
    return WindField(config, n, dt, 2.0 * params[ip.MR_R], part_x, part_z)
