"""6-DOF rigid-body dynamics: the state derivative of the whole aircraft, and the state check.

State, control, wind and output layouts are in ``heligym.physics.conventions``; parameters in
``heligym.physics.parameters``. The RK4 integrator (``heligym.physics.integrator``) imports
this module; ``heligym.physics.dynamics`` gathers both (``heligym.dynamics.step``, the README's
path), so no module imports the one that imports it.
"""

from __future__ import annotations

import math

from numba import njit

from . import conventions as cv
from . import parameters as ip
from .airframe import fin_loads, fuselage_loads, tailplane_loads, wake_immersion
from .atmosphere import isa
from .drivetrain import drivetrain_rates, shaft_inertia
from .landing_gear import gear_loads
from .rotor import main_rotor_loads, tail_rotor_loads

# A state whose speed or rates exceed these is reported as diverged (no real helicopter flight
# reaches them; an unstable integration does quickly).
MAX_SPEED_MPS = 300.0
MAX_RATE_RADPS = 20.0


@njit(cache=True, error_model="numpy")
def derivative(x, u, wind, prm, dx, aux, warm=False, outputs_only=False):
    """State derivative dx/dt (N_STATE,) of state ``x`` (N_STATE,) under controls ``u`` (4, rad).

    ``wind`` (N_WIND,): earth-frame air velocity (m/s) at the c.g., body-axis air angular
    rates (rad/s), and the earth-frame air velocity at the rotor hub, tail rotor and
    empennage (``conventions.WIND_*``). Fills ``dx`` and ``aux`` (N_AUX,) in place. A state of
    the 12 rigid-body entries only (``N_RIGID``) is flown at constant rotor speed; so is every
    aircraft without a drive train, or with the option ``rotor_speed_dynamics`` off (the
    drive-train entries of ``dx`` are then 0).

    ``warm``: ``aux`` holds the outputs of an evaluation at a nearby state (the integrator's
    previous RK4 stage), and its two uniform inflows start the inflow solves (the same roots
    to round-off, in fewer Newton steps). ``outputs_only``: only ``aux`` is wanted (the
    outputs at the end of a step): ``dx`` is left as it is and the airframe's loads, which
    enter no output, are skipped.
    """
    phi, theta, psi = x[cv.PHI], x[cv.THETA], x[cv.PSI]
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = cv.body_from_earth(phi, theta, psi)
    sph, cph = math.sin(phi), math.cos(phi)  # the compiler shares these with body_from_earth
    sth, cth = math.sin(theta), math.cos(theta)
    # air-relative velocity of the c.g. in body axes: inertial velocity minus wind
    wn, we, wd = wind[cv.WIND_N], wind[cv.WIND_E], wind[cv.WIND_D]
    ua = x[cv.U] - (c00 * wn + c01 * we + c02 * wd)
    va = x[cv.V] - (c10 * wn + c11 * we + c12 * wd)
    wa = x[cv.W] - (c20 * wn + c21 * we + c22 * wd)
    # each part's wind relative to the c.g. wind, in body axes (zero for a uniform wind)
    k = cv.WIND_HUB
    dn, de, dd = wind[k] - wn, wind[k + 1] - we, wind[k + 2] - wd
    hub_du = c00 * dn + c01 * de + c02 * dd
    hub_dv = c10 * dn + c11 * de + c12 * dd
    hub_dw = c20 * dn + c21 * de + c22 * dd
    k = cv.WIND_TAIL
    dn, de, dd = wind[k] - wn, wind[k + 1] - we, wind[k + 2] - wd
    tail_du = c00 * dn + c01 * de + c02 * dd
    tail_dv = c10 * dn + c11 * de + c12 * dd
    tail_dw = c20 * dn + c21 * de + c22 * dd
    k = cv.WIND_EMP
    dn, de, dd = wind[k] - wn, wind[k + 1] - we, wind[k + 2] - wd
    emp_du = c00 * dn + c01 * de + c02 * dd
    emp_dv = c10 * dn + c11 * de + c12 * dd
    emp_dw = c20 * dn + c21 * de + c22 * dd
    p, q, r = x[cv.P], x[cv.Q], x[cv.R]
    pa, qa, ra = p - wind[cv.WIND_P], q - wind[cv.WIND_Q], r - wind[cv.WIND_R]

    # rotor speed: the state where the drive train is modelled, else the nominal speed
    om0 = prm[ip.MR_OMEGA]
    rotor_speed = x.shape[0] > cv.GOV and prm[ip.DT_ON] != 0.0 and prm[ip.OPT_ROTOR_SPEED] != 0.0
    omega = x[cv.OMEGA] if rotor_speed else om0
    # the blade-element model needs a turning rotor: below 10 % speed its loads are those of
    # 10 % (a stopped rotor is no flight condition; the envs end an episode long before)
    om_aero = max(omega, 0.1 * om0)
    altitude = -x[cv.ZD]
    _, _, rho, _ = isa(altitude)
    height_agl = altitude - prm[ip.GROUND_ALT]

    # ---- main rotor: hub velocity (v + w x r_hub) in shaft axes (Padfield 2007 eq. 3.44)
    hx, hy, hz = prm[ip.MR_X], prm[ip.MR_Y], prm[ip.MR_Z]
    uhb = ua - hub_du + qa * hz - ra * hy
    vhb = va - hub_dv + ra * hx - pa * hz
    whb = wa - hub_dw + pa * hy - qa * hx
    cg, sg = prm[ip.MR_COS_TILT], prm[ip.MR_SIN_TILT]
    uh = uhb * cg + whb * sg
    wh = -uhb * sg + whb * cg
    # The rotor sees the body roll and pitch rates as they are, as in Helisim (Padfield 2007
    # sec. 3.2.1). Resolving them in the tilted shaft axes adds r sin(tilt) to the roll rate:
    # that flips Lr (Bo105 hover -0.55 against Padfield's +0.128; +0.163 without it) and splits
    # the hover heave/yaw pair (-0.325 +- 0.005j) into two real roots (-0.38, -0.32), so, with
    # the eigenvalue targets missed with it, it is left out (docs/validation.md, every mode).
    ph = pa
    # hub height: c.g. height minus the earth-z of the hub offset (C_be^T r_hub)_z
    hub_agl = height_agl - (c02 * hx + c12 * hy + c22 * hz)
    # A clockwise rotor (sr = -1) is the mirror image of a counterclockwise one in the x-z
    # plane: the rotor model works in its own frame (azimuth in the direction of rotation), so
    # v, p, r and the lateral cyclic go in mirrored and Y, L, N, beta1s come out mirrored. The
    # controls keep their body-fixed meaning on either rotor.
    sr = prm[ip.MR_SENSE]
    # Pitt-Peters inflow states where the option is on and the state holds them
    inflow_mode = prm[ip.OPT_INFLOW] if x.shape[0] > cv.LAM1C else 0.0
    l0_st = l1s_st = l1c_st = 0.0
    if inflow_mode != 0.0:
        l0_st, l1s_st, l1c_st = x[cv.LAM0], x[cv.LAM1S], x[cv.LAM1C]
    # flap states in multi-blade coordinates where the option is on and the state holds them
    # (rotor_dynamics="flap"; the rotor's own frame, as the inflow states)
    flap_mode = prm[ip.OPT_ROTOR_DYNAMICS] if x.shape[0] > cv.BETAD_DOT else 0.0
    fb0 = fb1c = fb1s = fbd = fb0d = fb1cd = fb1sd = fbdd = 0.0
    if flap_mode != 0.0:
        fb0, fb1c, fb1s, fbd = x[cv.BETA0], x[cv.BETA1C], x[cv.BETA1S], x[cv.BETAD]
        fb0d, fb1cd, fb1sd, fbdd = x[cv.BETA0_DOT], x[cv.BETA1C_DOT], x[cv.BETA1S_DOT], x[cv.BETAD_DOT]
    # lag states in multi-blade coordinates (rotor_dynamics="flap-lag", option 2; the rotor's own frame)
    lag = flap_mode > 1.5 and x.shape[0] > cv.ZETAD_DOT
    if flap_mode > 1.5 and not lag:
        flap_mode = 1.0  # a state without the lag entries: the flap states alone
    lz0 = lz1c = lz1s = lzd = lz0d = lz1cd = lz1sd = lzdd = 0.0
    if lag:
        lz0, lz1c, lz1s, lzd = x[cv.ZETA0], x[cv.ZETA1C], x[cv.ZETA1S], x[cv.ZETAD]
        lz0d, lz1cd, lz1sd, lzdd = x[cv.ZETA0_DOT], x[cv.ZETA1C_DOT], x[cv.ZETA1S_DOT], x[cv.ZETAD_DOT]
    lam_guess = aux[cv.A_LAMBDA0] if warm else math.nan
    rotor = main_rotor_loads(
        uh, sr * vhb, wh, sr * ph, qa, u[cv.THETA0], u[cv.THETA1S], sr * u[cv.THETA1C], rho,
        hub_agl / prm[ip.MR_R], prm, om_aero, inflow_mode, l0_st, l1s_st, l1c_st,
        lam_guess,
        flap_mode, fb0, fb1c, fb1s, fbd, fb0d, fb1cd, fb1sd, fbdd,
        (lz0, lz1c, lz1s, lzd, lz0d, lz1cd, lz1sd, lzdd),
    )
    # shaft axes back to body axes
    fx = rotor.x * cg - rotor.z * sg
    fy = sr * rotor.y
    fz = rotor.x * sg + rotor.z * cg
    mlx = sr * (rotor.l * cg - rotor.n * sg)
    mly = rotor.m
    mlz = sr * (rotor.l * sg + rotor.n * cg)
    # moment about the c.g. = hub moment + r_hub x F; each component's loads enter the sum
    # with its weight (all 1 in simulation; ``linearize(..., breakdown=True)`` splits the sum)
    wc = prm[ip.W_MAIN_ROTOR]
    ml = wc * (mlx + hy * fz - hz * fy)
    mm = wc * (mly + hz * fx - hx * fz)
    mn = wc * (mlz + hx * fy - hy * fx)
    fx, fy, fz = wc * fx, wc * fy, wc * fz

    # ---- tail rotor: thrust axis n = (0, sr cos cant, -sin cant): against the main-rotor
    # torque (to starboard for a counterclockwise rotor), canted up. Its own collective is
    # sr theta0T, so that theta0T > 0 pushes the tail to starboard on either aircraft.
    tx, ty, tz = prm[ip.TR_X], prm[ip.TR_Y], prm[ip.TR_Z]
    utb = ua - tail_du + qa * tz - ra * ty
    vtb = va - tail_dv + ra * tx - pa * tz
    wtb = wa - tail_dw + pa * ty - qa * tx
    cc, sc = sr * prm[ip.TR_COS_CANT], prm[ip.TR_SIN_CANT]
    v_ax = vtb * cc - wtb * sc
    w_in = vtb * sr * sc + wtb * sr * cc
    t_tr, p_tr, lam_tr = tail_rotor_loads(v_ax, utb, w_in, sr * u[cv.THETA0T], rho, prm, om_aero / om0,
                                          aux[cv.A_LAMBDA0_TR] if warm else math.nan)
    wc = prm[ip.W_TAIL_ROTOR]
    fty = wc * t_tr * cc
    ftz = -wc * t_tr * sc
    fy += fty
    fz += ftz
    ml += ty * ftz - tz * fty
    mm += -tx * ftz
    mn += tx * fty

    # ---- fuselage and empennage (Padfield 2007 sec. 3.2.3-3.2.5)
    # main-rotor wake: the air leaves the disc with the hub's air velocity plus the induced
    # velocity down the shaft; each surface inside it sees the downwash k v_i down the shaft
    # (Padfield 2007 sec. 3.2.3-3.2.5, wake angle chi)
    # ---- drive train (physics.drivetrain): the rotor's angular acceleration and the part of
    # the shaft torque on the fuselage it takes, I_R dOmega/dt, about the shaft
    d_omega = d_qe = d_gov = p_eng = dn = 0.0
    p_avail = prm[ip.ENG_PMAX]
    if rotor_speed:
        d_omega, d_qe, d_gov, p_eng, p_avail, dn = drivetrain_rates(
            omega, x[cv.Q_ENGINE], x[cv.GOV], prm[ip.W_MAIN_ROTOR] * rotor.torque,
            prm[ip.W_TAIL_ROTOR] * p_tr, prm)
    ddz0 = 0.0
    if lag:
        # collective lag and rotor speed, coupled through the rotor's angular momentum about the shaft,
        # H = I_R Omega - N (I + e S) zeta0_dot (a blade lagging at zeta_dot turns slower; Johnson 1980 sec.
        # 9.3, the lag equation's shaft-acceleration term (I + e S) Omega_dot / I): the drive train's
        # I_eff dOmega/dt - N (I + e S) zeta0_ddot = Q_E - Q_R - ... and the blade's
        # I zeta0_ddot - (I + e S) dOmega/dt = (its other moments), solved together; at constant rotor speed
        # (no drive train, or the option off) dOmega/dt = 0. The fuselage's yaw rate stays out of the
        # rotor's angular momentum, as in the drive train (Helisim; docs/rotor_dynamics.md).
        i_l = prm[ip.MR_I_LAG]
        j_l = i_l + prm[ip.MR_E_LAG] * prm[ip.MR_R] * prm[ip.MR_S_BLADE]  # I + e S about the shaft
        n_j = prm[ip.MR_NB] * j_l
        ddz0 = rotor.ddzeta0
        if rotor_speed:
            i_eff = shaft_inertia(prm)
            d_omega = (i_eff * d_omega + n_j * ddz0) / (i_eff - n_j * j_l / i_l)
            dn = prm[ip.DT_I_R] * d_omega
            ddz0 += j_l / i_l * d_omega
        # the shaft's torque on the fuselage loses the lag's share of the angular momentum change
        dn -= prm[ip.W_MAIN_ROTOR] * n_j * ddz0
    if rotor_speed or lag:
        ml -= sr * dn * sg
        mn += sr * dn * cg

    if not outputs_only:  # the airframe's loads enter no output
        vi = rotor.lambda0 * om_aero * prm[ip.MR_R]
        wkx, wky, wkz = -uhb - vi * sg, -vhb, -whb + vi * cg
        rr = prm[ip.MR_R]
        k = 0.0
        if prm[ip.FUS_KDW] != 0.0:  # off on the bundled aircraft: skip the geometry on the hot path
            k = prm[ip.FUS_KDW] * wake_immersion(-hx, -hy, -hz, wkx, wky, wkz, vi, sg, cg, rr) * vi
        f = fuselage_loads(ua + k * sg, va, wa - k * cg, rho, prm)
        wc = prm[ip.W_FUSELAGE]
        fx += wc * f[0]
        fy += wc * f[1]
        fz += wc * f[2]
        ml += wc * f[3]
        mm += wc * f[4]
        mn += wc * f[5]
        xt, zt = prm[ip.HT_X], prm[ip.HT_Z]
        k = prm[ip.HT_KDW] * wake_immersion(xt - hx, -hy, zt - hz, wkx, wky, wkz, vi, sg, cg, rr) * vi
        f = tailplane_loads(ua - emp_du + k * sg, va - emp_dv, wa - emp_dw - k * cg, pa, qa, ra, rho, prm)
        wc = prm[ip.W_TAILPLANE]
        fz += wc * f[2]
        mm += wc * f[4]
        xf, zf = prm[ip.VF_X], prm[ip.VF_Z]
        # the fin sits in the same developed wake as the tailplane: it takes the tailplane's factor
        k = prm[ip.HT_KDW] * wake_immersion(xf - hx, -hy, zf - hz, wkx, wky, wkz, vi, sg, cg, rr) * vi
        f = fin_loads(ua - emp_du + k * sg, va - emp_dv, wa - emp_dw - k * cg, pa, qa, ra, rho, prm)
        wc = prm[ip.W_FIN]
        fy += wc * f[1]
        ml += wc * f[3]
        mn += wc * f[5]

    # ---- landing gear on the ground (physics.landing_gear)
    gear_total = 0.0
    gear_n = 0
    if prm[ip.GEAR_N] > 0.0 and prm[ip.OPT_GEAR] != 0.0:
        gx, gy, gz, gl, gm, gn, gear_total, gear_n = gear_loads(x, c00, c01, c02, c10, c11, c12, c20, c21, c22,
                                                                prm)
        wb = prm[ip.W_BODY]
        fx += wb * gx
        fy += wb * gy
        fz += wb * gz
        ml += wb * gl
        mm += wb * gm
        mn += wb * gn

    if not outputs_only:
        # ---- rigid body, body axes (Padfield 2007 eq. 3.1-3.3)
        m = prm[ip.MASS]
        g = prm[ip.GRAVITY]
        wb = prm[ip.W_BODY]  # rigid-body terms: inertial, gravity, kinematics
        uu, vv, ww = x[cv.U], x[cv.V], x[cv.W]
        inv_m = 1.0 / m
        dx[cv.U] = wb * (-(ww * q - vv * r) - g * sth) + fx * inv_m
        dx[cv.V] = wb * (-(uu * r - ww * p) + g * cth * sph) + fy * inv_m
        dx[cv.W] = wb * (-(vv * p - uu * q) + g * cth * cph) + fz * inv_m
        ixx, iyy, izz, ixz = prm[ip.IXX], prm[ip.IYY], prm[ip.IZZ], prm[ip.IXZ]
        # I_xx pdot - I_xz rdot = (I_yy - I_zz) q r + I_xz p q + L
        # I_zz rdot - I_xz pdot = (I_xx - I_yy) p q - I_xz q r + N
        rhs_l = wb * ((iyy - izz) * q * r + ixz * p * q) + ml
        rhs_n = wb * ((ixx - iyy) * p * q - ixz * q * r) + mn
        inv_det = 1.0 / (ixx * izz - ixz * ixz)
        dx[cv.P] = (izz * rhs_l + ixz * rhs_n) * inv_det
        dx[cv.Q] = (wb * ((izz - ixx) * r * p + ixz * (r * r - p * p)) + mm) / iyy
        dx[cv.R] = (ixz * rhs_l + ixx * rhs_n) * inv_det
        ddz1c = ddz1s = 0.0
        if lag:
            # cyclic lag and the body, coupled through the hub's in-plane motion (Coleman & Feingold, NACA
            # TR-1351, 1958; Johnson 1980 sec. 12.4; the reference form tests/data/rotor_dynamics_reference.json):
            # the whirling lag moves the rotor's c.g. by (N S / 2) (zeta1s, -zeta1c) in the rotor axes (x aft,
            # y at psi = 90 deg), so the blades push the hub with (N S / 2) (zeta1s_ddot, zeta1c_ddot) along
            # hub x forward and y; the hub's in-plane acceleration a drives the lag, zeta1c_ddot += (S / I) a_y,
            # zeta1s_ddot += (S / I) a_x. A changing rotor speed adds -Omega_dot zeta1s, +Omega_dot zeta1c
            # (psi_k = int Omega dt, as for the flap). Solved with the body's six accelerations (2 x 2).
            k_s = prm[ip.MR_S_BLADE] / prm[ip.MR_I_LAG]
            f_h = 0.5 * prm[ip.MR_NB] * prm[ip.MR_S_BLADE] * prm[ip.W_MAIN_ROTOR]
            hx, hy, hz = prm[ip.MR_X], prm[ip.MR_Y], prm[ip.MR_Z]
            f1c = rotor.ddzeta1c - d_omega * lz1s
            f1s = rotor.ddzeta1s + d_omega * lz1c
            # the hub's in-plane acceleration (hub axes, rotor frame) of the body's accelerations as they are
            ax0, ay0 = _hub_inplane_accel(dx[cv.U] + wb * (ww * q - vv * r), dx[cv.V] + wb * (uu * r - ww * p),
                                          dx[cv.W] + wb * (vv * p - uu * q), dx[cv.P], dx[cv.Q], dx[cv.R],
                                          hx, hy, hz, cg, sg, sr)
            # the body's accelerations per unit zeta1s_ddot (hub force along x) and zeta1c_ddot (along y)
            su, sv, sw, sp_, sq, sr_ = _body_accel_of_hub_force(f_h * cg, 0.0, f_h * sg, hx, hy, hz, inv_m,
                                                                 izz, ixx, iyy, ixz, inv_det)
            cu, cv_, cw, cp, cq, cr = _body_accel_of_hub_force(0.0, sr * f_h, 0.0, hx, hy, hz, inv_m,
                                                               izz, ixx, iyy, ixz, inv_det)
            axs, ays = _hub_inplane_accel(su, sv, sw, sp_, sq, sr_, hx, hy, hz, cg, sg, sr)
            axc, ayc = _hub_inplane_accel(cu, cv_, cw, cp, cq, cr, hx, hy, hz, cg, sg, sr)
            # [1 - k ay_c, -k ay_s; -k ax_c, 1 - k ax_s] [z1c; z1s] = [f1c + k ay0; f1s + k ax0]
            m11, m12 = 1.0 - k_s * ayc, -k_s * ays
            m21, m22 = -k_s * axc, 1.0 - k_s * axs
            b1, b2 = f1c + k_s * ay0, f1s + k_s * ax0
            inv_dm = 1.0 / (m11 * m22 - m12 * m21)
            ddz1c = (b1 * m22 - m12 * b2) * inv_dm
            ddz1s = (m11 * b2 - m21 * b1) * inv_dm
            dx[cv.U] += ddz1s * su + ddz1c * cu
            dx[cv.V] += ddz1s * sv + ddz1c * cv_
            dx[cv.W] += ddz1s * sw + ddz1c * cw
            dx[cv.P] += ddz1s * sp_ + ddz1c * cp
            dx[cv.Q] += ddz1s * sq + ddz1c * cq
            dx[cv.R] += ddz1s * sr_ + ddz1c * cr
        # Euler kinematics, 3-2-1 (Padfield 2007 eq. 3.6)
        inv_cth = 1.0 / cth
        qr = q * sph + r * cph
        dx[cv.PHI] = wb * (p + qr * (sth * inv_cth))
        dx[cv.THETA] = wb * (q * cph - r * sph)
        dx[cv.PSI] = wb * qr * inv_cth
        # NED position: v_earth = C_be^T v_body
        dx[cv.XN] = wb * (c00 * uu + c10 * vv + c20 * ww)
        dx[cv.YE] = wb * (c01 * uu + c11 * vv + c21 * ww)
        dx[cv.ZD] = wb * (c02 * uu + c12 * vv + c22 * ww)
        if x.shape[0] > cv.GOV:
            dx[cv.OMEGA] = d_omega
            dx[cv.Q_ENGINE] = d_qe
            dx[cv.GOV] = d_gov
        if x.shape[0] > cv.LAM1C:
            dx[cv.LAM0] = rotor.dlambda0
            dx[cv.LAM1S] = rotor.dlambda1s
            dx[cv.LAM1C] = rotor.dlambda1c
        if x.shape[0] > cv.BETAD_DOT:
            for i in range(cv.BETA0, cv.BETAD_DOT + 1):
                dx[i] = 0.0
            if flap_mode != 0.0:
                dx[cv.BETA0] = fb0d
                dx[cv.BETA1C] = fb1cd
                dx[cv.BETA1S] = fb1sd
                dx[cv.BETA0_DOT] = rotor.ddbeta0
                # with the rotor speed changing, d/dt of the multi-blade transformation adds
                # -Omega_dot beta_1s and +Omega_dot beta_1c (psi_k = int Omega dt; Johnson 1980 sec. 8.4)
                dx[cv.BETA1C_DOT] = rotor.ddbeta1c - d_omega * fb1s
                dx[cv.BETA1S_DOT] = rotor.ddbeta1s + d_omega * fb1c
                nb = prm[ip.MR_NB]
                if nb >= 4.0 and nb % 2.0 == 0.0:  # the differential coning of an even blade count
                    dx[cv.BETAD] = fbdd
                    dx[cv.BETAD_DOT] = rotor.ddbetad
        if x.shape[0] > cv.ZETAD_DOT:
            for i in range(cv.ZETA0, cv.ZETAD_DOT + 1):
                dx[i] = 0.0
            if lag:
                dx[cv.ZETA0] = lz0d
                dx[cv.ZETA1C] = lz1cd
                dx[cv.ZETA1S] = lz1sd
                dx[cv.ZETA0_DOT] = ddz0
                dx[cv.ZETA1C_DOT] = ddz1c
                dx[cv.ZETA1S_DOT] = ddz1s
                nb = prm[ip.MR_NB]
                if nb >= 4.0 and nb % 2.0 == 0.0:  # the differential lag of an even blade count
                    dx[cv.ZETAD] = lzdd
                    dx[cv.ZETAD_DOT] = rotor.ddzetad

    ploss = prm[ip.TRANS_LOSS]
    aux[cv.A_THRUST] = rotor.thrust
    aux[cv.A_POWER_MR] = rotor.power
    aux[cv.A_POWER_TR] = p_tr
    aux[cv.A_POWER] = (rotor.power + p_tr) * (1.0 + ploss)
    aux[cv.A_LAMBDA0] = rotor.lambda0
    aux[cv.A_LAMBDA0_TR] = lam_tr
    aux[cv.A_BETA0] = rotor.beta0
    aux[cv.A_BETA1C] = rotor.beta1c
    aux[cv.A_BETA1S] = sr * rotor.beta1s
    aux[cv.A_THRUST_TR] = t_tr
    aux[cv.A_MU] = rotor.mu
    aux[cv.A_CT] = rotor.ct
    aux[cv.A_AIRSPEED] = math.sqrt(ua * ua + va * va + wa * wa)
    aux[cv.A_AIRSPEED_X] = ua
    aux[cv.A_HEIGHT_AGL] = height_agl
    aux[cv.A_TORQUE] = rotor.torque
    aux[cv.A_RHO] = rho
    aux[cv.A_OMEGA] = omega
    # constant-speed rotor: the engines give what the rotors take
    aux[cv.A_POWER_ENGINE] = p_eng if rotor_speed else aux[cv.A_POWER]
    aux[cv.A_POWER_AVAILABLE] = p_avail
    aux[cv.A_GEAR_FORCE] = gear_total
    aux[cv.A_GEAR_CONTACTS] = gear_n
    aux[cv.A_OMEGA_DOT] = d_omega
    aux[cv.A_LAMBDA1S] = rotor.lambda1s
    aux[cv.A_LAMBDA1C] = rotor.lambda1c


