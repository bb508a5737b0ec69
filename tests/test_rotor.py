"""Rotor model against closed forms (tests/data/formulas_reference.json: Padfield 2007 ch. 3,
Venkatesan 2015 ch. 2-4, Leishman 2006, Cheeseman & Bennett 1955).

Also one independent numerical check: the generated closed-form integrals against a direct
quadrature of the blade-element loads over span and azimuth.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from heligym.physics import parameters as ip
from heligym.physics._rotor_bet import flap_system, hub_coefficients, thrust_coefficient
from heligym.physics.aircraft import pack_params
from heligym.physics.atmosphere import RHO0
from heligym.physics.rotor import (
    _solve3,
    axial_inflow_ratio,
    main_rotor_loads,
    solve_inflow,
)


def ideal(prm: np.ndarray) -> np.ndarray:
    """Parameter copy with an ideal rotor: no profile drag, kappa = 1, no ground."""
    p = prm.copy()
    p[ip.MR_DELTA0] = 0.0
    p[ip.MR_DELTA2] = 0.0
    p[ip.MR_KTIP] = 1.0
    p[ip.GROUND_EFFECT] = 0.0
    return p


@pytest.fixture(scope="module")
def prm(bo105):
    return pack_params(bo105, ground_effect=False)


def hover(prm, theta0, rho=RHO0):
    return main_rotor_loads(0.0, 0.0, 0.0, 0.0, 0.0, theta0, 0.0, 0.0, rho, 100.0, prm)


def test_momentum_theory_hover_induced_velocity(prm):
    # v = sqrt(T / (2 rho A)), Venkatesan 2015 sec. 2.2
    out = hover(prm, 0.24)
    thrust, lam0 = out[6], out[9]
    area = math.pi * prm[ip.MR_R] ** 2
    v = lam0 * prm[ip.MR_OMEGA] * prm[ip.MR_R]
    assert v == pytest.approx(math.sqrt(thrust / (2 * RHO0 * area)), rel=1e-10)


@pytest.mark.parametrize("theta0", [0.12, 0.2, 0.28])
def test_hover_inflow_closed_form(prm, theta0):
    # lambda = (sigma a / 16)(sqrt(1 + 64 theta75 / (3 sigma a)) - 1), formulas_reference.json
    sa = prm[ip.MR_SIGMA] * prm[ip.MR_A0]
    th75 = theta0 + 0.75 * prm[ip.MR_TWIST]
    expected = sa / 16 * (math.sqrt(1 + 64 * th75 / (3 * sa)) - 1)
    assert hover(prm, theta0)[9] == pytest.approx(expected, rel=1e-10)


def test_ideal_hover_power_coefficient(prm):
    # C_P = C_T^1.5 / sqrt(2) for an ideal rotor (no profile drag)
    p = ideal(prm)
    out = hover(p, 0.24)
    ct, power = out[14], out[7]
    vt = p[ip.MR_OMEGA] * p[ip.MR_R]
    cp = power / (RHO0 * math.pi * p[ip.MR_R] ** 2 * vt**3)
    assert cp == pytest.approx(ct**1.5 / math.sqrt(2), rel=1e-9)


def test_figure_of_merit_with_profile_drag(prm):
    # C_P = C_T^1.5/sqrt(2) + sigma delta0 / 8 in hover (delta2 = 0), FM = ideal / actual
    p = ideal(prm)
    p[ip.MR_DELTA0] = 0.0074
    out = hover(p, 0.24)
    ct, power = out[14], out[7]
    vt = p[ip.MR_OMEGA] * p[ip.MR_R]
    cp = power / (RHO0 * math.pi * p[ip.MR_R] ** 2 * vt**3)
    cp_expected = ct**1.5 / math.sqrt(2) + p[ip.MR_SIGMA] * 0.0074 / 8
    assert cp == pytest.approx(cp_expected, rel=1e-9)
    fm = ct**1.5 / math.sqrt(2) / cp
    assert 0.6 < fm < 0.85  # Venkatesan 2015 ch. 2: good rotors 0.75-0.8


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.25, 0.35])
def test_bet_thrust_coefficient_forward_flight(mu):
    # formulas_reference.json CT_BET (Padfield's CT equation)
    th0, tw, th1s, pb, lam = 0.2, -0.14, -0.03, 0.01, 0.03
    expected = th0 * (1 / 3 + mu**2 / 2) + tw * (1 + mu**2) / 4 + mu / 2 * (th1s + pb / 2) - lam / 2
    assert thrust_coefficient(mu, lam, 0.0, th0, tw, th1s, pb) == pytest.approx(expected, rel=1e-12)
    # a lateral inflow harmonic lambda1s r sin(psi) meets mu sin(psi): -mu lambda1s / 4
    assert thrust_coefficient(mu, lam, 0.01, th0, tw, th1s, pb) == pytest.approx(expected - mu * 0.01 / 4, rel=1e-12)
    ct, _, _, _ = hub_coefficients(mu, lam, 0.0, 0.0, th0, tw, 0.02, th1s, pb, 0.0, 0.03, 0.01, -0.02, 0.0)
    assert ct == pytest.approx(expected, rel=1e-12)


def flapping(mu, lam, th0, tw, th1c, th1s, p, q, lb2, gam, lc=0.0, ls=0.0):
    return _solve3(*flap_system(mu, lam, lc, ls, th0, tw, th1c, th1s, p, q, lb2, gam))


@pytest.mark.parametrize("mu", [0.0, 0.15, 0.3])
def test_articulated_flapping_closed_form(mu):
    # formulas_reference.json flap_articulated_no_rates (Johnson/Leishman classic result)
    gam, th0, tw, th1c, th1s, lam = 8.0, 0.2, -0.1, 0.02, -0.04, 0.04
    b0, b1c, b1s = flapping(mu, lam, th0, tw, th1c, th1s, 0.0, 0.0, 1.0, gam)
    e0 = gam * (th0 * (1 + mu**2) / 8 + tw * (1 / 10 + mu**2 / 12) + mu * th1s / 6 - lam / 6)
    e1c = -th1s - ((8 / 3) * mu * (th0 + 0.75 * tw - 0.75 * lam) + 2 * mu**2 * th1s) / (1 - mu**2 / 2)
    e1s = th1c - (4 / 3) * mu * e0 / (1 + mu**2 / 2)
    assert (b0, b1c, b1s) == pytest.approx((e0, e1c, e1s), rel=1e-10, abs=1e-14)


@pytest.mark.parametrize("lb2", [1.0, 1.12, 1.248])
def test_hingeless_hover_flapping_with_rates(lb2):
    # formulas_reference.json flap_hover_stiff_rates, S_beta = 8 (lambda_beta^2 - 1) / gamma
    gam, th0, tw, th1c, th1s, lam, pb, qb = 5.07, 0.25, -0.14, 0.01, 0.02, 0.05, 0.004, -0.003
    b0, b1c, b1s = flapping(0.0, lam, th0, tw, th1c, th1s, pb, qb, lb2, gam)
    s = 8 * (lb2 - 1) / gam
    e0 = gam / (8 * lb2) * (th0 + 4 * tw / 5 - 4 * lam / 3)
    e1c = (-th1s + s * th1c - pb + s * qb + (16 / gam) * (qb + s * pb)) / (1 + s * s)
    e1s = (th1c + s * th1s + qb + s * pb + (16 / gam) * (pb - s * qb)) / (1 + s * s)
    assert (b0, b1c, b1s) == pytest.approx((e0, e1c, e1s), rel=1e-10)


def test_flap_time_constant_is_disc_lag_per_pitch_rate(prm):
    # Articulated rotor in hover: the disc lags the shaft by beta1c = tau q with the flap time
    # constant tau = 16 / (gamma Omega) (Padfield 2007 eq. 3.48)
    p = ideal(prm)
    p[ip.MR_KBETA] = 0.0
    om = p[ip.MR_OMEGA]
    q = 0.01
    out = main_rotor_loads(0.0, 0.0, 0.0, 0.0, q, 0.24, 0.0, 0.0, RHO0, 100.0, p)
    gam = RHO0 * p[ip.MR_CHORD] * p[ip.MR_A0] * p[ip.MR_R] ** 4 / p[ip.MR_IBETA]
    assert out[11] / q == pytest.approx(16 / (gam * om), rel=1e-10)


@pytest.mark.parametrize("z_over_r", [0.6, 1.0, 2.0])
def test_cheeseman_bennett_ground_effect(z_over_r):
    # at the same thrust the induced velocity is scaled by 1 - (R/4z)^2 (Cheeseman & Bennett
    # 1955), i.e. T_IGE/T_OGE = 1/(1 - (R/4z)^2) at constant induced power. A vanishing
    # blade-element slope (kct -> 0) holds the thrust fixed while the inflow changes.
    kct, ct = 1e-13, 0.005
    oge = solve_inflow(ct / kct, kct, 0.0, 0.0, z_over_r, 0.0)
    ige = solve_inflow(ct / kct, kct, 0.0, 0.0, z_over_r, 1.0)
    assert oge == pytest.approx(math.sqrt(ct / 2), rel=1e-9)
    assert ige / oge == pytest.approx(1 - (1 / (4 * z_over_r)) ** 2, rel=1e-8)


@pytest.mark.parametrize("x", [-0.6, -1.0, -1.5, -1.9])
def test_vortex_ring_follows_leishman_curve(x):
    # Leishman 2006 eq. 2.165: v_i/v_h = 1 - 1.125x - 1.372x^2 - 1.718x^3 - 0.655x^4 in the
    # vortex ring state; the model adds 0.013x for continuity with the windmill branch
    # at x = -2 (at most 0.026 in v_i/v_h).
    kct, ct = 1e-13, 0.005
    lam_h = math.sqrt(ct / 2)
    lam = solve_inflow(ct / kct, kct, 0.0, -x * lam_h, 100.0, 0.0)
    leishman = 1 - 1.125 * x - 1.372 * x**2 - 1.718 * x**3 - 0.655 * x**4
    assert abs(lam / lam_h - leishman) <= 0.013 * abs(x) + 1e-9
    if x <= -0.5:  # beyond the momentum-to-empirical blend
        assert lam / lam_h == pytest.approx(axial_inflow_ratio(x), rel=1e-9)


def test_axial_inflow_momentum_branches():
    # climb: v/v_h = -x/2 + sqrt(x^2/4 + 1); windmill brake: -x/2 - sqrt(x^2/4 - 1)
    for x in (0.0, 0.5, 2.0):
        assert axial_inflow_ratio(x) == pytest.approx(-x / 2 + math.sqrt(x * x / 4 + 1), rel=1e-14)
    for x in (-2.0, -3.0, -5.0):
        assert axial_inflow_ratio(x) == pytest.approx(-x / 2 - math.sqrt(x * x / 4 - 1), rel=1e-14)


def test_inflow_is_finite_and_continuous_through_all_descent_rates():
    # no singular or NaN inflow anywhere, and no jumps: sweep axial and edgewise speeds; at the
    # largest step the sweep is refined 16x, where a jump would stay the same size while a
    # continuous curve's steps shrink (by 4 at the sqrt cusp of the windmill branch, x = -2)
    def inflow(mu, muz):
        return solve_inflow(0.05, 0.214, mu, muz, 100.0, 0.0)

    for mu in (0.0, 0.01, 0.03, 0.06, 0.1):
        muz = np.linspace(-0.2, 0.4, 6001)
        lam = np.array([inflow(mu, m) for m in muz])
        assert np.all(np.isfinite(lam))
        d = np.abs(np.diff(lam))
        i = int(np.argmax(d))
        fine = np.linspace(muz[i], muz[i + 1], 17)
        d_fine = np.max(np.abs(np.diff([inflow(mu, m) for m in fine])))
        assert d_fine < 0.3 * d[i] or d[i] < 1e-5, (mu, muz[i], d[i], d_fine)
    # and across edgewise speed at fixed descent (the near-axial blend)
    for muz in (0.02, 0.05, 0.1, 0.2):
        mus = np.linspace(0.0, 0.3, 3001)
        lam = np.array([inflow(m, muz) for m in mus])
        assert np.all(np.isfinite(lam))
        assert np.max(np.abs(np.diff(lam))) < 1e-3


def test_closed_form_integrals_match_numerical_quadrature():
    # Independent check of scripts/derive_rotor.py's output: integrate the blade-element loads
    # numerically (Gauss-Legendre in span, uniform in azimuth) for a random condition.
    rng = np.random.default_rng(0)
    mu, lam, lc, ls, th0, tw, th1c, th1s, p, q, b0, b1c, b1s, dla = rng.uniform(-0.05, 0.05, 14)
    mu, th0, dla = 0.3, 0.22, 0.0015
    r, wr = np.polynomial.legendre.leggauss(12)
    r, wr = 0.5 * (r + 1), 0.5 * wr
    psi = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    rr, pp = np.meshgrid(r, psi, indexing="ij")
    beta = b0 + b1c * np.cos(pp) + b1s * np.sin(pp)
    dbeta = -b1c * np.sin(pp) + b1s * np.cos(pp)
    ut = rr + mu * np.sin(pp)
    up = (lam + lc * rr * np.cos(pp) + ls * rr * np.sin(pp) + rr * dbeta + mu * beta * np.cos(pp)
          - rr * (p * np.sin(pp) + q * np.cos(pp)))
    th = th0 + tw * rr + th1c * np.cos(pp) + th1s * np.sin(pp)
    lift = th * ut**2 - up * ut
    drag = th * ut * up - up**2 + dla * ut**2

    def avg(f):
        return float(np.mean(np.sum(f * wr[:, None], axis=0)))

    num = (
        avg(lift),
        avg(lift * beta * np.cos(pp) - drag * np.sin(pp)),
        avg(-lift * beta * np.sin(pp) - drag * np.cos(pp)),
        avg(rr * drag),
    )
    closed = hub_coefficients(mu, lam, lc, ls, th0, tw, th1c, th1s, p, q, b0, b1c, b1s, dla)
    assert closed == pytest.approx(num, rel=1e-10, abs=1e-15)


def test_rotor_loads_rotate_with_the_in_plane_wind(prm):
    # The rotor is axisymmetric: flying sideways with the cyclic rotated by the same azimuth
    # gives the forces and moments rotated by that angle (checks the hub-wind transformation).
    v = 40.0
    base = main_rotor_loads(v, 0.0, -2.0, 0.0, 0.0, 0.22, -0.03, 0.01, RHO0, 100.0, prm)
    for ang in (0.5, math.pi / 2, 2.5):
        c, s = math.cos(ang), math.sin(ang)
        # cyclic transforms like the hub-wind relation: th1c_w = th1c c - th1s s, th1s_w = th1s c + th1c s
        th1c = 0.01 * c + (-0.03) * s
        th1s = -0.03 * c - 0.01 * s
        rot = main_rotor_loads(v * c, v * s, -2.0, 0.0, 0.0, 0.22, th1s, th1c, RHO0, 100.0, prm)
        assert rot[0] == pytest.approx(base[0] * c - base[1] * s, rel=1e-9, abs=1e-6)
        assert rot[1] == pytest.approx(base[0] * s + base[1] * c, rel=1e-9, abs=1e-6)
        assert rot[2] == pytest.approx(base[2], rel=1e-12)
        assert rot[3] == pytest.approx(base[3] * c - base[4] * s, rel=1e-9, abs=1e-6)
        assert rot[4] == pytest.approx(base[3] * s + base[4] * c, rel=1e-9, abs=1e-6)
        assert rot[5] == pytest.approx(base[5], rel=1e-12)


def test_vortex_ring_root_brackets_the_residual_sign_change():
    # the near-axial-descent inflow (Newton on the empirical curve) is the root of
    # r(x) = x - kg lambda_h(x) f(-muz / lambda_h(x)), CT(x) = kct (ct0 - (x - muz)/2): r changes
    # sign within 1e-13 of it, from hover-like descent to deep vortex ring and near zero thrust
    from heligym.physics.rotor import _axial_empirical_root, empirical_axial_ratio

    def r(x, ct0, kct, muz, kg):
        ct = kct * (ct0 - 0.5 * (x - muz))
        if ct <= 0.0:
            return x
        lh = math.sqrt(0.5 * ct)
        return x - kg * lh * empirical_axial_ratio(-muz / lh)

    rng = np.random.default_rng(7)
    for _ in range(2000):
        kct = 10 ** rng.uniform(-13, -0.3)
        ct = 10 ** rng.uniform(-5, -1.3)
        muz = math.sqrt(ct / 2) * 10 ** rng.uniform(-6, 0.8)
        kg = rng.uniform(0.75, 1.0)
        x = _axial_empirical_root(ct / kct, kct, muz, kg)
        assert r(x - 1e-13, ct / kct, kct, muz, kg) <= 0.0 <= r(x + 1e-13, ct / kct, kct, muz, kg)


def test_inflow_warm_start_gives_the_cold_root():
    # a start (``guess``) anywhere, in or out of the iterations' bracket, NaN included, gives the
    # same root as the cold start to round-off, on every branch: Glauert/momentum, vortex ring
    # (near-axial descent), their blend, upflow through the disc, negative thrust, ground effect
    rng = np.random.default_rng(11)
    worst = 0.0
    for _ in range(4000):
        kct = rng.uniform(0.05, 0.5)
        ct0 = rng.uniform(-0.05, 0.4)
        mu = abs(rng.normal(0.0, 0.15)) * (rng.uniform() < 0.8)
        muz = rng.normal(0.0, 0.05)
        zr = rng.uniform(0.3, 5.0)
        ge = float(rng.uniform() < 0.5)
        cold = solve_inflow(ct0, kct, mu, muz, zr, ge)
        for g in (cold * (1 + rng.normal(0, 1e-3)), cold + rng.normal(0, 0.02), -cold, 10.0, math.nan, cold):
            warm = solve_inflow(ct0, kct, mu, muz, zr, ge, g)
            worst = max(worst, abs(warm - cold) / max(abs(cold), 1e-3))
    assert worst < 1e-12
