"""The sensor model (heligym/envs/sensors.py, docs/sensors.md): noise statistics, bias random
walk, latency, sample-and-hold, quantization, seeding, and the single and vector wrappers."""

from __future__ import annotations

import dataclasses
import math

import gymnasium as gym
import numpy as np
import pytest

import heligym  # noqa: F401  (registers the environments)
from heligym.envs import HeliEnv, HeliVectorEnv
from heligym.envs.sensors import (
    KINDS,
    SENSOR_PRESETS,
    SensorConfig,
    SensorModel,
    SensorVectorWrapper,
    SensorWrapper,
    make_sensor_config,
    obs_kind,
    sensor_rng,
)
from heligym.envs.tracking import OBS_NAMES

HZ = 50
DT = 1.0 / HZ
KW = dict(reset_noise={"velocity_mps": 0.5, "attitude_deg": 2.0, "rates_dps": 2.0})  # the env's rng matters
RATE = [OBS_NAMES.index(n) for n in ("p", "q", "r")]
POS = [OBS_NAMES.index(n) for n in ("dx_fwd/10", "dx_right/10", "dz_down/10")]
VEL = [i for i, n in enumerate(OBS_NAMES) if obs_kind(n, OBS_NAMES) == "velocity"]


def actions(steps: int, seed: int = 7) -> np.ndarray:
    """Sticks near the hover trim with a random walk on top, so every observation moves."""
    trim = HeliEnv(**KW).reset(seed=0)[1]["trim_action"]
    walk = np.cumsum(np.random.default_rng(seed).normal(0, 0.01, (steps, 4)), axis=0)
    return (trim + np.clip(walk, -0.1, 0.1)).astype(np.float32)


def rollout(env, seed: int, acts: np.ndarray):
    """Observations (steps + 1, n), rewards and info["state"] rows of one episode."""
    obs, info = env.reset(seed=seed)
    out, rew, states = [obs], [], [list(info["state"].values())]
    for a in acts:
        obs, r, term, trunc, info = env.step(a)
        out.append(obs)
        rew.append(r)
        states.append(list(info["state"].values()))
        assert not (term or trunc)
    return np.array(out), np.array(rew), np.array(states)


def model(cfg: dict, names=("p",), hz: float = HZ, seed: int = 0) -> SensorModel:
    m = SensorModel(cfg, names, hz)
    m.reset(sensor_rng(seed))
    return m


# ------------------------------------------------------------------------------- statistics
def test_white_noise_mean_and_variance_match_the_configuration():
    """Sample mean within 4 sigma/sqrt(N) of 0 and sample variance within 4 sigma^2 sqrt(2/(N-1))
    of sigma^2, N = 20000, for a rate (sigma 0.01 rad/s, unscaled) and a velocity observation
    "u/10" (sigma 0.2 m/s in SI: the error of u/10 is 0.02)."""
    n = 20000
    m = model({"rate_noise_radps": 0.01, "velocity_noise_mps": 0.2}, names=("p", "u/10"))
    true = np.array([0.3, -1.2])
    err = np.array([m.apply(true) for _ in range(n)]) - true
    err[:, 1] *= 10.0  # back to SI, m/s
    for col, sigma in ((0, 0.01), (1, 0.2)):
        e = err[:, col]
        assert abs(e.mean()) < 4 * sigma / math.sqrt(n)
        assert abs(e.var(ddof=1) - sigma**2) < 4 * sigma**2 * math.sqrt(2 / (n - 1))
    assert abs(np.corrcoef(err[:-1, 0], err[1:, 0])[0, 1]) < 4 / math.sqrt(n)  # white: no lag-1 correlation


