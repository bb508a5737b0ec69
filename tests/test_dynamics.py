"""The compiled step kernels: batch equals single runs, determinism, trim equilibrium,
divergence detection, and the linear model against the nonlinear response."""

from __future__ import annotations

import math

import numpy as np
import pytest

import heligym
from heligym.physics import conventions as cv
from heligym.physics.atmosphere import G0
from heligym.physics.dynamics import derivative, simulate, step, step_batch


def fly(trim_result, seconds, dt=0.01, du=None):
    n = int(round(seconds / dt))
    out = np.empty((n + 1, cv.N_STATE))
    u = trim_result.control_vector + (0.0 if du is None else du)
    done = simulate(trim_result.state, u, trim_result.wind, trim_result.params, dt, n, out)
    assert done == n
    return out


def test_trim_is_an_equilibrium(bo105):
    # holding the trim controls, body accelerations stay at the trim residual: over 2 s the
    # velocity changes by less than 1 mm/s and attitude by less than 1e-4 deg
    for v in (0.0, 80.0):
        t = heligym.trim(bo105, speed_kt=v)
        out = fly(t, 2.0)
        assert np.max(np.abs(out[-1, :3] - out[0, :3])) < 1e-3
        assert np.max(np.abs(out[-1, 6:8] - out[0, 6:8])) < math.radians(1e-4)


def test_level_flight_position_advances_at_ground_speed(bo105):
    t = heligym.trim(bo105, speed_kt=80.0)
    out = fly(t, 1.0)
    vg = 80.0 * cv.KT_TO_MPS
    assert math.hypot(out[-1, cv.XN] - out[0, cv.XN], out[-1, cv.YE] - out[0, cv.YE]) == pytest.approx(vg, rel=1e-6)
    assert out[-1, cv.ZD] == pytest.approx(out[0, cv.ZD], abs=1e-6)


@pytest.mark.slow  # compiles step_batch, no other fast test runs (about 10 s cold)
def test_batch_equals_single_runs_bit_for_bit(bo105, uh60a):
    heavy = bo105.replace(**{"mass.mass_kg": 2400.0, "main_rotor.hub_position_m": [0.05, 0.0, -1.48]})
    trims = [heligym.trim(bo105, 0.0), heligym.trim(uh60a, 40.0), heligym.trim(heavy, 100.0),
             heligym.trim(bo105, 60.0, climb_rate_mps=3.0)]
    rng = np.random.default_rng(1)
    n = len(trims)
    x = np.array([t.state for t in trims])
    prm = np.array([t.params for t in trims])
    wind = rng.normal(0, 2.0, (n, cv.N_WIND)) * np.array([1, 1, 1, 0.01, 0.01, 0.01] + [1] * 9)
    xb = x.copy()
    xs = x.copy()
    for _ in range(50):
        u = np.array([t.control_vector for t in trims]) + rng.normal(0, 0.01, (n, 4))
        out = np.full_like(xb, np.nan)
        aux = np.full((n, cv.N_AUX), np.nan)
        st = np.full(n, -99, np.int64)  # never a status: the kernel must write each row's
        step_batch(xb, u, wind, prm, 0.01, 2, out, aux, st)
        xb = out
        for i in range(n):
            xo = np.empty(cv.N_STATE)
            a1 = np.empty(cv.N_AUX)
            s1 = step(xs[i], u[i], wind[i], prm[i], 0.01, 2, xo, a1)
            assert s1 == st[i] == cv.STATUS_OK
            assert np.array_equal(a1, aux[i])
            xs[i] = xo
        assert np.array_equal(xb, xs)


def test_same_inputs_same_trajectory(bo105):
    t = heligym.trim(bo105, 40.0)
    a = fly(t, 1.0, du=np.array([0.01, 0.0, 0.0, 0.0]))
    b = fly(t, 1.0, du=np.array([0.01, 0.0, 0.0, 0.0]))
    assert np.array_equal(a, b)


