"""ADS-33 MTE tasks (heligym.envs.mte): HoverMTE-v0, AccelDecel-v0, Waypoint-v0 on the Task seam."""

from __future__ import annotations

import math
import types

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import heligym  # noqa: F401  (registers the env ids)
from heligym.envs import EpisodeStart, HeliEnv, mte
from heligym.physics import conventions as cv
from heligym.physics.atmosphere import G0
from heligym.physics.units import FT_TO_M, KT_TO_MPS

from .conftest import assert_vector_matches_singles, load_reference

IDS = ("heligym/HoverMTE-v0", "heligym/AccelDecel-v0", "heligym/Waypoint-v0")
TASKS = {"heligym/HoverMTE-v0": mte.HOVER_MTE, "heligym/AccelDecel-v0": mte.ACCEL_DECEL,
         "heligym/Waypoint-v0": mte.WAYPOINT}


@pytest.fixture(scope="module")
def ref() -> dict:
    return load_reference("ads33_mte_reference.json")


def _row_and_state(env_id: str, **kw):
    """(fresh task row from ``Task.start``, before any observe; reset state (12,); reset outputs)."""
    env = gym.make(env_id, **kw).unwrapped
    env.reset(seed=0)
    x = env.sim.x[0].copy()
    ep = EpisodeStart(env.trim_result, x.copy(), env.sim.trim_actions[0].copy(), env.speed_kt, env.task_options)
    return env.task.make_row(ep), x, env.sim.aux[0].copy()


def _at(x0, north=0.0, east=0.0, down=0.0, **set_):
    x = x0.copy()
    x[cv.U:cv.R + 1] = 0.0
    x[cv.XN] += north
    x[cv.YE] += east
    x[cv.ZD] += down
    for k, v in set_.items():
        x[getattr(cv, k.upper())] = v
    return x


def _observe(task, x, aux, row, times=1):
    obs = np.zeros(task.n_obs)
    for _ in range(times):
        task.observe(x, aux, row, np.zeros(4), obs)
    return obs


# ---------------------------------------------------------------------------------------------
def test_module_constants_are_the_reference_numbers(ref):
    """The hover MTE box (3/6 ft position, 2/4 ft altitude, 5/10 deg heading, 5/8 s), the 30 s
    hold, 20 ft height, 6-10 kt entry at 45 deg and the 50 kt accel-decel target speed in the
    module equal tests/data/ads33_mte_reference.json (copied from the shared ADS-33 file)."""
    h = ref["hover"]
    assert (mte.HOVER_DESIRED_POS_FT, mte.HOVER_DESIRED_ALT_FT, mte.HOVER_DESIRED_HEADING_DEG,
            mte.HOVER_DESIRED_TIME_S) == (h["desired"]["longitudinal_lateral_position_ft"],
                                          h["desired"]["altitude_ft"], h["desired"]["heading_deg"],
                                          h["desired"]["time_to_stable_hover_after_decel_start_s"])
    assert (mte.HOVER_ADEQUATE_POS_FT, mte.HOVER_ADEQUATE_ALT_FT, mte.HOVER_ADEQUATE_HEADING_DEG,
            mte.HOVER_ADEQUATE_TIME_S) == (h["adequate"]["longitudinal_lateral_position_ft"],
                                           h["adequate"]["altitude_ft"], h["adequate"]["heading_deg"],
                                           h["adequate"]["time_to_stable_hover_after_decel_start_s"])
    mv = h["maneuver"]
    assert mte.HOVER_HOLD_S == mv["stabilized_hover_hold_s"] and mte.HOVER_HEIGHT_FT == mv["hover_height_ft"]
    assert tuple(mte.HOVER_ENTRY_SPEED_KT) == tuple(mv["entry_ground_speed_kt"])
    assert mte.HOVER_APPROACH_DEG == mv["approach_direction_deg_to_reference_line"]
    assert h["desired"]["longitudinal_lateral_position_m"] == pytest.approx(3 * FT_TO_M, abs=5e-4)
    assert "50 kt" in ref["acceleration_deceleration"]["recalled_outline"] and mte.ACCEL_TARGET_SPEED_KT == 50.0
    assert ref["lateral_reposition_endpoint_tolerance"]["endpoint_tolerance_ft"] == mte.ACCEL_END_TOLERANCE_FT


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_env_checker_passes(env_id):
    """gymnasium.utils.env_checker.check_env raises nothing on each single env (spaces, reset
    seeding determinism, step determinism, obs in the 26/26/28-dim Box)."""
    env = gym.make(env_id).unwrapped
    check_env(env, skip_render_check=True)
    assert env.observation_space.shape == (TASKS[env_id].n_obs,)
    assert gym.spec(env_id).entry_point == "heligym.envs.env:HeliEnv" and type(env) is HeliEnv


