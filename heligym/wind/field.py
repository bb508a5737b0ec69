"""Wind at run time: the ``WindField`` of N environment rows and its compiled kernels."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..physics import conventions as cv
from ..physics import parameters as ip
from .config import _SHAPE_CODE, MAX_GUSTS, V_FLOOR_MPS, Gust, WindConfig, WindError, _direction
from .turbulence import discretize, turbulence_filters, turbulence_parameters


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
def shear_factor(kind: int, exponent: float, z0: float, href: float, height: float) -> float:
    """The steady wind at ``height`` (m above ground) over its reference value: 1 without
    shear (kind 0); the power law (h / href)^exponent (kind 1) or the log law
    ln(h / z0) / ln(href / z0) (kind 2), with h floored just above the roughness length z0."""
    if kind == 0:
        return 1.0
    h = max(height, z0 * 1.01)
    if kind == 1:
        return (h / href) ** exponent
    return math.log(h / z0) / math.log(href / z0)


SHEAR_KINDS = {None: 0, "power": 1, "log": 2}


def steady_wind_at(config, height_m: float) -> np.ndarray:
    """The steady wind (NED, m/s) of a ``WindConfig`` at ``height_m`` above ground."""
    f = shear_factor(SHEAR_KINDS[config.shear], config.shear_exponent, config.roughness_m,
                     config.reference_height_m, float(height_m))
    return np.asarray(config.steady_ned_mps, dtype=float) * f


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
            # the six outputs C x of the row's filters, as scalars (no allocation per row)
            y0 = y1 = y2 = y3 = y4 = y5 = 0.0
            for b in range(tx.shape[1]):
                xb = tx[i, b]
                y0 += c[i, 0, b] * xb
                y1 += c[i, 1, b] * xb
                y2 += c[i, 2, b] * xb
                y3 += c[i, 3, b] * xb
                y4 += c[i, 4, b] * xb
                y5 += c[i, 5, b] * xb
            ch, sh = math.cos(heading[i]), math.sin(heading[i])
            un = ch * y0 - sh * y1
            ue = sh * y0 + ch * y1
            ud = y2
            p, q, r = y3, y4, y5
        for k in range(4):
            f = shear_factor(shear_kind, shear_a, shear_z0, shear_href, height[i] - part_z[k])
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
def _advance_rows(tx, ad, lq, noise, noise_i, new) -> bool:
    """One filter step of every row (``new``: (nx,) scratch); True if a row has used up its
    block of noise (it is drawn again before the next step)."""
    n, nx = tx.shape
    spent = False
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
        spent = spent or j + 1 >= noise.shape[1]
    return spent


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
            self._filter_new = np.empty(nx)
        # a row's noise block is used up (or not drawn yet): draw before the next filter step
        self._refill_due = True
        self._cache: dict = {}
        # the arguments of the wind kernel that never change, made once
        self._steady = np.asarray(self.config.steady_ned_mps, dtype=float)
        self._no_turb = (np.zeros((n, 1)), np.zeros((n, 6, 1)))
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
            self._refill_due = True

    def wind(self, height_agl_m: np.ndarray, out: np.ndarray, rows: slice | None = None) -> np.ndarray:
        """Fill ``out`` (N, N_WIND) with the wind at the current time of each row (only the
        rows ``rows``, a slice, when given: a reset computes its own row)."""
        cfg = self.config
        shear = SHEAR_KINDS[cfg.shear]
        has_turb = cfg.turbulence is not None
        tx = self.tx if has_turb else self._no_turb[0]
        c = self.c if has_turb else self._no_turb[1]
        h = np.asarray(height_agl_m, dtype=float)
        t, v_ref, heading, gusts, rows_out = self.t, self.v_ref, self.heading, self.gusts, out
        if rows is not None:  # the step passes every row: no slicing on its path
            t, v_ref, heading, gusts, tx, c, h, rows_out = (t[rows], v_ref[rows], heading[rows], gusts[rows], tx[rows],
                                                            c[rows], h[rows], out[rows])
        _wind_rows(t, v_ref, heading, gusts, tx, c, self.part_x, self.part_z, self._steady, shear, cfg.shear_exponent,
                   cfg.roughness_m, cfg.reference_height_m, cfg.penetration, h, has_turb, rows_out)
        return out

    def advance(self) -> None:
        """Advance time and the turbulence filters by one step of ``dt``."""
        self.t += self.dt
        if self.config.turbulence is None:
            return
        if self._refill_due:  # only after a reset or once a block of noise is used up
            for i in np.flatnonzero(self.noise_i >= NOISE_BLOCK):
                self.noise[i] = self._rngs[i].standard_normal((NOISE_BLOCK, self.nx))
                self.noise_i[i] = 0
        self._refill_due = _advance_rows(self.tx, self.ad, self.lq, self.noise, self.noise_i, self._filter_new)


def make_field(config: WindConfig, n: int, dt: float, params: np.ndarray) -> WindField:
    """A ``WindField`` for aircraft ``params`` (packed): part positions and rotor span."""
    part_x = np.array([0.0, params[ip.MR_X], params[ip.TR_X], 0.5 * (params[ip.HT_X] + params[ip.VF_X])])
    part_z = np.array([0.0, params[ip.MR_Z], params[ip.TR_Z], 0.5 * (params[ip.HT_Z] + params[ip.VF_Z])])
    return WindField(config, n, dt, 2.0 * params[ip.MR_R], part_x, part_z)