def test_bias_random_walk_increments_and_linear_variance_growth():
    """Bias walk sigma_rw = 0.05 rad/s/sqrt(s), dt = 0.02 s, 2000 channels x 100 steps, no turn-on
    bias: the step increments have variance sigma_rw^2 dt (within 4 estimator sigmas, N = 198000),
    Var(b_k) = k sigma_rw^2 dt at k = 10, 25, 50, 99 (linear in time) and Cov(b_25, b_99) =
    25 sigma_rw^2 dt (the autocovariance of a random walk, min(j, k) sigma^2 dt), each within
    4 estimator sigmas."""
    s, n_ch, steps = 0.05, 2000, 100
    m = model({"rate_bias_walk_radps_per_sqrt_s": s}, names=("p",) * n_ch)
    b = np.array([m.apply(np.zeros(n_ch)) for _ in range(steps)])  # b[k] = bias in sample k
    q = s * s * DT
    inc = np.diff(b, axis=0).ravel()
    assert abs(inc.var() - q) < 4 * q * math.sqrt(2 / inc.size)
    assert np.all(b[0] == 0.0)
    for k in (10, 25, 50, 99):
        assert abs(b[k].var() - k * q) < 4 * k * q * math.sqrt(2 / n_ch)
    cov = np.mean(b[25] * b[99])
    sd = math.sqrt((25 * q * 99 * q + (25 * q) ** 2) / n_ch)
    assert abs(cov - 25 * q) < 4 * sd


def test_turn_on_bias_is_drawn_at_each_reset_and_reported():
    """Turn-on bias sigma 0.02 rad/s over 4000 channels: the sample std within 4 estimator
    sigmas of 0.02, constant over the episode without a walk, redrawn by reset(), and equal to
    info()["bias"]."""
    n_ch = 4000
    assert obs_kind("p_0") is None  # "p_0" is not a rate name ...
    m = SensorModel({"rate_bias_radps": 0.02}, tuple(f"p_{i}" for i in range(n_ch)), HZ,
                    kinds={f"p_{i}": "rate" for i in range(n_ch)})  # ... unless the kinds say so
    m.reset(sensor_rng(3))
    b0 = m.apply(np.zeros(n_ch))
    assert abs(b0.std() - 0.02) < 4 * 0.02 / math.sqrt(2 * n_ch)
    assert np.array_equal(m.apply(np.zeros(n_ch)), b0)
    assert np.array_equal(np.array(list(m.info()["bias"].values())), b0)
    m.reset(sensor_rng(4))
    assert not np.array_equal(m.apply(np.zeros(n_ch)), b0)


def test_quantization_error_is_bounded_by_half_the_resolution():
    """Resolution 0.05 m/s on "u/10" and 0.01 rad on the roll angle of (sin_phi, cos_phi), 5000
    random values: |error| <= 0.025 m/s (SI) and 0.005 rad, the sensed values are whole
    multiples of the resolution, and the largest error exceeds 0.9 x half the resolution."""
    m = model({"velocity_resolution_mps": 0.05, "attitude_resolution_rad": 0.01},
              names=("u/10", "sin_phi", "cos_phi"))
    rng = np.random.default_rng(1)
    u = rng.uniform(-30, 30, 5000)
    phi = rng.uniform(-1.5, 1.5, 5000)
    out = np.array([m.apply(np.array([ui / 10, math.sin(p), math.cos(p)])) for ui, p in zip(u, phi)])
    e_u = out[:, 0] * 10 - u
    sensed_phi = np.arctan2(out[:, 1], out[:, 2])
    e_phi = sensed_phi - phi
    assert np.max(np.abs(e_u)) <= 0.025 + 1e-12 and np.max(np.abs(e_u)) > 0.9 * 0.025
    assert np.max(np.abs(e_phi)) <= 0.005 + 1e-12 and np.max(np.abs(e_phi)) > 0.9 * 0.005
    assert np.allclose(out[:, 0] * 10 / 0.05, np.round(out[:, 0] * 10 / 0.05), atol=1e-9)
    assert np.allclose(sensed_phi / 0.01, np.round(sensed_phi / 0.01), atol=1e-9)
    assert np.allclose(out[:, 1] ** 2 + out[:, 2] ** 2, 1.0)  # the pair stays a sine and a cosine