# each task compiles its own vector kernel (6-12 s on a 2-core machine): all three run with
# -m slow, keeping the fast set under 5 minutes
VECTOR_IDS = [pytest.param(i, marks=pytest.mark.slow) for i in IDS]


@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_rows_equal_single_runs(env_id):
    """gymnasium 1.4 has no vector-env checker: sub-env i of make_vec(vector_entry_point) equals
    a single env seeded seed + i bit for bit (obs, reward, flags) over 120 steps with autoresets
    (1 s episodes)."""
    assert_vector_matches_singles(env_id, dict(max_episode_seconds=1.0), n=3, seed=11, steps=120, period=60,
                                  calm_steps=45)


@pytest.mark.parametrize("env_id", IDS)
def test_reward_and_terms_stay_in_unit_interval_and_trim_flight_is_finite(env_id):
    """Holding the trim sticks for 200 steps (4 s; random sticks +-0.3 for another 100): no NaN in
    obs, reward in [0, 1], every reward term in [0, 1]; the info clock time_s equals the env's."""
    env = gym.make(env_id)
    obs, info = env.reset(seed=3)
    a0 = info["trim_action"]
    rng = np.random.default_rng(0)
    for k in range(300):
        a = a0 if k < 200 else np.clip(a0 + rng.uniform(-0.3, 0.3, 4), -1, 1).astype(np.float32)
        obs, r, term, trunc, info = env.step(a)
        assert np.all(np.isfinite(obs)) and 0.0 <= r <= 1.0
        assert all(0.0 <= v <= 1.0 for v in info["reward_terms"].values())
        assert info["target"]["time_s"] == pytest.approx(info["time_s"], abs=1e-9)
        if term or trunc:
            break
        if k == 199:
            assert not term  # the trim sticks alone do not end the episode within 4 s


def test_registry_defaults_and_start_geometry():
    """HoverMTE-v0: 8 kt entry at 20 ft (6.096 m), target 20-40 m away (seeded) 45 deg right of
    the course (north), 60 s episodes; AccelDecel-v0 from hover at 10 m, end point 500 m north, reference
    speed 50 kt at the start; Waypoint-v0: 90 s episodes, 3 waypoints."""
    env = gym.make("heligym/HoverMTE-v0")
    _, info = env.reset(seed=0)
    t, s = info["target"], info["state"]
    assert env.unwrapped.speed_kt == 8.0 and env.unwrapped.config.max_steps == 3000
    assert t["z"] == pytest.approx(-20 * FT_TO_M) and s["z"] == pytest.approx(t["z"])
    dist = math.hypot(t["x"] - s["x"], t["y"] - s["y"])
    assert 20.0 <= dist <= 40.0  # drawn per reset from the seeded generator
    _, again = env.reset(seed=0)
    _, other = env.reset(seed=1)
    assert math.hypot(again["target"]["x"] - again["state"]["x"], again["target"]["y"] - again["state"]["y"]) == dist
    assert other["target"]["x"] != t["x"]
    assert math.degrees(math.atan2(t["y"] - s["y"], t["x"] - s["x"]) - t["psi"]) == pytest.approx(45.0)
    assert math.sqrt(s["u"] ** 2 + s["v"] ** 2 + s["w"] ** 2) == pytest.approx(8 * KT_TO_MPS, rel=1e-9)  # calm air
    with pytest.raises(ValueError, match="6-10 kt"):
        env.reset(options={"speed_kt": 12.0})
    _, info = gym.make("heligym/AccelDecel-v0").reset(seed=0)
    assert info["target"]["x"] == pytest.approx(500.0) and info["target"]["z"] == pytest.approx(-10.0)
    assert info["target"]["speed_mps"] == pytest.approx(50 * KT_TO_MPS)
    w = gym.make("heligym/Waypoint-v0")
    _, info = w.reset(seed=0)
    assert w.unwrapped.config.max_steps == 4500 and info["target"]["n_waypoints"] == 3.0


