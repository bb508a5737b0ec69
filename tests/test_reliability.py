"""Reliability: property-based runs, extreme-flight sweeps, determinism across processes,
pickling into subprocess vector envs. (Soak runs: scripts/soak.py, marked slow here.)"""

from __future__ import annotations

import hashlib
import math
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import heligym
from heligym.physics import conventions as cv
from heligym.physics.dynamics import derivative

ROOT = Path(__file__).resolve().parents[1]
# the hypothesis profile of tests/conftest.py: 25 derandomized examples by default,
# HELIGYM_HYPOTHESIS_EXAMPLES=1000 the long random profile (documented in DEVELOPERS.md)
EXAMPLES = settings.default.max_examples
REASONS = {"ground_contact", "attitude_limit", "out_of_bounds", "nonfinite", "diverged"}


@given(
    seed=st.integers(0, 2**31 - 1),
    env_id=st.sampled_from(["heligym/Hover-v0", "heligym/ForwardFlight-v0", "heligym/GustRejection-v0"]),
    noise=st.floats(0.0, 2.0),
    mass=st.floats(0.85, 1.15),
    intensity=st.sampled_from([None, "light", "moderate", "severe"]),
    amplitude=st.floats(0.0, 1.0),
    inflow=st.sampled_from(["quasi-steady", "pitt-peters", "pitt-peters-total"]),
)
def test_random_actions_give_finite_bounded_steps_or_a_reason(seed, env_id, noise, mass, intensity, amplitude,
                                                               inflow):
    kw: dict = {"max_episode_seconds": 4.0, "mass_range": (mass, mass), "inflow": inflow,
                "reset_noise": {"velocity_mps": noise, "attitude_deg": 3 * noise, "rates_dps": 3 * noise}}
    if intensity is not None:
        kw["wind"] = {"turbulence": {"model": "von_karman" if seed % 2 else "dryden", "intensity": intensity}}
    env = gym.make(env_id, **kw)
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    trim_a = info["trim_action"]
    space = env.observation_space
    for _ in range(200):
        a = np.clip(trim_a + amplitude * rng.uniform(-1, 1, 4), -1, 1).astype(np.float32)
        obs, r, term, trunc, info = env.step(a)
        assert np.all(np.isfinite(obs)) and space.contains(obs)
        assert 0.0 <= r <= 1.0
        assert all(math.isfinite(v) for v in info["state"].values())
        if term:
            assert info["termination_reason"] in REASONS
            break
        if trunc:
            break


def test_diverging_state_ends_the_episode_with_a_reason():
    env = gym.make("heligym/Hover-v0").unwrapped
    env.reset(seed=0)
    env.sim.x[0, cv.U] = 400.0  # beyond any helicopter's speed: the kernel reports divergence
    obs, r, term, trunc, info = env.step(np.zeros(4, np.float32))
    assert term and info["termination_reason"] == "diverged"
    assert np.all(np.isfinite(obs)) and 0.0 <= r <= 1.0
    env.reset(seed=0)
    env.sim.x[0, cv.W] = np.nan  # a non-finite state injected from outside
    obs, r, term, trunc, info = env.step(np.zeros(4, np.float32))
    assert term and info["termination_reason"] == "nonfinite"
    assert np.all(np.isfinite(obs))


def _forces(t, x):
    dx = np.empty(cv.N_STATE)
    aux = np.empty(cv.N_AUX)
    derivative(x, t.control_vector, t.wind, t.params, dx, aux)
    # with dynamic inflow (a Pitt-Peters trim's params) the inflow rates too
    return np.concatenate([dx[:6], aux[[cv.A_THRUST, cv.A_POWER, cv.A_LAMBDA0]], dx[cv.LAM0:cv.LAM1C + 1]])