def test_attitude_noise_is_added_to_the_angle_of_a_sin_cos_pair():
    """Attitude noise 0.01 rad on (sin_theta, cos_theta) around theta = 0.3, N = 20000: the
    angle error atan2(sin, cos) - theta has mean within 4 sigma/sqrt(N) of 0 and variance within
    4 sigma^2 sqrt(2/(N-1)) of 1e-4."""
    n, sigma, th = 20000, 0.01, 0.3
    m = model({"attitude_noise_rad": sigma}, names=("sin_theta", "cos_theta"))
    out = np.array([m.apply(np.array([math.sin(th), math.cos(th)])) for _ in range(n)])
    e = np.arctan2(out[:, 0], out[:, 1]) - th
    assert abs(e.mean()) < 4 * sigma / math.sqrt(n)
    assert abs(e.var(ddof=1) - sigma**2) < 4 * sigma**2 * math.sqrt(2 / (n - 1))


# ------------------------------------------------------------------------- timing in the env
def test_latency_shifts_the_observation_by_exactly_k_steps():
    """rate_latency_s = 0.06 at 50 Hz is d = 3 steps: the sensed p, q, r at step k equal the ideal
    ones at step k - 3 (and the reset value for k < 3), bit for bit over 60 steps; the other 20
    channels are the ideal ones."""
    acts = actions(60)
    ideal, _, _ = rollout(HeliEnv(**KW), 5, acts)
    env = SensorWrapper(HeliEnv(**KW), {"rate_latency_s": 0.06})
    assert env.sensor.latency_steps[RATE].tolist() == [3, 3, 3]
    sensed, _, _ = rollout(env, 5, acts)
    assert np.array_equal(sensed[3:, RATE], ideal[:-3, RATE])
    assert np.array_equal(sensed[:3, RATE], np.repeat(ideal[:1, RATE], 3, axis=0))
    other = [i for i in range(len(OBS_NAMES)) if i not in RATE]
    assert np.array_equal(sensed[:, other], ideal[:, other])
    assert not np.array_equal(ideal[3:, RATE], ideal[:-3, RATE])  # the signal moves: the shift is seen