# ---------------------------------------------------------------------------------------------
def test_hover_reward_closed_form_in_the_env():
    """HoverMTE-v0 reward after each of 50 trim-stick steps equals the closed form
    0.3 e^-(d/5)^2 + 0.15 e^-(dz/2)^2 + 0.1 e^-(dpsi/20deg)^2 + 0.15 e^-(|v|/2)^2 + 0.1 e^-(|w|/0.3)^2
    + 0.2 * 0.5 * box, from info["state"] and info["target"] (rel 1e-12)."""
    env = gym.make("heligym/HoverMTE-v0")
    _, info = env.reset(seed=0)
    for _ in range(50):
        _, r, _, _, info = env.step(info.get("trim_action", env.unwrapped.sim.trim_actions[0]))
        s, t = info["state"], info["target"]
        d = math.hypot(s["x"] - t["x"], s["y"] - t["y"])
        v = cv.earth_velocity(np.array([[s["phi"], s["theta"], s["psi"]]]), np.array([[s["u"], s["v"], s["w"]]]))[0]
        w = math.sqrt(s["p"] ** 2 + s["q"] ** 2 + s["r"] ** 2)
        dpsi = math.atan2(math.sin(s["psi"] - t["psi"]), math.cos(s["psi"] - t["psi"]))
        expect = (0.3 * math.exp(-(d / 5) ** 2) + 0.15 * math.exp(-((s["z"] - t["z"]) / 2) ** 2)
                  + 0.1 * math.exp(-(dpsi / math.radians(20)) ** 2) + 0.15 * math.exp(-(np.linalg.norm(v) / 2) ** 2)
                  + 0.1 * math.exp(-(w / 0.3) ** 2) + 0.2 * 0.5 * t["mte_box"])
        assert r == pytest.approx(expect, rel=1e-12)


