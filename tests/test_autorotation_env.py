"""heligym/Autorotation-v0 (heligym.envs.autorotation): engine failure, touchdown, checkers, vector env."""

from __future__ import annotations

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import heligym  # noqa: F401  (registers the env ids)
from heligym.envs import autorotation as ar
from heligym.envs.render import Frame, _drivetrain_text
from heligym.physics import conventions as cv
from heligym.physics import parameters as ip
from heligym.physics.atmosphere import G0

from .conftest import assert_vector_matches_singles

ID = "heligym/Autorotation-v0"


def test_gymnasium_and_sb3_checkers_pass():
    env = gym.make(ID, failure_time_s=0.2, max_episode_seconds=2.0).unwrapped
    check_env(env, skip_render_check=True)
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3.check_env(gym.make(ID, failure_time_s=0.2, max_episode_seconds=2.0), warn=True)


@pytest.mark.slow  # compiles the autorotation vector kernel, no other fast test uses (about 10 s cold)
def test_vector_rows_equal_single_runs_with_drawn_failure_times():
    """Sub-env i equals a single env seeded seed + i bit for bit, through failures drawn per row
    (0.1-0.6 s) and autoresets (1 s episodes)."""
    assert_vector_matches_singles(ID, dict(max_episode_seconds=1.0, failure_time_range_s=(0.1, 0.6)), n=3, seed=5,
                                  steps=120, period=60, calm_steps=45)


def test_failure_happens_at_its_step_and_only_then():
    """The physics' engines-failed option is 0 up to the failure step and n from it on; the
    observation's engine fraction and info["engines_running"] follow; the engine torque then
    decays with the engine lag (below 40 % of its trim value 1 s = 2 lags after the failure)."""
    env = gym.make(ID, failure_time_s=0.5).unwrapped
    obs, info = env.reset(seed=0)
    k_fail = int(env.sim.failure_step[0])
    assert k_fail == 25 and info["engines_running"] == 2
    a = info["trim_action"]
    i_eng = env.obs_names.index("engines_running_frac")
    q0 = env.sim.x[0, cv.Q_ENGINE]
    for k in range(1, 80):
        obs, r, term, trunc, info = env.step(a)
        failed = env.sim.prm[0, ip.OPT_ENGINES_FAILED]
        assert failed == (2.0 if k > k_fail else 0.0)  # written before step k_fail + 1 is integrated
        assert obs[i_eng] == (0.0 if k >= k_fail else 1.0)
        assert info["engines_running"] == (0 if k >= k_fail else 2)
        if k == k_fail + 50:
            assert env.sim.x[0, cv.Q_ENGINE] < 0.4 * q0
    assert not term


def test_failure_time_drawn_from_the_seeded_rng():
    env = gym.make(ID, failure_time_range_s=(1.0, 5.0)).unwrapped
    steps = []
    for seed in (0, 1, 2, 0):
        env.reset(seed=seed)
        steps.append(int(env.sim.failure_step[0]))
    assert steps[0] == steps[3] and len(set(steps[:3])) == 3  # seeded, and differs between seeds
    assert all(50 <= s <= 250 for s in steps)


def test_one_engine_option():
    env = gym.make(ID, engines_failed=1, failure_time_s=0.0).unwrapped
    obs, info = env.reset(seed=0)
    obs, *_, info = env.step(info["trim_action"])
    assert info["engines_running"] == 1 and env.sim.prm[0, ip.OPT_ENGINES_FAILED] == 1.0
    assert obs[env.obs_names.index("engines_running_frac")] == 0.5
    with pytest.raises(ValueError, match="engines_failed"):
        gym.make(ID, engines_failed=3).reset(seed=0)


def test_holding_the_trim_after_failure_stalls_the_rotor():
    """Physical outcome: with the trim collective kept after the failure the rotor decays and the
    episode ends rotor_stall with the rotor below 0.7 of nominal, long before the ground; the
    reward (rotor term) falls as the rotor leaves the 90-110 % band, staying in [0, 1]."""
    env = gym.make(ID, failure_time_s=0.2).unwrapped
    obs, info = env.reset(seed=0)
    term = False
    while not term:
        obs, r, term, trunc, info = env.step(info.get("trim_action", env.sim.trim_actions[0]))
        assert 0.0 <= r <= 1.0 and all(0.0 <= v <= 1.0 for v in info["reward_terms"].values())
        assert not trunc
    assert info["termination_reason"] == "rotor_stall"
    assert info["state"]["omega"] < ar.ROTOR_STALL_FRACTION * env.aircraft["main_rotor"]["omega_rad_s"]
    assert info["state"]["height_agl"] > 300.0 and "touchdown" not in info
    assert info["reward_terms"]["rotor_speed"] < 0.01


def _drop(sink_mps: float, pitch: float = 0.0, ground_speed: float = 0.0):
    """Place the aircraft level 2 cm above its skids' contact, sinking at ``sink_mps``; step until
    the episode ends (collective down, no failure needed)."""
    env = gym.make(ID, failure_time_s=0.0, settle_s=0.5).unwrapped
    obs, info = env.reset(seed=0)
    ac = env.aircraft
    zc = max(p[2] for p in ac["landing_gear"]["contact_points_m"])
    x = env.sim.x[0]
    x[cv.PHI], x[cv.THETA] = 0.0, pitch
    x[cv.P:cv.R + 1] = 0.0
    lowest = max(-math.sin(pitch) * p[0] + math.cos(pitch) * p[2] for p in ac["landing_gear"]["contact_points_m"])
    x[cv.ZD] = -(lowest + 0.02)
    x[cv.U] = ground_speed * math.cos(pitch) + sink_mps * -math.sin(pitch)
    x[cv.V] = 0.0
    x[cv.W] = ground_speed * math.sin(pitch) + sink_mps * math.cos(pitch)
    assert zc > 0
    a = np.array([-1.0, 0.0, 0.0, 0.0], np.float32)
    a[1:] = info["trim_action"][1:]
    for _ in range(1000):
        obs, r, term, trunc, info = env.step(a)
        if term or trunc:
            break
    return env, info