def test_nonfinite_and_diverged_states_are_reported(bo105_hover):
    t = bo105_hover
    xo = np.empty(cv.N_STATE)
    aux = np.empty(cv.N_AUX)
    u_nan = t.control_vector.copy()
    u_nan[0] = np.nan
    assert step(t.state, u_nan, t.wind, t.params, 0.01, 1, xo, aux) == cv.STATUS_NONFINITE
    assert np.array_equal(xo, t.state)  # the last good state, never the NaN one
    x = t.state.copy()
    x[cv.Q] = 50.0
    assert step(x, t.control_vector, t.wind, t.params, 0.01, 1, xo, aux) == cv.STATUS_DIVERGED


def test_linear_model_predicts_small_perturbation_response(bo105):
    # 0.2 deg collective step from 80 kt trim: the linear model integrated exactly
    # (scipy expm) against the nonlinear kernel over 0.5 s
    # at constant rotor speed against the 8-state model, and with the governed rotor speed
    # (drive-train states on) against the 11-state model: like with like
    from dataclasses import replace

    from scipy.linalg import expm

    from heligym.physics import parameters as ip

    t = heligym.trim(bo105, 80.0)
    p_const = t.params.copy()
    p_const[ip.OPT_ROTOR_SPEED] = 0.0
    du = np.array([math.radians(0.2), 0.0, 0.0, 0.0])
    dt, n = 0.01, 50
    for trim_used, lin in ((replace(t, params=p_const), heligym.linearize(bo105, t)),
                           (t, heligym.linearize(bo105, t, rotor_speed="governed"))):
        out = fly(trim_used, n * dt, dt=dt, du=du)
        idx = [cv.U, cv.W, cv.Q, cv.THETA, cv.V, cv.P, cv.PHI, cv.R, cv.OMEGA, cv.Q_ENGINE, cv.GOV][:lin.A.shape[0]]
        nl = out[-1, idx] - out[0, idx]
        k = lin.A.shape[0]
        m = np.zeros((k + 4, k + 4))
        m[:k, :k] = lin.A * n * dt
        m[:k, k:] = lin.B * n * dt
        lin_x = (expm(m)[:k, k:] @ du)
        # within 5 % per state, or 1 % of the largest response for the small components
        # (the rigid-body states; the drive-train states each to 5 % of their own response)
        assert np.allclose(nl[:8], lin_x[:8], rtol=0.05, atol=0.01 * np.max(np.abs(lin_x[:8])))
        for j in range(8, k):
            assert abs(nl[j] - lin_x[j]) <= 0.05 * abs(lin_x[j]), (lin.state_names[j], nl[j], lin_x[j])


def test_kinematics_rows_of_the_linear_model(bo105):
    # closed forms of the Euler kinematics at trim: theta_dot = q cos(phi) - r sin(phi),
    # phi_dot = p + (q sin(phi) + r cos(phi)) tan(theta); gravity column of u_dot: -g cos(theta)
    t = heligym.trim(bo105, 60.0)
    lin = heligym.linearize(bo105, t)
    th, ph = t.pitch, t.roll
    assert lin.A[3, 2] == pytest.approx(math.cos(ph), rel=1e-6)
    assert lin.A[3, 7] == pytest.approx(-math.sin(ph), rel=1e-5)
    assert lin.A[6, 2] == pytest.approx(math.sin(ph) * math.tan(th), rel=1e-4, abs=1e-7)
    assert lin.A[6, 7] == pytest.approx(math.cos(ph) * math.tan(th), rel=1e-4)
    assert lin.A[0, 3] == pytest.approx(-G0 * math.cos(th), rel=1e-3)


def test_outputs_are_consistent(bo105_hover):
    # thrust along the shaft balances weight in hover (small tilts): T cos = m g within 2 %
    t = bo105_hover
    dx = np.empty(cv.N_STATE)
    aux = np.empty(cv.N_AUX)
    derivative(t.state, t.control_vector, t.wind, t.params, dx, aux)
    assert aux[cv.A_THRUST] == pytest.approx(2200.0 * G0, rel=0.02)
    assert aux[cv.A_POWER] > aux[cv.A_POWER_MR] + aux[cv.A_POWER_TR]
    assert aux[cv.A_AIRSPEED] == pytest.approx(0.0, abs=1e-9)