def test_accel_and_waypoint_reward_closed_form_at_constructed_states():
    """AccelDecel at 100 m along the course, 2 m right, 1 m low, 10 m/s north, psi 5 deg:
    reference speed min(25.72, sqrt(2 * 2.4517 * 400)) = 25.72 m/s; reward
    0.3 e^-(15.72/3)^2 + 0.15 e^-(2/3)^2 + 0.15 e^-(1/3)^2 + 0.1 e^-(5/20)^2 + 0.1 + 0.2 e^-(400.005/20)^2.
    Waypoint at the start point: progress 0, track/speed/heading terms from waypoint 0."""
    row, x0, aux = _row_and_state("heligym/AccelDecel-v0")
    x = _at(x0, north=100.0, east=2.0, down=1.0, phi=0.0, theta=0.0, psi=math.radians(5.0))
    x[cv.U], x[cv.V] = 10.0 * math.cos(x[cv.PSI]), -10.0 * math.sin(x[cv.PSI])  # 10 m/s north in body axes
    _observe(mte.ACCEL_DECEL, x, aux, row)
    vref = min(50 * KT_TO_MPS, math.sqrt(2 * 0.25 * G0 * 400.0))
    assert row[mte.C_SPEED] == pytest.approx(vref, rel=1e-12) and row[mte.A_TOGO] == pytest.approx(400.0)
    terms = np.zeros(6)
    r = mte.ACCEL_DECEL.reward(x, aux, row, np.zeros(4), terms)
    expect = np.array([math.exp(-((10.0 - vref) / 3) ** 2), math.exp(-(2 / 3) ** 2), math.exp(-(1 / 3) ** 2),
                       math.exp(-(5 / 20) ** 2), 1.0, math.exp(-(math.hypot(400.0, 2.0) / 20) ** 2)])
    np.testing.assert_allclose(terms, expect, rtol=1e-12, atol=1e-300)
    assert r == pytest.approx(expect @ np.array([0.3, 0.15, 0.15, 0.1, 0.1, 0.2]), rel=1e-12)

    row, x0, aux = _row_and_state("heligym/Waypoint-v0")
    x = _at(x0)
    _observe(mte.WAYPOINT, x, aux, row)
    wp = row[mte.W_TABLE:mte.W_TABLE + 5]
    c, s = math.cos(wp[3]), math.sin(wp[3])
    dn, de, dz = x[cv.XN] - wp[0], x[cv.YE] - wp[1], x[cv.ZD] - wp[2]
    cross = -s * dn + c * de
    terms = np.zeros(5)
    r = mte.WAYPOINT.reward(x, aux, row, np.zeros(4), terms)
    expect = np.array([0.0, math.exp(-(math.hypot(cross, dz) / 5) ** 2), math.exp(-(wp[4] / 3) ** 2),
                       math.exp(-(math.atan2(math.sin(-wp[3]), math.cos(-wp[3])) / math.radians(20)) ** 2), 1.0])
    np.testing.assert_allclose(terms, expect, rtol=1e-12, atol=1e-300)
    assert r == pytest.approx(expect @ np.array([0.3, 0.25, 0.2, 0.15, 0.1]), rel=1e-12)


# ---------------------------------------------------------------------------------------------
def test_hover_mte_scoring_desired_adequate_neither():
    """Hover MTE box at the target: 0.5 m off (< 3 ft = 0.914 m), 0.3 m low, 3 deg heading ->
    desired (2); 1.5 m off (3-6 ft) -> adequate (1); 2.5 m off (> 6 ft = 1.829 m) or 1.3 m low
    (> 4 ft) or 12 deg heading -> neither (0). Held 30 s (1500 steps of 0.02 s): level 2 for the
    desired state, 1 for the adequate one, 0 for the one outside; a hover first stabilised 6 s
    after the deceleration started (5 s < 6 s <= 8 s) scores adequate, not desired."""
    row0, x0, aux = _row_and_state("heligym/HoverMTE-v0")
    tgt = _at(x0, north=row0[mte.C_XN] - x0[cv.XN], east=row0[mte.C_YE] - x0[cv.YE])
    cases = [(dict(north=0.5, down=0.3, psi=math.radians(3)), 2), (dict(east=1.5), 1), (dict(north=2.5), 0),
             (dict(down=1.3), 0), (dict(psi=math.radians(12)), 0)]
    for offset, box in cases:
        x = _at(tgt, **offset)
        assert mte.hover_box(x, row0) == box, offset
        row = row0.copy()
        _observe(mte.HOVER_MTE, x, aux, row, times=1501)  # t = 0 .. 30 s, stopped: decel starts at t = 0
        assert row[mte.H_NOW] == box and row[mte.H_T_DECEL] == 0.0
        assert row[mte.H_LEVEL] == box, offset
        assert row[mte.H_TIME] == pytest.approx(30.0)
    row = row0.copy()  # decel at t = 0 (stopped), outside the boxes for 6 s, then in the desired box 30 s
    _observe(mte.HOVER_MTE, _at(tgt, north=5.0), aux, row, times=300)
    _observe(mte.HOVER_MTE, tgt, aux, row, times=1501)
    assert row[mte.H_DES_SINCE] == pytest.approx(6.0) and row[mte.H_LEVEL] == 1.0