def _assert_continuous(values: np.ndarray, refine):
    """Finite everywhere; the largest step shrinks when refined (no jump)."""
    assert np.all(np.isfinite(values))
    d = np.abs(np.diff(values, axis=0))
    scale = np.maximum(np.abs(values).max(axis=0), 1e-9)
    worst = np.unravel_index(np.argmax(d / scale), d.shape)
    fine = refine(worst[0])
    d_fine = np.abs(np.diff(fine[:, worst[1]])).max()
    assert d_fine < 0.5 * d[worst] or d[worst] < 1e-6 * scale[worst[1]]


@pytest.mark.parametrize("direction_deg", [0.0, 90.0, 180.0, 270.0])
def test_forces_finite_and_continuous_in_all_flight_directions(bo105, direction_deg):
    # sideward and rearward flight: sweep speed along a direction at the hover controls
    t = heligym.trim(bo105, speed_kt=0.0)
    c, s = math.cos(math.radians(direction_deg)), math.sin(math.radians(direction_deg))

    def at(v):
        x = t.state.copy()
        x[cv.U], x[cv.V] = v * c, v * s
        return _forces(t, x)

    speeds = np.linspace(0.0, 40.0, 401)
    vals = np.array([at(v) for v in speeds])
    _assert_continuous(vals, lambda i: np.array([at(v) for v in np.linspace(speeds[i], speeds[i + 1], 9)]))


@pytest.mark.parametrize("inflow", ["quasi-steady", "pitt-peters", "pitt-peters-total"])
def test_vertical_descent_through_the_vortex_ring_is_finite_and_continuous(bo105, inflow):
    t = heligym.trim(bo105, speed_kt=0.0, inflow=inflow)

    def at(w):
        x = t.state.copy()
        x[cv.W] = w
        return _forces(t, x)

    descent = np.linspace(-10.0, 40.0, 1001)  # climb 10 m/s to descent 40 m/s (about 3.7 v_h)
    vals = np.array([at(w) for w in descent])
    _assert_continuous(vals, lambda i: np.array([at(w) for w in np.linspace(descent[i], descent[i + 1], 9)]))


@pytest.mark.parametrize("kw", [dict(speed_kt=150.0), dict(speed_kt=0.0, altitude_m=3000.0),
                                dict(speed_kt=60.0, altitude_m=4000.0), dict(speed_kt=60.0, climb_rate_mps=-8.0)])
def test_extreme_legal_trims_converge(bo105, kw):
    t = heligym.trim(bo105, **kw)
    assert t.converged and np.all(np.isfinite(t.state))


def _trajectory_digest() -> str:
    env = gym.make("heligym/GustRejection-v0", max_episode_seconds=3.0)
    obs, info = env.reset(seed=7)
    trim_a = info["trim_action"]
    h = hashlib.sha256(obs.tobytes())
    rng = np.random.default_rng(7)
    for _ in range(150):
        obs, r, term, trunc, info = env.step((trim_a + rng.uniform(-0.05, 0.05, 4)).astype(np.float32))
        h.update(obs.tobytes())
        if term or trunc:
            break
    return h.hexdigest()