def test_raw_view_writes_through_and_passes_other_layouts_unchanged():
    # the kernels' count-free row views (integrator.raw_view) must alias their array: a store
    # through a row of the view is a store into the caller's array; a strided array passes as is
    from numba import njit

    from heligym.physics.integrator import raw_view

    @njit
    def fill(a, k):
        v = raw_view(a)
        for i in range(v.shape[0]):
            row = v[i]
            row[0] = k * i
        return v.ctypes.data == a.ctypes.data

    a = np.zeros((5, 3))
    assert fill(a, 2.0)
    assert a[:, 0].tolist() == [0.0, 2.0, 4.0, 6.0, 8.0] and not a[:, 1:].any()
    b = np.zeros((5, 6))[:, ::2]  # not C-contiguous
    assert fill(b, 1.0)
    assert b[:, 0].tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]


@pytest.mark.slow  # 5-15 s on 2 cores (Ray, subprocesses, own kernel, long run): README command < 5 min
def test_warm_started_inflow_and_outputs_only_evaluations(bo105):
    # the integrator starts each RK4 stage's inflow solves from the previous stage's inflows
    # and evaluates only the outputs at the end of a step: the same step as RK4 written out
    # with cold-started full evaluations, to round-off, at hover, 120 kt and in a 6 m/s vertical
    # descent from hover (the vortex-ring branch), with the quasi-steady and the Pitt-Peters
    # inflow, under a doublet-sized control offset; and an outputs-only evaluation leaves dx
    # alone and writes the outputs of the full one
    from heligym.physics import parameters as ip
    from heligym.physics.integrator import N_WORK, WORK_WIDTH, step_into

    for speed, sink, inflow in ((0.0, 0.0, 0), (120.0, 0.0, 0), (0.0, 6.0, 0), (0.0, 0.0, 1), (120.0, 0.0, 1)):
        t = heligym.trim(bo105, speed_kt=speed)
        x, u, wind, prm, dt = t.state.copy(), t.control_vector + np.array([0.01, -0.02, 0.01, 0.02]), t.wind, \
            t.params.copy(), 0.02
        x[cv.W] += sink
        if inflow:  # the inflow states start at the quasi-steady inflow, as an env reset sets them
            aux0 = np.empty(cv.N_AUX)
            derivative(x, u, wind, prm, np.empty(cv.N_STATE), aux0)
            x[cv.LAM0], x[cv.LAM1S], x[cv.LAM1C] = aux0[cv.A_LAMBDA0], aux0[cv.A_LAMBDA1S], aux0[cv.A_LAMBDA1C]
            prm[ip.OPT_INFLOW] = 1.0
        ref = x.copy()
        dx, aux = np.empty(cv.N_STATE), np.empty(cv.N_AUX)
        for _ in range(50):
            k = []
            for c, xs in ((0.0, None), (0.5, 0), (0.5, 1), (1.0, 2)):
                dxi = np.empty(cv.N_STATE)
                derivative(ref if xs is None else ref + c * dt * k[xs], u, wind, prm, dxi, aux)
                k.append(dxi)
            ref = ref + dt / 6.0 * (k[0] + 2 * k[1] + 2 * k[2] + k[3])
        derivative(ref, u, wind, prm, dx, aux)
        out, aux_out, work = np.empty(cv.N_STATE), np.empty(cv.N_AUX), np.empty((N_WORK, WORK_WIDTH))
        assert step_into(x, u, wind, prm, dt, 50, out, aux_out, work) == cv.STATUS_OK
        scale = np.maximum(np.abs(ref), 1.0)
        assert np.max(np.abs(out - ref) / scale) < 1e-13
        assert np.max(np.abs(aux_out - aux) / np.maximum(np.abs(aux), 1.0)) < 1e-13
        sentinel = np.full(cv.N_STATE, 7.0)
        aux_only = np.empty(cv.N_AUX)
        derivative(ref, u, wind, prm, sentinel, aux_only, False, True)
        assert np.all(sentinel == 7.0)
        assert np.array_equal(aux_only, aux)
