"""Fuselage, tailplane and fin aerodynamics (Padfield 2007 sec. 3.2.3-3.2.5, Table 4B.1).

All functions are numba-compiled scalar code. Inputs are air-relative velocities in body axes
(m/s) at the c.g. or at the surface; outputs are forces (N) and moments (N m) in body axes.
"""

from __future__ import annotations

import math

from numba import njit

from . import parameters as ip


@njit(cache=True, error_model="numpy")
def _poly(prm, base: int, x: float) -> float:
    return prm[base] + x * (prm[base + 1] + x * (prm[base + 2] + x * prm[base + 3]))


@njit(cache=True, error_model="numpy")
def fuselage_loads(ua: float, va: float, wa: float, rho: float, prm):
    """Fuselage forces and moments about the c.g. (X, Y, Z, L, M, N).

    Table form (Padfield 2007 Table 4B.1, Bo105): X_f, Z_f, M_f are cubic polynomials in the
    incidence alpha_f = atan2(w, |u|), Y_f, N_f in the sideslip beta_f = atan2(v, sqrt(u^2+w^2)),
    given at the reference speed V_ref and scaled with dynamic pressure (V/V_ref)^2 (Padfield
    2007 eq. 3.111). The angles are clipped to the polynomials' range (+-20 deg in the source);
    the X force changes sign smoothly with u (rearward flight drags backwards).
    Flat-plate form (aircraft without tables; Prouty 1986 ch. 6): drag areas f_x, f_y, f_z give
    F_i = -1/2 rho f_i V_i |V_i| on each body axis, no moments.
    """
    v2 = ua * ua + va * va + wa * wa
    if prm[ip.FUS_HAS_TABLE] < 0.5:
        h = 0.5 * rho
        return (
            -h * prm[ip.FUS_FX] * ua * abs(ua),
            -h * prm[ip.FUS_FY] * va * abs(va),
            -h * prm[ip.FUS_FZ] * wa * abs(wa),
            0.0,
            0.0,
            0.0,
        )
    lim = prm[ip.FUS_ALPHA_MAX]
    alpha = math.atan2(wa, abs(ua))
    beta = math.atan2(va, math.sqrt(ua * ua + wa * wa))
    alpha = min(max(alpha, -lim), lim)
    beta = min(max(beta, -lim), lim)
    # table forces are for sea-level density at V_ref: scale by (rho V^2)/(rho0 V_ref^2)
    scale = rho * v2 / (1.225 * prm[ip.FUS_VREF] ** 2)
    sgn_u = ua * abs(ua) / (ua * ua + 1.0)  # smooth sign(u): 1 m/s transition
    x = scale * _poly(prm, ip.FUS_X0, alpha) * sgn_u
    z = scale * _poly(prm, ip.FUS_Z0, alpha)
    m = scale * _poly(prm, ip.FUS_M0, alpha)
    y = scale * _poly(prm, ip.FUS_Y0, beta)
    n = scale * _poly(prm, ip.FUS_N0, beta)
    return x, y, z, 0.0, m, n


@njit(cache=True, error_model="numpy")
def lift_coefficient(sin_alpha: float, a0: float, alpha_stall: float) -> float:
    """Lift coefficient with a smooth stall, from sin(alpha): a0 alpha_s s / sqrt(1 + s^2).

    With s = sin(alpha)/alpha_s: slope a0 at small incidence, saturating at a0 alpha_s beyond
    the stall angle, bounded and continuous at every incidence including reversed flow
    (Padfield 2007 sec. 3.2.4 uses a linear slope with a stall limit; the algebraic sigmoid
    rounds the corner so forces never jump).
    """
    s = sin_alpha / alpha_stall
    return a0 * alpha_stall * s / math.sqrt(1.0 + s * s)


@njit(cache=True, error_model="numpy")
def tailplane_loads(ua, va, wa, p, q, r, lambda0, mu, muz, rho, prm):
    """Horizontal tailplane force and moment about the c.g. (X, Y, Z, L, M, N).

    Incidence alpha_tp = i_tp + atan2(w_tp, u_tp) with the local velocity including q l_tp and
    the main-rotor downwash K_dw lambda0 Omega R when the tailplane is inside the skewed wake
    (Padfield 2007 eq. 3.113-3.115). The wake is a cylinder of radius R from the disc, skewed
    back by the wake angle chi, tan(chi) = mu / (lambda0 - mu_z); the immersion factor ramps
    smoothly from 1 to 0 across the wake edge over 0.2 R.
    """
    xt = prm[ip.HT_X]
    zt = prm[ip.HT_Z]
    ut = ua + q * zt
    wt = wa - q * xt
    rr = prm[ip.MR_R]
    depth = zt - prm[ip.MR_Z]  # distance below the hub (positive below)
    lam = max(lambda0 - muz, 1e-6)
    immersion = 0.0
    if depth > 0.0 and lambda0 > 0.0:
        xi = ((xt - prm[ip.MR_X]) + depth * mu / lam) / rr
        e = abs(xi)
        if e <= 1.0:
            immersion = 1.0
        elif e < 1.2:
            s = (e - 1.0) / 0.2
            immersion = 1.0 - s * s * (3.0 - 2.0 * s)
    wt = wt - immersion * prm[ip.HT_KDW] * lambda0 * prm[ip.MR_OMEGA] * rr
    v2 = ut * ut + wt * wt
    vv = math.sqrt(v2)
    if vv < 1e-9:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    # sin(i + atan2(w, u)) without the atan2
    sin_a = (prm[ip.HT_SIN_INC] * ut + prm[ip.HT_COS_INC] * wt) / vv
    cl = lift_coefficient(sin_a, prm[ip.HT_A], prm[ip.HT_ALPHA_STALL])
    z = -0.5 * rho * v2 * prm[ip.HT_S] * cl
    return 0.0, 0.0, z, 0.0, -xt * z, 0.0


@njit(cache=True, error_model="numpy")
def fin_loads(ua, va, wa, p, q, r, rho, prm):
    """Vertical fin side force and moments about the c.g. (X, Y, Z, L, M, N).

    Side force Y = 1/2 rho V^2 S C_L(i_fn - beta_fn), beta_fn = atan2(v_fn, u_fn), with the
    local velocity including the yaw and roll rates (Padfield 2007 eq. 3.117-3.119).
    """
    xf = prm[ip.VF_X]
    zf = prm[ip.VF_Z]
    uf = ua + q * zf
    vf = va + r * xf - p * zf
    v2 = uf * uf + vf * vf
    vv = math.sqrt(v2)
    if vv < 1e-9:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    # sin(i - beta) = sin(i) cos(beta) - cos(i) sin(beta)
    sin_a = (prm[ip.VF_SIN_INC] * uf - prm[ip.VF_COS_INC] * vf) / vv
    cl = lift_coefficient(sin_a, prm[ip.VF_A], prm[ip.VF_ALPHA_STALL])
    y = 0.5 * rho * v2 * prm[ip.VF_S] * cl
    # moment of a side force at (xf, 0, zf): L = -zf Y, N = xf Y
    return 0.0, y, 0.0, -zf * y, 0.0, xf * y