def test_termination_reasons_at_constructed_states():
    """Codes -> reasons at constructed states: c.g. 0.5 m above ground (< 1 m) ground_contact;
    roll 70 deg (> 60) attitude_limit; 150 m from the hover target (> 100 m) out_of_bounds;
    hover left_course 6 m off (> 3 x 6 ft) after being in the adequate box (not before);
    accel-decel left_course 20 m off track (> 3 x 20 ft); waypoint_missed 15 m past the waypoint
    (> 10 m capture radius); course_complete after capturing all 3 waypoints."""
    def reason(task, x, aux, row):
        code = task.terminate(x, aux, row)
        return "" if code == 0 else task.termination_reasons[code - 1]

    row, x0, aux = _row_and_state("heligym/HoverMTE-v0")
    tgt = _at(x0, north=row[mte.C_XN] - x0[cv.XN], east=row[mte.C_YE] - x0[cv.YE])
    low = aux.copy()
    low[cv.A_HEIGHT_AGL] = 0.5
    assert reason(mte.HOVER_MTE, tgt, low, row) == "ground_contact"
    assert reason(mte.HOVER_MTE, _at(tgt, phi=math.radians(70)), aux, row) == "attitude_limit"
    assert reason(mte.HOVER_MTE, _at(tgt, north=150.0), aux, row) == "out_of_bounds"
    assert reason(mte.HOVER_MTE, _at(tgt, north=6.0), aux, row) == ""  # not yet in the box: still approaching
    _observe(mte.HOVER_MTE, tgt, aux, row)
    assert row[mte.H_BEEN_ADQ] == 1.0 and reason(mte.HOVER_MTE, tgt, aux, row) == ""
    assert reason(mte.HOVER_MTE, _at(tgt, north=6.0), aux, row) == "left_course"

    row, x0, aux = _row_and_state("heligym/AccelDecel-v0")
    assert reason(mte.ACCEL_DECEL, _at(x0, north=50.0, east=15.0), aux, row) == ""
    assert reason(mte.ACCEL_DECEL, _at(x0, north=50.0, east=20.0), aux, row) == "left_course"
    assert reason(mte.ACCEL_DECEL, _at(x0, north=520.0), aux, row) == "left_course"  # 20 m past the end (> 18.3)

    row, x0, aux = _row_and_state("heligym/Waypoint-v0")
    wp = row[mte.W_TABLE:mte.W_TABLE + 15].reshape(3, 5)
    c, s = math.cos(wp[0, 3]), math.sin(wp[0, 3])
    past = _at(x0, north=wp[0, 0] + 15 * c - x0[cv.XN], east=wp[0, 1] + 15 * s - x0[cv.YE], down=wp[0, 2] - x0[cv.ZD])
    assert reason(mte.WAYPOINT, past, aux, row) == "waypoint_missed"
    for k in range(3):
        at_k = _at(x0, north=wp[k, 0] - x0[cv.XN], east=wp[k, 1] - x0[cv.YE], down=wp[k, 2] - x0[cv.ZD])
        _observe(mte.WAYPOINT, at_k, aux, row)
        assert row[mte.W_IDX] == k + 1
        if k < 2:
            assert reason(mte.WAYPOINT, at_k, aux, row) == ""
    assert reason(mte.WAYPOINT, at_k, aux, row) == "course_complete"
    assert mte.waypoint_progress(at_k, row) == 1.0


