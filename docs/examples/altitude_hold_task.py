"""A new heligym task in one file: hold the trim altitude, nothing else.

It touches neither the physics nor the step kernel: it declares its row, its compiled
observe / reward / terminate functions and how an episode starts, and the environment
composes it with the aircraft and the wind::

    import gymnasium as gym
    from heligym.envs import HeliEnv, register_task
    from altitude_hold_task import ALTITUDE_HOLD

    env = HeliEnv(task=ALTITUDE_HOLD)                 # or, once registered:
    register_task(ALTITUDE_HOLD, env_id="heligym/AltitudeHold-v0")
    env = gym.make("heligym/AltitudeHold-v0")         # single env
    venv = gym.make_vec("heligym/AltitudeHold-v0", num_envs=64, vectorization_mode="vector_entry_point")

Reward: ``exp(-(dz / scale)^2)`` in [0, 1] of the height error dz (m). Termination:
``band_exit`` when |dz| exceeds ``band_m``. Observation: height error / 10 and the vertical
body velocity / 10.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from heligym.envs import EpisodeStart, Task
from heligym.physics import conventions as cv

Z_TARGET, SCALE, BAND = 0, 1, 2  # the task row: target z (NED, m), reward scale (m), band (m)


@njit(cache=True)
def observe(x, aux, row, action, obs):
    obs[0] = (x[cv.ZD] - row[Z_TARGET]) / 10.0
    obs[1] = x[cv.W] / 10.0


@njit(cache=True)
def reward(x, aux, row, action, terms):
    dz = x[cv.ZD] - row[Z_TARGET]
    terms[0] = math.exp(-((dz / row[SCALE]) ** 2))
    return terms[0]


@njit(cache=True)
def terminate(x, aux, row):
    return 1 if abs(x[cv.ZD] - row[Z_TARGET]) > row[BAND] else 0


def start(ep: EpisodeStart) -> np.ndarray:
    return np.array([ep.state[cv.ZD], ep.options["scale_m"], ep.options["band_m"]])


ALTITUDE_HOLD = Task(
    name="altitude_hold", obs_names=("dz/10", "w/10"), obs_limit=100.0, reward_terms=("height",),
    termination_reasons=("band_exit",), row_size=3, target_fields=(("z", Z_TARGET),),
    observe=observe, reward=reward, terminate=terminate, start=start,
    options={"scale_m": 2.0, "band_m": 10.0}, env_defaults={"height_m": 30.0}, fixed_speed_kt=0.0,
    description="hold the trim altitude in hover",
)
