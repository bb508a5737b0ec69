"""Tasks: targets, observation, reward and termination, separate from the dynamics.

Everything here works on a batch (leading axis N) and is numba-compiled from one source: the
single environment runs it with N = 1, the vector environment with N rows, so a sub-env of the
vector env follows exactly the single env's trajectory.

A task is a float64 row (layout ``T_*`` below) per environment:

* hover (``KIND_HOVER``): hold the target position and heading, zero ground velocity;
* forward flight (``KIND_FORWARD``): hold airspeed ``T_SPEED`` along the target heading, the
  target altitude, and the track through the target point (cross-track error), no along-track
  position target.

Reward (dm_control style, bounded): each term is ``exp(-(e / scale)^2)`` in [0, 1] of a
normalized error ``e`` (position, velocity, attitude from the trim attitude, body rates, stick
deviation from the trim action); the reward is their weighted sum with weights summing to 1,
so it lies in [0, 1].
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from . import conventions as cv
from .dynamics import N_WORK, WORK_WIDTH, step_into

KIND_HOVER = 0.0
KIND_FORWARD = 1.0

# fmt: off
T_KIND = 0
T_XN, T_YE, T_ZD = 1, 2, 3          # target point, NED, m
T_PSI = 4                           # target heading, rad
T_SPEED = 5                         # target airspeed (forward flight), m/s
T_PHI0, T_THETA0 = 6, 7             # trim attitude, rad (attitude error is measured from it)
T_A0 = 8                            # trim action (4 slots)
T_S_POS, T_S_VEL, T_S_ATT, T_S_RATE, T_S_CTRL = 12, 13, 14, 15, 16   # error scales
T_W_POS, T_W_VEL, T_W_ATT, T_W_RATE, T_W_CTRL = 17, 18, 19, 20, 21   # weights (sum 1)
T_MAX_ATT = 22                      # roll/pitch limit, rad
T_MAX_DIST = 23                     # task box half-size (distance from the target / track), m
T_MIN_HEIGHT = 24                   # c.g. height above ground that counts as ground contact, m
T_CTRL_MID = 25                     # control range mid points (4 slots), rad
T_CTRL_HALF = 29                    # control range half widths (4 slots), rad
N_TASK = 33
# fmt: on

TERM_NAMES = ("position", "velocity", "attitude", "rates", "control")
N_TERMS = 5

# termination codes
NOT_DONE = 0
GROUND = 1
ATTITUDE = 2
OUT_OF_BOX = 3
NONFINITE = 4
DIVERGED = 5
TERMINATION_REASONS = ("", "ground_contact", "attitude_limit", "out_of_bounds", "nonfinite", "diverged")

OBS_NAMES: tuple[str, ...] = (
    "u/10", "v/10", "w/10",                      # body velocity over ground, m/s / 10
    "p", "q", "r",                               # body rates, rad/s
    "sin_phi", "cos_phi", "sin_theta", "cos_theta", "sin_dpsi", "cos_dpsi",  # dpsi = psi - target
    "dx_fwd/10", "dx_right/10", "dz_down/10",    # position minus target, heading-aligned frame, m / 10
    "dv_fwd/10", "dv_right/10", "dv_down/10",    # ground velocity minus target velocity, same frame
    "height_agl/50",                             # c.g. height above ground, m / 50
    "prev_collective", "prev_longitudinal", "prev_lateral", "prev_pedal",  # previous action
)
N_OBS = len(OBS_NAMES)
# Observations are clipped to +-OBS_LIMIT (documented): physical states stay well inside (the
# kernel reports speeds above 300 m/s and rates above 20 rad/s as diverged).
OBS_LIMIT = 100.0


@njit(cache=True, error_model="numpy")
def _observe(x, aux, task, prev_action, obs):
    psi_t = task[T_PSI]
    c, s = math.cos(psi_t), math.sin(psi_t)
    obs[0] = x[cv.U] / 10.0
    obs[1] = x[cv.V] / 10.0
    obs[2] = x[cv.W] / 10.0
    obs[3] = x[cv.P]
    obs[4] = x[cv.Q]
    obs[5] = x[cv.R]
    obs[6] = math.sin(x[cv.PHI])
    obs[7] = math.cos(x[cv.PHI])
    obs[8] = math.sin(x[cv.THETA])
    obs[9] = math.cos(x[cv.THETA])
    dpsi = x[cv.PSI] - psi_t
    obs[10] = math.sin(dpsi)
    obs[11] = math.cos(dpsi)
    dn = x[cv.XN] - task[T_XN]
    de = x[cv.YE] - task[T_YE]
    obs[12] = (c * dn + s * de) / 10.0
    obs[13] = (-s * dn + c * de) / 10.0
    obs[14] = (x[cv.ZD] - task[T_ZD]) / 10.0
    vn, ve, vd = _earth_velocity(x)
    obs[15] = (c * vn + s * ve - task[T_SPEED]) / 10.0
    obs[16] = (-s * vn + c * ve) / 10.0
    obs[17] = vd / 10.0
    obs[18] = aux[cv.A_HEIGHT_AGL] / 50.0
    for i in range(4):
        obs[19 + i] = prev_action[i]
    for i in range(N_OBS):
        # a non-finite entry (only from a state injected from outside) reads as 0: never NaN
        obs[i] = min(max(obs[i], -OBS_LIMIT), OBS_LIMIT) if math.isfinite(obs[i]) else 0.0


@njit(cache=True, error_model="numpy")
def _earth_velocity(x):
    """NED velocity (v_earth = C_be^T v_body)."""
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = cv.body_from_earth(x[cv.PHI], x[cv.THETA], x[cv.PSI])
    u, v, w = x[cv.U], x[cv.V], x[cv.W]
    return c00 * u + c10 * v + c20 * w, c01 * u + c11 * v + c21 * w, c02 * u + c12 * v + c22 * w


@njit(cache=True, error_model="numpy")
def _wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


@njit(cache=True, error_model="numpy")
def _reward(x, task, action, terms):
    """Reward terms (5,) in [0, 1] and their weighted sum; also the task-box distance (m)."""
    psi_t = task[T_PSI]
    c, s = math.cos(psi_t), math.sin(psi_t)
    dn = x[cv.XN] - task[T_XN]
    de = x[cv.YE] - task[T_YE]
    dz = x[cv.ZD] - task[T_ZD]
    along = c * dn + s * de
    cross = -s * dn + c * de
    vn, ve, vd = _earth_velocity(x)
    v_along = c * vn + s * ve
    v_cross = -s * vn + c * ve
    if task[T_KIND] == KIND_HOVER:
        dist = math.sqrt(along * along + cross * cross + dz * dz)
    else:
        dist = math.sqrt(cross * cross + dz * dz)
    dv = math.sqrt((v_along - task[T_SPEED]) ** 2 + v_cross * v_cross + vd * vd)
    dphi = x[cv.PHI] - task[T_PHI0]
    dth = x[cv.THETA] - task[T_THETA0]
    dpsi = _wrap(x[cv.PSI] - psi_t)
    datt = math.sqrt(dphi * dphi + dth * dth + dpsi * dpsi)
    rate = math.sqrt(x[cv.P] ** 2 + x[cv.Q] ** 2 + x[cv.R] ** 2)
    dctl = 0.0
    for i in range(4):
        dctl += (action[i] - task[T_A0 + i]) ** 2
    dctl = math.sqrt(dctl)
    terms[0] = math.exp(-((dist / task[T_S_POS]) ** 2))
    terms[1] = math.exp(-((dv / task[T_S_VEL]) ** 2))
    terms[2] = math.exp(-((datt / task[T_S_ATT]) ** 2))
    terms[3] = math.exp(-((rate / task[T_S_RATE]) ** 2))
    terms[4] = math.exp(-((dctl / task[T_S_CTRL]) ** 2))
    r = 0.0
    for i in range(N_TERMS):
        r += task[T_W_POS + i] * terms[i]
    return r, dist


@njit(cache=True, error_model="numpy")
def _termination(x, aux, task, status, dist):
    if status == cv.STATUS_NONFINITE:
        return NONFINITE
    if status == cv.STATUS_DIVERGED:
        return DIVERGED
    if aux[cv.A_HEIGHT_AGL] < task[T_MIN_HEIGHT]:
        return GROUND
    if abs(x[cv.PHI]) > task[T_MAX_ATT] or abs(x[cv.THETA]) > task[T_MAX_ATT]:
        return ATTITUDE
    if dist > task[T_MAX_DIST]:
        return OUT_OF_BOX
    return NOT_DONE


def _env_step(x, action, wind, prm, task, dt, n_sub, x_out, aux, obs, reward, terms, code):
    """One agent step for every row: stick -> controls, RK4 substeps, observe, reward, done.

    ``action`` (N, 4) normalized sticks, already clipped to [-1, 1]; controls are
    ``mid + action * half`` per control. A row whose physics fails keeps its last good state
    (the observation stays finite) and gets ``code`` NONFINITE or DIVERGED.
    """
    controls = np.empty((x.shape[0], 4))
    work = np.empty((x.shape[0], N_WORK, WORK_WIDTH))
    for i in prange(x.shape[0]):
        u = controls[i]
        for k in range(4):
            u[k] = task[i, T_CTRL_MID + k] + action[i, k] * task[i, T_CTRL_HALF + k]
        status = step_into(x[i], u, wind[i], prm[i], dt, n_sub, x_out[i], aux[i], work[i])
        _observe(x_out[i], aux[i], task[i], action[i], obs[i])
        r, dist = _reward(x_out[i], task[i], action[i], terms[i])
        reward[i] = r
        code[i] = _termination(x_out[i], aux[i], task[i], status, dist)


def _env_observe(x, aux, task, action, obs, terms, reward):
    """Observation and reward terms at the current state (used after a reset)."""
    for i in prange(x.shape[0]):
        _observe(x[i], aux[i], task[i], action[i], obs[i])
        r, _ = _reward(x[i], task[i], action[i], terms[i])
        reward[i] = r


# One source, two compilations of the step: serial for the single env (no thread start-up
# per step), parallel for the vector env. Without fastmath both give identical floating-point results.
env_step = njit(cache=True, error_model="numpy")(_env_step)
env_step_parallel = njit(cache=True, parallel=True, error_model="numpy")(_env_step)
env_observe = njit(cache=True, error_model="numpy")(_env_observe)


def make_task_row(
    kind: float,
    target_ned,
    heading: float,
    speed_mps: float,
    trim_attitude,
    trim_action,
    control_ranges: np.ndarray,
    scales=(2.0, 2.0, 0.1, 0.3, 0.3),
    weights=(0.4, 0.2, 0.2, 0.1, 0.1),
    max_attitude: float = math.radians(60.0),
    max_distance: float = 100.0,
    min_height: float = 1.0,
) -> np.ndarray:
    """Build one task row. ``scales``: position (m), velocity (m/s), attitude (rad), rates
    (rad/s), stick (normalized units); ``weights`` sum to 1."""
    w = np.asarray(weights, dtype=float)
    if not np.isclose(w.sum(), 1.0) or np.any(w < 0):
        raise ValueError(f"reward weights={tuple(weights)} must be non-negative and sum to 1")
    if np.any(np.asarray(scales, dtype=float) <= 0):
        raise ValueError(f"reward scales={tuple(scales)} must be positive")
    t = np.zeros(N_TASK)
    t[T_KIND] = kind
    t[T_XN:T_ZD + 1] = target_ned
    t[T_PSI] = heading
    t[T_SPEED] = speed_mps
    t[T_PHI0], t[T_THETA0] = trim_attitude
    t[T_A0:T_A0 + 4] = trim_action
    t[T_S_POS:T_S_CTRL + 1] = scales
    t[T_W_POS:T_W_CTRL + 1] = w
    t[T_MAX_ATT] = max_attitude
    t[T_MAX_DIST] = max_distance
    t[T_MIN_HEIGHT] = min_height
    t[T_CTRL_MID:T_CTRL_MID + 4] = control_ranges.mean(axis=1)
    t[T_CTRL_HALF:T_CTRL_HALF + 4] = 0.5 * (control_ranges[:, 1] - control_ranges[:, 0])
    return t