def test_waypoint_observation_shows_the_next_leg():
    """``sin_next_turn``, ``cos_next_turn``, ``next_speed/10``: at the start the course change from
    leg 0 to leg 1 (the table's headings) and leg 1's speed; after the second capture the last
    leg's: no turn (0, 1) and its own speed."""
    row, x0, aux = _row_and_state("heligym/Waypoint-v0")
    wp = row[mte.W_TABLE:mte.W_TABLE + 15].reshape(3, 5)
    names = mte.WAYPOINT.obs_names
    i = names.index("sin_next_turn")
    assert names[i:i + 3] == ("sin_next_turn", "cos_next_turn", "next_speed/10")
    obs = _observe(mte.WAYPOINT, x0, aux, row)
    assert obs[i] == pytest.approx(math.sin(wp[1, 3] - wp[0, 3]), abs=1e-12)
    assert obs[i + 1] == pytest.approx(math.cos(wp[1, 3] - wp[0, 3]), abs=1e-12)
    assert obs[i + 2] == pytest.approx(wp[1, 4] / 10.0, abs=1e-12)
    for k in range(2):
        at_k = _at(x0, north=wp[k, 0] - x0[cv.XN], east=wp[k, 1] - x0[cv.YE], down=wp[k, 2] - x0[cv.ZD])
        obs = _observe(mte.WAYPOINT, at_k, aux, row)
    assert row[mte.W_IDX] == 2
    assert (obs[i], obs[i + 1]) == (0.0, 1.0) and obs[i + 2] == pytest.approx(wp[2, 4] / 10.0, abs=1e-12)


# ---------------------------------------------------------------------------------------------
def test_seeded_starts_are_reproducible_and_differ():
    """(1) HoverMTE-v0 with reset_noise (position 2 m, velocity 0.5 m/s): reset(seed=1) twice gives
    the same obs, seed 2 another. (2) task.start with an episode generator: same seed, same row;
    another seed: another hover distance (within 20-40 m) and another waypoint course.
    (3) Waypoint course_seed 0 and 1 give different courses, each reproducible."""
    env = gym.make("heligym/HoverMTE-v0", reset_noise={"position_m": 2.0, "velocity_mps": 0.5})
    a, _ = env.reset(seed=1)
    b, _ = env.reset(seed=1)
    c, _ = env.reset(seed=2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)

    for env_id, task in (("heligym/HoverMTE-v0", mte.HOVER_MTE), ("heligym/Waypoint-v0", mte.WAYPOINT)):
        e = gym.make(env_id).unwrapped
        e.reset(seed=0)
        t = e.trim_result
        x = t.state.copy()
        x[cv.XN] = x[cv.YE] = 0.0

        def start(seed, e=e, t=t, x=x, task=task):
            ep = types.SimpleNamespace(trim=t, state=x, trim_action=e.sim.trim_actions[0], speed_kt=e.speed_kt,
                                       options=e.task_options, rng=np.random.default_rng(seed))
            return task.make_row(ep)

        r1, r1b, r2 = start(1), start(1), start(2)
        assert np.array_equal(r1, r1b) and not np.array_equal(r1, r2)
        if task is mte.HOVER_MTE:
            for r in (r1, r2):
                assert 20.0 <= math.hypot(r[mte.C_XN], r[mte.C_YE]) <= 40.0

    rows = [_row_and_state("heligym/Waypoint-v0", course_seed=s)[0] for s in (0, 0, 1)]
    assert np.array_equal(rows[0], rows[1]) and not np.array_equal(rows[0], rows[2])


def test_options_are_validated():
    """Bad options raise naming the keyword: weights not summing to 1, n_waypoints 9 (> 8),
    agent_dt_s 0."""
    with pytest.raises(ValueError, match="reward_weights"):
        gym.make("heligym/HoverMTE-v0", reward_weights=(1, 1, 0, 0, 0, 0))
    with pytest.raises(ValueError, match="n_waypoints"):
        gym.make("heligym/Waypoint-v0", n_waypoints=9)
    with pytest.raises(ValueError, match="agent_dt_s"):
        gym.make("heligym/AccelDecel-v0", agent_dt_s=0.0)