def test_safe_drop_lands_and_rests_on_the_gear():
    """A 1.5 m/s level drop: touchdown metrics equal the injected sink rate (the larger of before
    and at contact, within one step's gravity gain), safe, and the episode ends ``landed`` with the
    aircraft at rest on the gear: speed below 0.1 m/s, rates below 0.02 rad/s, gear force carrying
    the weight within 10 %."""
    env, info = _drop(1.5)
    td = info["touchdown"]
    assert td["sink_rate_mps"] == pytest.approx(1.5, abs=0.25)
    assert td["safe"] and td["failed"] == []
    assert info["termination_reason"] == "landed"
    s = info["state"]
    v = math.sqrt(s["u"] ** 2 + s["v"] ** 2 + s["w"] ** 2)
    assert v < 0.1 and max(abs(s["p"]), abs(s["q"]), abs(s["r"])) < 0.02
    weight = env.aircraft.mass_kg * G0
    assert s["gear_force"] == pytest.approx(weight - s["thrust"], rel=0.1)
    assert s["gear_contacts"] == 4


def test_unsafe_and_crash_sink_rates():
    """2.8 m/s (between FAR 27.725's 2.54 and 27.727's 3.12 m/s): not safe, failed sink_rate, not a
    crash; 4 m/s: hard_landing; 10 m/s ground speed: fails ground_speed."""
    _, info = _drop(2.8)
    assert not info["touchdown"]["safe"] and info["touchdown"]["failed"] == ["sink_rate"]
    assert info["termination_reason"] != "hard_landing"
    _, info = _drop(4.0)
    assert info["termination_reason"] == "hard_landing" and "crash_sink_rate" in info["touchdown"]["failed"]
    assert info["touchdown"]["limits"]["crash_sink_rate_mps"] == 3.12
    _, info = _drop(1.0, ground_speed=10.0)
    assert "ground_speed" in info["touchdown"]["failed"]


def test_tail_rotor_low_point_closed_form():
    """Level: c.g. height - (tail hub height above the c.g.) - R; pitched up by theta: the hub
    drops by x_tr sin(theta) (x_tr < 0: aft) and the disc's lowest point by R (disc in body x-z)."""
    env = gym.make(ID).unwrapped
    env.reset(seed=0)
    row = env.sim.task[0]
    x = np.zeros(cv.N_STATE)
    x[cv.ZD] = -3.0
    tx, tz, r = row[ar.R_TR], row[ar.R_TR + 2], row[ar.R_TR_R]
    assert ar.tail_rotor_low_point(x, row) == pytest.approx(3.0 - tz - r, abs=1e-12)
    x[cv.THETA] = 0.3
    expect = 3.0 - (-math.sin(0.3) * tx + math.cos(0.3) * tz) - r
    assert ar.tail_rotor_low_point(x, row) == pytest.approx(expect, abs=1e-12)


def test_hud_shows_rotor_rpm_and_engine_state_for_every_env():
    env = gym.make("heligym/Hover-v0").unwrapped
    env.reset(seed=0)
    f = env._frame(Frame)
    assert f.rotor_rpm_pct == pytest.approx(100.0, abs=0.5) and f.engines == (2, 2)
    assert "ENG 2/2" in _drivetrain_text(f) and "NR" in _drivetrain_text(f)
    env = gym.make(ID, failure_time_s=0.0).unwrapped
    obs, info = env.reset(seed=0)
    env.step(info["trim_action"])
    assert "ENG OUT" in _drivetrain_text(env._frame(Frame))


def test_scripted_controller_lands_from_forward_flight():
    """The scripted autorotation (agents.autorotation) from 60 kt at 300 m: lands (not a crash),
    the rotor inside the power-off band (90-110 %) in the glide after the entry (t > 15 s)."""
    from agents import make_agent

    env = gym.make(ID, height_m=300.0, failure_time_s=1.0)
    pilot = make_agent("autorotation", env)
    obs, info = env.reset(seed=0)
    lo, hi = env.unwrapped.aircraft["drivetrain"]["power_off_rotor_speed_limits"]
    om0 = env.unwrapped.aircraft["main_rotor"]["omega_rad_s"]
    done = False
    while not done:
        obs, r, term, trunc, info = env.step(pilot.act(obs, info))
        done = term or trunc
        if pilot.phase == "glide" and info["time_s"] > 15.0:  # after the entry transient
            assert lo <= info["state"]["omega"] / om0 <= hi
    assert info["termination_reason"] == "landed"
    assert info["touchdown"]["sink_rate_mps"] < 3.12


def test_fly_cli_writes_the_autorotation_plot(tmp_path):
    from agents.cli import main

    png = tmp_path / "out.png"
    assert main(["fly", "autorotation", ID, "--seconds", "8", "--plot", str(png)]) == 0
    assert png.stat().st_size > 10_000