@njit(cache=True, error_model="numpy", inline="always")
def _hub_inplane_accel(au, av, aw, ap, aq, ar, hx, hy, hz, cg, sg, sr):
    """The hub's in-plane acceleration (m/s^2; hub axes x forward, y in the rotor's own frame) of the
    c.g.'s inertial acceleration (au, av, aw) and the body's angular acceleration (ap, aq, ar), body axes:
    a_cg + omega_dot x r_hub (the centripetal omega x (omega x r_hub) left out: second order in the rates)."""
    bx = au + aq * hz - ar * hy
    by = av + ar * hx - ap * hz
    bz = aw + ap * hy - aq * hx
    return bx * cg + bz * sg, sr * by


@njit(cache=True, error_model="numpy", inline="always")
def _body_accel_of_hub_force(fx, fy, fz, hx, hy, hz, inv_m, izz, ixx, iyy, ixz, inv_det):
    """The body's accelerations (du, dv, dw, dp, dq, dr) of a force (N, body axes) at the hub."""
    l_ = hy * fz - hz * fy
    m_ = hz * fx - hx * fz
    n_ = hx * fy - hy * fx
    return (fx * inv_m, fy * inv_m, fz * inv_m, (izz * l_ + ixz * n_) * inv_det, m_ / iyy,
            (ixz * l_ + ixx * n_) * inv_det)


@njit(cache=True, error_model="numpy")
def check_state(x) -> int:
    """STATUS_OK, STATUS_NONFINITE (a NaN/inf) or STATUS_DIVERGED (beyond physical bounds)."""
    for i in range(x.shape[0]):
        if not math.isfinite(x[i]):
            return cv.STATUS_NONFINITE
    spd = math.sqrt(x[cv.U] ** 2 + x[cv.V] ** 2 + x[cv.W] ** 2)
    if spd > MAX_SPEED_MPS:
        return cv.STATUS_DIVERGED
    if max(abs(x[cv.P]), abs(x[cv.Q]), abs(x[cv.R])) > MAX_RATE_RADPS:
        return cv.STATUS_DIVERGED
    if abs(x[cv.THETA]) > 1.5:  # Euler singularity near +-86 deg pitch
        return cv.STATUS_DIVERGED
    return cv.STATUS_OK