def test_bit_identical_across_processes():
    here = _trajectory_digest()
    code = (f"import sys; sys.path.insert(0, {str(ROOT)!r}); import tests.test_reliability as t; "
            "print(t._trajectory_digest())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip().splitlines()[-1] == here


@pytest.fixture(scope="module")
def trim_hover() -> np.ndarray:
    """Hover-v0's trim action (seed 0)."""
    return gym.make("heligym/Hover-v0").unwrapped.reset(seed=0)[1]["trim_action"]


@pytest.mark.slow  # 5-15 s on 2 cores (Ray, subprocesses, own kernel, long run): README command < 5 min
def test_subproc_vec_env_runs_pickled_envs(trim_hover):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import SubprocVecEnv

    def make(i):
        def thunk():
            import heligym  # noqa: F401  (registers the ids in the spawned process)

            return gym.make("heligym/Hover-v0", max_episode_seconds=1.0)

        return thunk

    venv = SubprocVecEnv([make(i) for i in range(2)], start_method="spawn")
    try:
        venv.seed(0)
        obs = venv.reset()
        for _ in range(60):
            obs, rew, done, infos = venv.step(np.tile(trim_hover, (2, 1)))
            assert np.all(np.isfinite(obs))
    finally:
        venv.close()


def _soak():
    import importlib.util

    spec = importlib.util.spec_from_file_location("soak", ROOT / "scripts" / "soak.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.soak


@pytest.mark.slow  # 11-13 s of episodes; the fast set stays under 5 minutes
def test_short_soak_has_no_nan_and_terminates_with_reasons():
    r = _soak()(steps=60_000, num_envs=200, seed=1)
    assert r["nan_or_out_of_bounds"] == 0
    assert set(r["terminations"]) <= REASONS and sum(r["terminations"].values()) > 0


@pytest.mark.slow
def test_soak_ten_million_steps():
    r = _soak()(steps=10_000_000, num_envs=1024, seed=0)
    assert r["nan_or_out_of_bounds"] == 0
    assert set(r["terminations"]) <= REASONS


@settings(max_examples=max(1, EXAMPLES // 2))
@given(inertia=st.floats(0.8, 1.2), hub_x=st.floats(-0.2, 0.1), tail_area=st.floats(0.5, 1.5),
       kbeta=st.floats(0.7, 1.3), speed=st.sampled_from([0.0, 40.0, 100.0]))
def test_perturbed_aircraft_trim_and_fly_finite(bo105, inertia, hub_x, tail_area, kbeta, speed):
    ac = bo105.replace(**{
        "mass.Iyy_kg_m2": bo105["mass"]["Iyy_kg_m2"] * inertia,
        "mass.Ixx_kg_m2": bo105["mass"]["Ixx_kg_m2"] * inertia,
        "main_rotor.hub_position_m": [hub_x, 0.0, -1.48],
        "tailplane.area_m2": bo105["tailplane"]["area_m2"] * tail_area,
        "main_rotor.hub_stiffness_Nm_per_rad": bo105["main_rotor"]["hub_stiffness_Nm_per_rad"] * kbeta,
    })
    t = heligym.trim(ac, speed_kt=speed)
    assert t.converged
    env_id = "heligym/Hover-v0" if speed == 0 else "heligym/ForwardFlight-v0"
    env = gym.make(env_id, aircraft=ac, max_episode_seconds=1.0, **({} if speed == 0 else {"speed_kt": speed}))
    obs, info = env.reset(seed=0)
    for _ in range(50):
        obs, r, term, trunc, info = env.step(env.unwrapped.sim.trim_actions[0])
        assert np.all(np.isfinite(obs)) and 0 <= r <= 1
        if term or trunc:
            break


def test_rendering_does_not_change_the_trajectory():
    pytest.importorskip("pygame")
    a = gym.make("heligym/GustRejection-v0", max_episode_seconds=1.0)
    b = gym.make("heligym/GustRejection-v0", max_episode_seconds=1.0, render_mode="rgb_array")
    oa, ia = a.reset(seed=5)
    ob, ib = b.reset(seed=5)
    assert np.array_equal(oa, ob)
    for _ in range(30):
        b.render()
        ra, rb = a.step(ia["trim_action"]), b.step(ib["trim_action"])
        assert np.array_equal(ra[0], rb[0]) and ra[1] == rb[1]
    b.close()


def test_saved_sb3_model_round_trips_exactly(tmp_path):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    from agents.sb3_vec import HeligymSB3VecEnv

    venv = HeligymSB3VecEnv("heligym/Hover-v0", num_envs=2, seed=0, max_episode_seconds=1.0)
    model = PPO("MlpPolicy", venv, n_steps=16, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.learn(64)
    model.save(tmp_path / "m.zip")
    loaded = PPO.load(tmp_path / "m.zip", device="cpu")
    obs = venv.reset()
    assert np.array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
