"""The waypoint course (``heligym/Waypoint-v0``, not an ADS-33 MTE): a seeded sequence of 3-D
waypoints with speed and heading targets, with a completion bonus (docs/mte.md)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ...physics import conventions as cv
from ...physics.units import KT_TO_MPS
from ..config import finite
from ..task import EpisodeStart, Task
from ..tracking import gauss_score as _gauss
from ..tracking import rate_magnitude as _rate
from .common import (
    BASE_OBS_NAMES,
    C_DT,
    C_PSI,
    C_SPEED,
    C_XN,
    C_YE,
    C_ZD,
    COMMON_OPTIONS,
    COMMON_REASONS,
    COMMON_TARGET_FIELDS,
    NOT_DONE,
    OBS_LIMIT,
    _base_observe,
    _checker,
    _clip_obs,
    _common_row,
    _common_terminate,
    _errors,
    _tick,
    _wrap,
    episode_rng,
)

# Waypoint course: not an ADS-33 MTE; every number is a design choice [ASSUMED].
WAYPOINT_COUNT = 3                      # [ASSUMED]
WAYPOINT_MAX = 8                        # row capacity
WAYPOINT_CAPTURE_M = 10.0               # [ASSUMED] capture radius
WAYPOINT_LEG_M = (80.0, 160.0)          # [ASSUMED] leg length range
WAYPOINT_TURN_DEG = 90.0                # [ASSUMED] course change per leg within +-
WAYPOINT_FIRST_TURN_DEG = 60.0          # [ASSUMED] first leg within +- of the start heading
WAYPOINT_CLIMB_M = 10.0                 # [ASSUMED] height change per leg within +-
WAYPOINT_HEIGHT_M = (15.0, 60.0)        # [ASSUMED] waypoint heights above ground kept within
WAYPOINT_SPEED_KT = (10.0, 30.0)        # [ASSUMED] leg speed range

# fmt: off
W_N = 17                    # number of waypoints
W_IDX = 18                  # [memory] index of the current waypoint (W_N: course complete)
W_CAP = 19                  # capture radius, m
W_S = 20                    # reward scales (4): track m, speed m/s, heading rad, rates rad/s
W_W = 24                    # reward weights (5): progress, track, speed, heading, rates
W_TIME = 29                 # [memory] time, s
W_PREV = 30                 # [memory] leg start (previous waypoint or start point), NED m (3 slots)
W_TOGO = 33                 # [memory] 3-D distance to the current waypoint, m
W_TABLE = 34                # waypoints: WAYPOINT_MAX x (n, e, d m, heading rad, speed m/s), as slots 0-4
W_BONUS_S = W_TABLE + 5 * WAYPOINT_MAX  # completion bonus: the best step reward (1) for each step left to this time, s
N_WAYPOINT = W_BONUS_S + 1
# fmt: on
WAYPOINT_TERMS = ("progress", "track", "speed", "heading", "rates")
WAYPOINT_REASONS = COMMON_REASONS + ("waypoint_missed", "course_complete")
MISSED, COMPLETE = 4, 5
# the next leg as seen from the current one (turn anticipation; the last waypoint: no turn, the
# current leg's speed): the course change at the current waypoint, and the next leg's speed
WAYPOINT_OBS_NAMES = BASE_OBS_NAMES + ("to_go/100", "progress", "sin_next_turn", "cos_next_turn", "next_speed/10")


@njit(cache=True, error_model="numpy")
def _set_waypoint(row, k):
    """Make waypoint ``k`` the current target (slots 0-4)."""
    for j in range(5):
        row[C_XN + j] = row[W_TABLE + 5 * k + j]


@njit(cache=True, error_model="numpy")
def _togo(x, row):
    return math.sqrt((x[cv.XN] - row[C_XN]) ** 2 + (x[cv.YE] - row[C_YE]) ** 2 + (x[cv.ZD] - row[C_ZD]) ** 2)


@njit(cache=True, error_model="numpy")
def _waypoint_advance(x, row):
    row[W_TIME] = _tick(row)
    n = int(row[W_N])
    k = int(row[W_IDX])
    if k < n and _togo(x, row) <= row[W_CAP]:  # captured: the next leg starts here
        for j in range(3):
            row[W_PREV + j] = row[C_XN + j]
        k += 1
        row[W_IDX] = k
        if k < n:
            _set_waypoint(row, k)
    row[W_TOGO] = _togo(x, row)


@njit(cache=True, error_model="numpy")
def waypoint_progress(x, row):
    """(captured + fraction of the current leg flown) / number of waypoints, in [0, 1]."""
    n = row[W_N]
    k = row[W_IDX]
    if k >= n:
        return 1.0
    leg = math.sqrt((row[C_XN] - row[W_PREV]) ** 2 + (row[C_YE] - row[W_PREV + 1]) ** 2
                    + (row[C_ZD] - row[W_PREV + 2]) ** 2)
    frac = min(max(1.0 - _togo(x, row) / max(leg, 1e-9), 0.0), 1.0)
    return (k + frac) / n if math.isfinite(frac) else k / n


@njit(cache=True, error_model="numpy")
def waypoint_observe(x, aux, row, action, obs):
    """Tracking observation of the current waypoint (its leg heading and speed), plus distance
    to go, progress and the next leg (the turn at the current waypoint, sin and cos, and the
    next leg's speed); advances the memory (capture)."""
    _waypoint_advance(x, row)
    _base_observe(x, aux, row, action, obs)
    obs[23] = row[W_TOGO] / 100.0
    obs[24] = waypoint_progress(x, row)
    k = int(row[W_IDX])
    turn, speed = 0.0, row[C_SPEED]
    if k + 1 < int(row[W_N]):
        nxt = W_TABLE + 5 * (k + 1)
        turn = row[nxt + 3] - row[C_PSI]
        speed = row[nxt + 4]
    obs[25] = math.sin(turn)
    obs[26] = math.cos(turn)
    obs[27] = speed / 10.0
    _clip_obs(obs)


@njit(cache=True, error_model="numpy")
def waypoint_complete_bonus(row):
    """The reward added on the step the last waypoint is captured (the episode ends
    ``course_complete``): 1, the largest step reward, for every agent step left to
    ``complete_bonus_s``, ``max(complete_bonus_s - t, 0) / dt``; 0 before."""
    if row[W_IDX] < row[W_N]:
        return 0.0
    return max(row[W_BONUS_S] - row[W_TIME], 0.0) / row[C_DT]


@njit(cache=True, error_model="numpy")
def waypoint_reward(x, aux, row, action, terms):
    """Weighted sum of the progress, track, speed, heading and rate terms (in [0, 1]), plus on
    the completing step ``waypoint_complete_bonus`` (so finishing the course scores at least
    what any flight to the time limit short of the last waypoint can)."""
    _, cross, down, va, _, _ = _errors(x, row)
    terms[0] = waypoint_progress(x, row)
    terms[1] = _gauss(math.sqrt(cross * cross + down * down), row[W_S])
    terms[2] = _gauss(va - row[C_SPEED], row[W_S + 1])
    terms[3] = _gauss(_wrap(x[cv.PSI] - row[C_PSI]), row[W_S + 2])
    terms[4] = _gauss(_rate(x), row[W_S + 3])
    r = 0.0
    for i in range(5):
        r += row[W_W + i] * terms[i]
    return r + waypoint_complete_bonus(row)


@njit(cache=True, error_model="numpy")
def waypoint_terminate(x, aux, row):
    if row[W_IDX] >= row[W_N]:
        return COMPLETE
    along, _, _, _, _, _ = _errors(x, row)
    code = _common_terminate(x, aux, row, _togo(x, row))
    if code != NOT_DONE:
        return code
    if along > row[W_CAP]:  # past the waypoint's plane (across its leg) without capturing it
        return MISSED
    return NOT_DONE


WAYPOINT_OPTIONS = dict(COMMON_OPTIONS, **{
    "n_waypoints": WAYPOINT_COUNT,
    "course_seed": 0,
    "capture_radius_m": WAYPOINT_CAPTURE_M,
    "max_distance_m": 300.0,
    "complete_bonus_s": 90.0,   # course complete: 1 per step left to this time (the registry's episode length)
    "reward_scales": (5.0, 3.0, math.radians(20.0), 0.3),   # shaping scales
    "reward_weights": (0.3, 0.25, 0.2, 0.15, 0.1),
})


def _check_waypoint(opts: dict) -> dict:
    out = _checker(4, 5, positive=("capture_radius_m", "max_distance_m"), ints=("n_waypoints", "course_seed"))(opts)
    out["complete_bonus_s"] = finite("complete_bonus_s", opts["complete_bonus_s"], nonneg=True)
    if not 1 <= out["n_waypoints"] <= WAYPOINT_MAX:
        raise ValueError(f"n_waypoints={out['n_waypoints']!r} must be 1 to {WAYPOINT_MAX}")
    return out


def waypoint_course(rng: np.random.Generator, n: int, start_ned: np.ndarray, heading: float,
                    ground_z: float = 0.0) -> np.ndarray:
    """(n, 5) waypoints (north, east, down m, heading rad, speed m/s) of a random course from
    ``start_ned`` at ``heading``; the heading target of a waypoint is the course of its leg."""
    out = np.zeros((n, 5))
    p = np.asarray(start_ned, dtype=float).copy()
    course = heading + math.radians(rng.uniform(-WAYPOINT_FIRST_TURN_DEG, WAYPOINT_FIRST_TURN_DEG))
    for k in range(n):
        if k:
            course += math.radians(rng.uniform(-WAYPOINT_TURN_DEG, WAYPOINT_TURN_DEG))
        leg = rng.uniform(*WAYPOINT_LEG_M)
        height = min(max(-(p[2] - ground_z) + rng.uniform(-WAYPOINT_CLIMB_M, WAYPOINT_CLIMB_M),
                         WAYPOINT_HEIGHT_M[0]), WAYPOINT_HEIGHT_M[1])
        p = np.array([p[0] + leg * math.cos(course), p[1] + leg * math.sin(course), ground_z - height])
        course = math.atan2(math.sin(course), math.cos(course))
        out[k] = (p[0], p[1], p[2], course, rng.uniform(*WAYPOINT_SPEED_KT) * KT_TO_MPS)
    return out


def waypoint_start(ep: EpisodeStart) -> np.ndarray:
    """A course of ``n_waypoints`` from the start (drawn from the start's rng if it has one,
    otherwise from ``course_seed``); waypoint 0 is the first target."""
    o = ep.options
    rng = episode_rng(ep)
    if rng is None:
        rng = np.random.default_rng(o["course_seed"])
    row = _common_row(ep, N_WAYPOINT)
    n = o["n_waypoints"]
    table = waypoint_course(rng, n, ep.state[cv.XN:cv.ZD + 1], float(ep.trim.state[cv.PSI]))
    row[W_TABLE:W_TABLE + 5 * n] = table.ravel()
    row[W_N] = n
    row[W_CAP] = o["capture_radius_m"]
    row[W_S:W_S + 4] = o["reward_scales"]
    row[W_W:W_W + 5] = o["reward_weights"]
    row[W_PREV:W_PREV + 3] = ep.state[cv.XN:cv.ZD + 1]
    row[W_BONUS_S] = o["complete_bonus_s"]
    row[C_XN:C_XN + 5] = table[0]
    return row


WAYPOINT = Task(
    name="waypoint", obs_names=WAYPOINT_OBS_NAMES, obs_limit=OBS_LIMIT, reward_terms=WAYPOINT_TERMS,
    termination_reasons=WAYPOINT_REASONS, row_size=N_WAYPOINT,
    target_fields=COMMON_TARGET_FIELDS + (("time_s", W_TIME), ("waypoint_index", W_IDX), ("n_waypoints", W_N),
                                          ("to_go_m", W_TOGO)),
    observe=waypoint_observe, reward=waypoint_reward, terminate=waypoint_terminate, start=waypoint_start,
    options=WAYPOINT_OPTIONS, check_options=_check_waypoint, env_defaults={"height_m": 30.0}, fixed_speed_kt=0.0,
    description="fly a course of 3-D waypoints with speed and heading targets from a hover",
    env_name="Waypoint-v0", attributes={"hold_along_track": "never", "mte": None},
)
