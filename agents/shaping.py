"""Potential-based reward shaping for training (Ng, Harada and Russell, "Policy invariance under
reward transformations", ICML 1999). The training env's reward becomes

    r' = r + Phi(s') - Phi(s)

with ``Phi`` a function of the observation. Over an episode the added terms telescope to
``Phi(s_T) - Phi(s_0)``: they pay for reaching a state, never for a way of getting there.
At an episode's end ``Phi(s')`` is that of the final observation (not of the next episode's
first), so ending an episode earns no shaping of its own.

The theorem's invariance holds for shaping with the learner's own discount; ``agents.train``
uses 1. With 0.995, a negative potential pays ``(1 - gamma) |Phi|`` per step for standing still
far from the pad (0.3 per step at 60 units), and PPO learned to fly away from it.

The shaping gives a gradient where the env's reward has none:
- Landing-v0: the pad term is a 50 m Gaussian, flat at the approach's start. A hover over the
  pad scores within 3 % of a landing on it.
- Waypoint-v0: holding the first leg's line scores the track, heading and rate terms.

Only the training env is shaped; evaluation, the benchmark table and ``eval`` use the env's
own reward.

``POTENTIALS[name](obs)``: (N, n_obs) observations -> (N,) potentials (dimensionless, in units
of the env's reward per step).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

# Landing-v0 observation slots (heligym.envs.autorotation.observe): height above ground / 100,
# pad ahead / 100, pad to the right / 100 (m)
_LANDING_HEIGHT, _LANDING_PAD_FWD, _LANDING_PAD_RIGHT = 12, 20, 21
LANDING_PAD_SCALE_M = 10.0     # [ASSUMED] one unit of potential per 10 m of distance to the pad
LANDING_HEIGHT_SCALE_M = 5.0   # [ASSUMED] one unit per 5 m of height (the descent counts double)


def landing_pad_potential(obs: np.ndarray) -> np.ndarray:
    """``-(horizontal distance to the pad / 10 m + height above ground / 5 m)``, (N,)."""
    o = np.asarray(obs, dtype=np.float64)
    d = 100.0 * np.hypot(o[:, _LANDING_PAD_FWD], o[:, _LANDING_PAD_RIGHT])
    h = 100.0 * np.maximum(o[:, _LANDING_HEIGHT], 0.0)
    return -(d / LANDING_PAD_SCALE_M + h / LANDING_HEIGHT_SCALE_M)


# Waypoint-v0 observation slot (heligym.envs.mte.waypoint.waypoint_observe): the course's progress
# in [0, 1], (waypoints captured + fraction of the current leg flown) / number of waypoints
_WAYPOINT_PROGRESS = 24
WAYPOINT_PROGRESS_GAIN = 300.0  # [ASSUMED] a 3-leg course of about 120 m legs flown at 15 m/s (50 Hz) gains
                                # about 0.25 per step, the size of the env's track or speed term


def waypoint_progress_potential(obs: np.ndarray) -> np.ndarray:
    """``300 * progress`` (the observation's course progress), (N,). Without it PPO found the
    env's loophole: holding the start point on the first leg's line earns the track, heading
    and rate terms (about 0.5 per step, 2169 in 90 s, 0 of 3 waypoints at 3M steps) while the
    course's reward (progress 0.3, the completion bonus) lies beyond the first 10 m capture."""
    return WAYPOINT_PROGRESS_GAIN * np.asarray(obs, dtype=np.float64)[:, _WAYPOINT_PROGRESS]


POTENTIALS: dict[str, Callable[[np.ndarray], np.ndarray]] = {"landing_pad": landing_pad_potential,
                                                             "waypoint_progress": waypoint_progress_potential}
# the env ids a potential reads the observation of
POTENTIAL_ENVS: dict[str, tuple[str, ...]] = {"landing_pad": ("heligym/Landing-v0",),
                                              "waypoint_progress": ("heligym/Waypoint-v0",)}


def potential(name: str, env_id: str) -> Callable[[np.ndarray], np.ndarray]:
    """The potential ``name`` for ``env_id``; ValueError naming the key for an unknown name or an
    env whose observation it does not read."""
    if name not in POTENTIALS:
        raise ValueError(f"reward_shaping={name!r}: known potentials are {sorted(POTENTIALS)}")
    if env_id not in POTENTIAL_ENVS[name]:
        raise ValueError(f"reward_shaping={name!r} reads the observation of {POTENTIAL_ENVS[name]}, not {env_id!r}")
    return POTENTIALS[name]