def test_sample_and_hold_holds_exactly_m_steps_and_composes_with_latency():
    """position_update_hz = 10 at 50 Hz: m = 5, the position at step k is the ideal one at
    5 floor(k/5); velocity at 10 Hz with 0.04 s latency (d = 2): the ideal value at
    5 floor((k-2)/5) (reset value for k < 2); 61 steps, bit for bit."""
    acts = actions(60)
    ideal, _, _ = rollout(HeliEnv(**KW), 5, acts)
    env = SensorWrapper(HeliEnv(**KW), {"position_update_hz": 10.0, "velocity_update_hz": 10.0,
                                        "velocity_latency_s": 0.04})
    sensed, _, _ = rollout(env, 5, acts)
    k = np.arange(len(ideal))
    assert np.array_equal(sensed[:, POS], ideal[5 * (k // 5)][:, POS])
    j = np.where(k >= 2, 5 * ((k - 2) // 5), 0)
    assert np.array_equal(sensed[:, VEL], ideal[j][:, VEL])
    runs = np.diff(np.flatnonzero(np.diff(sensed[:, POS[0]]) != 0))
    assert set(runs.tolist()) == {5}  # the held value changes every 5 steps, never in between


# --------------------------------------------------------------------------- env-level checks
def test_ideal_is_bit_identical_to_the_bare_env():
    """"ideal" (and an empty dict): observations, rewards and info["state"] of 80 steps equal the
    bare env's bit for bit."""
    acts = actions(80)
    bare = rollout(HeliEnv(**KW), 9, acts)
    for spec in ("ideal", {}, None):
        wrapped = rollout(SensorWrapper(HeliEnv(**KW), spec), 9, acts)
        for a, b in zip(bare, wrapped):
            assert np.array_equal(a, b)


def test_noisy_sensors_leave_the_true_trajectory_unchanged():
    """"degraded": rewards and every info["state"] entry over 80 steps equal the bare env's for
    the same seed and actions (the sensor stream is separate from the env's), while the
    observations differ."""
    acts = actions(80)
    o0, r0, s0 = rollout(HeliEnv(**KW), 9, acts)
    o1, r1, s1 = rollout(SensorWrapper(HeliEnv(**KW), "degraded"), 9, acts)
    assert np.array_equal(r0, r1) and np.array_equal(s0, s1)
    assert not np.array_equal(o0, o1)


def test_same_seed_same_noisy_observations_different_seed_differs():
    """"imu-gps": two wrapped envs seeded 11 give identical observations over 60 steps (and over
    a second, unseeded episode); seed 12 differs in the sensed channels."""
    acts = actions(60)
    a_env, b_env = SensorWrapper(HeliEnv(**KW), "imu-gps"), SensorWrapper(HeliEnv(**KW), "imu-gps")
    a, b = rollout(a_env, 11, acts)[0], rollout(b_env, 11, acts)[0]
    assert np.array_equal(a, b)
    a2, b2 = rollout(a_env, None, acts)[0], rollout(b_env, None, acts)[0]
    assert np.array_equal(a2, b2) and not np.array_equal(a2, a)
    c = rollout(SensorWrapper(HeliEnv(**KW), "imu-gps"), 12, acts)[0]
    assert not np.array_equal(a[:, RATE], c[:, RATE])


def test_noisy_observations_stay_in_the_observation_space():
    """Velocity noise 1e4 m/s: every observation of 20 steps lies in the unchanged
    Box(-100, 100) (noisy values are clipped), and some velocity entries sit on the bound."""
    env = SensorWrapper(HeliEnv(**KW), {"velocity_noise_mps": 1e4})
    assert env.observation_space == HeliEnv(**KW).observation_space
    obs, _ = env.reset(seed=0)
    seen = [obs]
    for a in actions(20):
        seen.append(env.step(a)[0])
    assert all(env.observation_space.contains(o) for o in seen)
    assert np.any(np.abs(np.array(seen)[:, VEL]) == 100.0)


def test_info_sensor_holds_the_biases_in_si_units():
    """"imu-gps": info["sensor"]["bias"] names the 16 noisy quantities (the 3 attitude pairs by
    their angle), and the position bias in the reset observation equals (obs - ideal) x 10 up to
    the 0.01 m quantization and the float32 rounding."""
    env = SensorWrapper(HeliEnv(**KW), {"preset": "imu-gps", "position_noise_m": 0.0})
    obs, info = env.reset(seed=2)
    ideal, _ = HeliEnv(**KW).reset(seed=2)
    bias = info["sensor"]["bias"]
    assert set(bias) == {"u", "v", "w", "p", "q", "r", "phi", "theta", "dpsi", "dx_fwd", "dx_right", "dz_down",
                         "dv_fwd", "dv_right", "dv_down", "height_agl"}
    for i, name in zip(POS, ("dx_fwd", "dx_right", "dz_down")):
        assert abs((float(obs[i]) - float(ideal[i])) * 10 - bias[name]) <= 0.005 + 1e-5


# ------------------------------------------------------------------------------ vector wrapper
@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_vector_wrapper_rows_equal_single_wrapped_envs(mode):
    """"degraded", 3 rows seeded 40 + i, 1 s episodes, 130 steps (2 autoresets per row):
    observations, rewards, flags and info["sensor"] biases of row i equal a single wrapped env
    seeded 40 + i, bit for bit; in SameStep also info["final_obs"] and the reward of the step
    that ends a row (the step's own reward, not the reset state's)."""
    n, seed, steps = 3, 40, 130
    kw = dict(KW, max_episode_seconds=1.0)
    venv = SensorVectorWrapper(HeliVectorEnv(num_envs=n, autoreset_mode=mode, **kw), "degraded")
    singles = [SensorWrapper(HeliEnv(**kw), "degraded") for _ in range(n)]
    vo, vinfo = venv.reset(seed=seed)
    for i, e in enumerate(singles):
        o, info = e.reset(seed=seed + i)
        assert np.array_equal(o, vo[i])
        assert all(vinfo["sensor"]["bias"][k][i] == v for k, v in info["sensor"]["bias"].items())
    rng = np.random.default_rng(seed)
    trim = singles[0].unwrapped.sim.trim_actions[0].copy()
    pending, resets = [False] * n, 0
    for _ in range(steps):
        act = (trim + rng.uniform(-0.05, 0.05, (n, 4))).astype(np.float32)
        vo, vr, vt, vtr, vinfo = venv.step(act)
        for i, e in enumerate(singles):
            if pending[i]:  # NextStep: this step reset the row
                o, info = e.reset()
                r, t, tr = 0.0, False, False
                resets += 1
            else:
                o, r, t, tr, info = e.step(act[i])
                if mode == "SameStep" and (t or tr):
                    assert np.array_equal(o, vinfo["final_obs"][i])
                    o, info = e.reset()
                    resets += 1
            assert np.array_equal(o, vo[i]) and r == vr[i] and t == vt[i] and tr == vtr[i]
            assert all(vinfo["sensor"]["bias"][k][i] == v for k, v in info["sensor"]["bias"].items())
            pending[i] = mode == "NextStep" and (t or tr)
    assert resets >= 2 * n


def test_vector_wrapper_ideal_is_the_identity():
    """"ideal": 30 vector steps equal the bare vector env's observations bit for bit."""
    bare = HeliVectorEnv(num_envs=2, **KW)
    wrapped = SensorVectorWrapper(HeliVectorEnv(num_envs=2, **KW), "ideal")
    assert np.array_equal(bare.reset(seed=1)[0], wrapped.reset(seed=1)[0])
    for a in actions(30):
        act = np.stack([a, a])
        assert np.array_equal(bare.step(act)[0], wrapped.step(act)[0])


def test_make_vec_env_can_be_wrapped():
    """gymnasium.make_vec(..., vector_entry_point) output takes the wrapper; 3 steps run."""
    venv = SensorVectorWrapper(gym.make_vec("heligym/Hover-v0", num_envs=2, vectorization_mode="vector_entry_point"),
                               "imu-gps")
    obs, info = venv.reset(seed=0)
    assert obs.shape == (2, len(OBS_NAMES)) and info["sensor"]["bias"]["p"].shape == (2,)
    for _ in range(3):
        obs, *_ = venv.step(np.zeros((2, 4), np.float32))
    assert venv.observation_space.contains(obs)


# ----------------------------------------------------------------------- configuration, names
def test_presets_and_overrides():
    """The three presets exist, "ideal" is the identity, and a dict overrides a preset's key."""
    assert set(SENSOR_PRESETS) == {"ideal", "imu-gps", "degraded"}
    assert make_sensor_config().is_ideal and make_sensor_config("ideal") is SENSOR_PRESETS["ideal"]
    cfg = make_sensor_config({"preset": "imu-gps", "position_noise_m": 3.0})
    assert isinstance(cfg, SensorConfig) and cfg.position.noise == 3.0
    assert cfg.position.update_hz == SENSOR_PRESETS["imu-gps"].position.update_hz
    assert cfg.to_dict()["rate_noise_radps"] == SENSOR_PRESETS["imu-gps"].rate.noise
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.position = cfg.rate
    good, bad = SENSOR_PRESETS["imu-gps"], SENSOR_PRESETS["degraded"]
    assert all(bad.kind(k).noise > good.kind(k).noise for k in KINDS)  # degraded is worse in every kind


@pytest.mark.parametrize("spec, exc, msg", [
    ({"rate_nosie_radps": 0.1}, ValueError, r"unknown key 'rate_nosie_radps' \(did you mean 'rate_noise_radps'\?\)"),
    ({"rate_noise_radps": -0.1}, ValueError, r"sensors\['rate_noise_radps'\]=-0.1 must be finite and non-negative"),
    ({"position_update_hz": float("nan")}, ValueError, r"sensors\['position_update_hz'\]=nan"),
    ({"height_noise_m": "1"}, TypeError, r"sensors\['height_noise_m'\]='1' must be a number"),
    ("gps", ValueError, r"sensors='gps' is unknown"),
    ({"preset": "tactical"}, ValueError, r"sensors\['preset'\]='tactical' is unknown"),
    (3, TypeError, "sensors=3 must be"),
])
def test_bad_configurations_raise_naming_the_key_and_value(spec, exc, msg):
    with pytest.raises(exc, match=msg):
        make_sensor_config(spec)


def test_bad_kinds_raise():
    with pytest.raises(ValueError, match=r"kinds\['p'\]='gyro' must be one of"):
        SensorModel("imu-gps", ("p",), HZ, kinds={"p": "gyro"})
    with pytest.raises(ValueError, match="'q' is not an observation name"):
        SensorModel("imu-gps", ("p",), HZ, kinds={"q": "rate"})
    with pytest.raises(ValueError, match="without its 'cos_phi' partner"):
        SensorModel("imu-gps", ("sin_phi",), HZ, kinds={"sin_phi": "attitude"})


def test_obs_names_map_to_kinds():
    """The 23 tracking observations map as docs/sensors.md states (the 4 previous sticks are
    ideal), and the altitude-hold example's names ("dz/10", "w/10") map by the same rules."""
    expected = ["velocity"] * 3 + ["rate"] * 3 + ["attitude"] * 6 + ["position"] * 3 + ["velocity"] * 3 + \
        ["height"] + [None] * 4
    assert [obs_kind(n, OBS_NAMES) for n in OBS_NAMES] == expected
    assert [obs_kind(n) for n in ("dz/10", "w/10", "airspeed", "mystery")] == ["position", "velocity", "airspeed",
                                                                              None]
    assert obs_kind("sin_phi", ("sin_phi",)) is None  # a lone sine is not an angle


def test_seed_stream_is_separate_from_the_env_stream():
    """sensor_rng(s) draws differ from numpy's default_rng(s) (the env's np_random stream)."""
    assert not np.array_equal(sensor_rng(0).standard_normal(8), np.random.default_rng(0).standard_normal(8))
    assert np.array_equal(sensor_rng(0).standard_normal(8), sensor_rng(0).standard_normal(8))


# ------------------------------------------------------------------------------ env keyword
@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_sensors_keyword_equals_the_wrappers(mode):
    """``sensors="degraded"`` on the env equals ``SensorWrapper`` over the exact env bit for bit
    (observations, rewards, info["sensor"]); on the vector env (1 s episodes, autoresets) row i
    equals the keyword single env seeded 40 + i, including info["final_obs"] in SameStep."""
    kw = dict(KW, max_episode_seconds=1.0)
    env = HeliEnv(sensors="degraded", **kw)
    wrapped = SensorWrapper(HeliEnv(**kw), "degraded")
    o1, i1 = env.reset(seed=7)
    o2, i2 = wrapped.reset(seed=7)
    assert np.array_equal(o1, o2) and i1["sensor"] == i2["sensor"]
    for a in actions(60):
        r1, r2 = env.step(a), wrapped.step(a)
        assert np.array_equal(r1[0], r2[0]) and r1[1:4] == r2[1:4] and r1[4]["sensor"] == r2[4]["sensor"]
        if r1[2] or r1[3]:
            o1, _ = env.reset()
            o2, _ = wrapped.reset()
            assert np.array_equal(o1, o2)
    n, seed = 3, 40
    venv = HeliVectorEnv(num_envs=n, autoreset_mode=mode, sensors="degraded", **kw)
    singles = [HeliEnv(sensors="degraded", **kw) for _ in range(n)]
    vo, _ = venv.reset(seed=seed)
    for i, e in enumerate(singles):
        assert np.array_equal(e.reset(seed=seed + i)[0], vo[i])
    rng = np.random.default_rng(seed)
    trim = singles[0].sim.trim_actions[0].copy()
    pending = [False] * n
    for _ in range(130):
        act = (trim + rng.uniform(-0.05, 0.05, (n, 4))).astype(np.float32)
        vo, vr, vt, vtr, vinfo = venv.step(act)
        for i, e in enumerate(singles):
            if pending[i]:
                o, _ = e.reset()
                r, t, tr = 0.0, False, False
            else:
                o, r, t, tr, _ = e.step(act[i])
                if mode == "SameStep" and (t or tr):
                    assert np.array_equal(o, vinfo["final_obs"][i])
                    o, _ = e.reset()
            assert np.array_equal(o, vo[i]) and r == vr[i] and t == vt[i] and tr == vtr[i]
            pending[i] = mode == "NextStep" and (t or tr)


def test_sensors_keyword_ideal_is_the_exact_env():
    a, b = HeliEnv(**KW), HeliEnv(sensors="ideal", **KW)
    assert np.array_equal(a.reset(seed=2)[0], b.reset(seed=2)[0])
    for act in actions(20):
        assert np.array_equal(a.step(act)[0], b.step(act)[0])
    with pytest.raises(ValueError, match="imu_gps"):
        HeliEnv(sensors="imu_gps", **KW)


@pytest.mark.parametrize("block_steps", [1, 3, 32])
def test_sensor_rows_equal_single_streams_across_block_refills(block_steps):
    """``SensorRows`` (the vector envs' batched sensing: normals drawn ahead in blocks of
    ``block_steps`` steps per row) against one ``SensorStream`` per row: the same sensed
    observations and biases bit for bit over 200 steps of "degraded" (noise, bias walk,
    quantization, latency, hold), with autoresets and a reseed at random steps, also
    sensing a subset of rows as the SameStep final observation does."""
    from heligym.envs.sensors import SensorRows, SensorStream

    n, steps = 4, 200
    low, high = -np.full(len(OBS_NAMES), 5.0), np.full(len(OBS_NAMES), 5.0)
    rows = SensorRows(SensorModel("degraded", OBS_NAMES, HZ, low, high), n, block_steps=block_steps)
    singles = [SensorStream(SensorModel("degraded", OBS_NAMES, HZ, low, high)) for _ in range(n)]
    for i, s in enumerate(singles):
        s.start(10 + i)
        rows.start(i, 10 + i)
    rng = np.random.default_rng(5)
    for k in range(steps):
        obs = rng.uniform(-1, 1, (n, len(OBS_NAMES))).astype(np.float32)
        if k % 7 == 3:  # a subset of rows, as the SameStep final observation
            sub = np.array([1, 3])
            got = rows.apply(obs[sub], sub)
            for r, i in enumerate(sub):
                assert np.array_equal(got[r], singles[i].apply(obs[i]))
            obs = rng.uniform(-1, 1, (n, len(OBS_NAMES))).astype(np.float32)
        got = rows.apply(obs)
        for i, s in enumerate(singles):
            assert np.array_equal(got[i], s.apply(obs[i]))
            assert all(rows.info()["bias"][name][i] == b for name, b in s.info()["bias"].items())
        for i in np.flatnonzero(rng.uniform(size=n) < 0.05):
            if rng.uniform() < 0.3:
                singles[i].start(100 + k)
                rows.start(int(i), 100 + k)
            else:
                singles[i].restart()
                rows.restart(int(i))
