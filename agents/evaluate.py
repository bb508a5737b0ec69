"""Evaluate an agent on a heligym env over seeded episodes, each env by its own criterion.

``evaluate(agent, env_id, episodes=5, seed=0, **env_kwargs)``: episode k is reset with seed
``seed + k``; the env's own episode length (``max_episode_seconds`` overrides it); the env's own
reset noise, or where it has none ``EVAL_RESET_NOISE`` (0.5 m, 0.3 m/s, 1 deg, 1 deg/s, drawn from
the seed: the noise the shipped ``ppo-hover`` claim and docs/baselines.md were measured with;
``reset_noise={}`` for the exact trim). The result holds the mean and spread (``_std``) of every
episode metric, the success rate and the criterion in words (``criterion``).

Each env is scored by its own task (``task_kind``), errors taken to the env's own reference
(``info["target"]``, which moves in the mission tasks):

* ``hover`` (Hover-v0, GustRejection-v0 in hover): success = within ``HOVER_RADIUS_M`` (1 m;
  ``GUST_RADIUS_M``, 3 m, in wind) of the target point from the settling time ``SETTLE_S``
  (10 s, at most half the episode: the reset offset is not counted) to the time limit;
* ``forward`` (ForwardFlight-v0, GustRejection-v0 with ``speed_kt > 0``): airspeed within
  ``SPEED_TOL_KT`` of the target and altitude within ``ALT_TOL_M`` from the settling time on (in
  wind: within ``GUST_RADIUS_M`` of the track); the along-track position is free;
* ``hover_mte`` / ``accel_decel`` (HoverMTE-v0, AccelDecel-v0): the ADS-33 level the env scores,
  ``info["target"]["mte_level"]`` at the end (2 desired, 1 adequate), counted only for a
  manoeuvre flown to its end (not terminated; AccelDecel stopped at its end point,
  ``complete``); success = adequate or better, the desired rate beside it;
* ``waypoint`` (Waypoint-v0): success = every waypoint captured (``course_complete``); the
  waypoints reached are counted;
* ``autorotation`` / ``landing`` (Autorotation-v0, Landing-v0): success = at rest on the gear
  (``landed``) after a safe touchdown (``info["touchdown"]["safe"]``: sink rate, ground speed,
  attitude and, with a pad, the pad distance within the aircraft's and task's limits);
* ``generic`` (a task of your own): success = the time limit reached without a termination.

``benchmark_row(result)`` is the result as one row of the benchmark table (a dict) and
``format_row`` prints it (``ROW_HEADER`` above it); ``heligym eval`` prints that row.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import heligym  # noqa: F401  (registers the environments)
from heligym.physics.conventions import earth_velocity
from heligym.physics.units import KT_TO_MPS

from . import make_agent

HOVER_RADIUS_M = 1.0
GUST_RADIUS_M = 3.0
SPEED_TOL_KT = 2.0
ALT_TOL_M = 3.0
SETTLE_S = 10.0  # hold criteria start here (at most half the episode): the reset offset is not scored
# the evaluation reset noise (uniform in +-value per axis, drawn from the episode's seed)
EVAL_RESET_NOISE = {"position_m": 0.5, "velocity_mps": 0.3, "attitude_deg": 1.0, "rates_dps": 1.0}
KINDS = ("hover", "forward", "hover_mte", "accel_decel", "waypoint", "autorotation", "landing", "generic")
TRACKING_KINDS = ("hover", "forward", "hover_mte", "accel_decel", "waypoint")
TOUCHDOWN_KINDS = ("autorotation", "landing")


def _base(env):
    return env.unwrapped if hasattr(env, "unwrapped") else env


def env_name(env) -> str:
    """The env id of ``env`` (its spec's, else its task's env name)."""
    spec = getattr(env, "spec", None)
    if spec is not None and getattr(spec, "id", None):
        return spec.id
    task = _base(env).task
    return f"heligym/{task.env_name}" if task.env_name else f"task {task.name!r}"


def task_kind(env) -> str:
    """How ``env`` is scored: one of ``KINDS`` (from its task's attributes and target fields)."""
    base = _base(env)
    task = base.task
    attrs = task.attributes
    fields = {name for name, _ in task.target_fields}
    if attrs.get("autorotation") or task.engine_failure_slots is not None:
        return "autorotation"
    if attrs.get("landing"):
        return "landing"
    mte = attrs.get("mte")
    if mte == "hover":
        return "hover_mte"
    if mte == "acceleration_deceleration":
        return "accel_decel"
    if "waypoint_index" in fields:
        return "waypoint"
    if not {"x", "y", "z", "psi", "speed_mps"} <= fields:
        return "generic"
    hold = attrs.get("hold_along_track", "always")
    if hold == "always" or (hold == "in_hover" and base.speed_kt == 0.0):
        return "hover"
    return "forward"


def episode_seconds(env) -> float:
    """The episode length of ``env``, s (its time limit)."""
    cfg = _base(env).config
    return cfg.max_steps / cfg.control_hz


def settle_time(env, settle_s: float = SETTLE_S) -> float:
    """When the hold criteria of the tracking tasks start: ``settle_s``, at most half the episode."""
    return min(float(settle_s), 0.5 * episode_seconds(env))


def criterion(env, settle_s: float = SETTLE_S) -> str:
    """The success criterion of ``env`` in words (what ``evaluate`` counts)."""
    base = _base(env)
    kind = task_kind(env)
    gusty = base.wind_config is not None
    secs = episode_seconds(env)
    ts = settle_time(env, settle_s)
    if kind == "hover":
        r = GUST_RADIUS_M if gusty else HOVER_RADIUS_M
        return (f"within {r:g} m of the target point from t = {ts:g} s to the end ({secs:g} s; settling time "
                "not scored), not terminated")
    if kind == "forward":
        if gusty:
            return f"within {GUST_RADIUS_M:g} m of the track (cross-track and height) from t = {ts:g} s to {secs:g} s"
        return (f"airspeed within {SPEED_TOL_KT:g} kt and altitude within {ALT_TOL_M:g} m of the target from "
                f"t = {ts:g} s to {secs:g} s, not terminated")
    if kind == "hover_mte":
        return ("ADS-33 hover MTE: info['target']['mte_level'] >= 1 at the end (adequate; 2 desired), "
                f"not terminated ({secs:g} s)")
    if kind == "accel_decel":
        return ("ADS-33 acceleration-deceleration MTE: stopped at the end point (info['target']['complete']) with "
                f"mte_level >= 1 (adequate; 2 desired), not terminated ({secs:g} s)")
    if kind == "waypoint":
        n = base.task_options.get("n_waypoints", "all")
        cap = base.task_options.get("capture_radius_m", float("nan"))
        return f"all {n} waypoints captured within {cap:g} m (course_complete) in {secs:g} s"
    if kind in TOUCHDOWN_KINDS:
        g = base.aircraft["landing_gear"]
        pad = (f", within {base.task_options['pad_radius_m']:g} m of the pad" if kind == "landing" else "")
        return (f"at rest on the gear (landed) after a safe touchdown: sink <= {g['safe_sink_rate_mps']:g} m/s, "
                f"ground speed <= {g['safe_ground_speed_mps']:g} m/s, |roll|, |pitch| <= "
                f"{math.degrees(g['safe_attitude_rad']):.0f} deg{pad} ({secs:g} s)")
    return f"reaches the time limit ({secs:g} s) without a termination"


# ---------------------------------------------------------------------------------------------
# One episode's time histories
# ---------------------------------------------------------------------------------------------
@dataclass
class Trace:
    """Time histories of one episode (SI units, rad), one row per agent step after the reset.

    ``cols``: state and derived columns (``t``, ``x``, ``y``, ``z``, ``phi``, ``theta``, ``psi``,
    ``p``, ``q``, ``r``, ``airspeed``, ``height``, ``vn``, ``ve``, ``vd``, ``rotor_frac``,
    ``gear_contacts``, ``wind_n/e/d``, ``engines_running``; for the tracking kinds the errors to
    the env's current target, in the frame of its track (``info["target"]["course"]``, else its
    heading): ``along``, ``cross``, ``down``, ``v_along``, ``v_cross``, ``v_down``, ``dpsi``);
    ``target``: every ``info["target"]`` entry per step."""

    agent: str
    env_id: str
    kind: str
    seed: int
    cols: dict[str, np.ndarray]
    target: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    terminated: bool
    truncated: bool
    reason: str
    touchdown: dict | None
    trim_attitude: np.ndarray
    trim_action: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def t(self) -> np.ndarray:
        return self.cols["t"]


def _meta(env) -> dict[str, Any]:
    base = _base(env)
    ac = base.aircraft
    m: dict[str, Any] = {"aircraft": ac.name, "seconds": episode_seconds(env), "control_hz": base.control_hz,
                         "gusty": base.wind_config is not None, "drivetrain": bool(ac.has_drivetrain),
                         "task_options": dict(base.task_options)}
    if ac.has_landing_gear:
        m["landing_gear"] = {k: float(ac["landing_gear"][k]) for k in
                             ("safe_sink_rate_mps", "crash_sink_rate_mps", "safe_ground_speed_mps",
                              "safe_attitude_rad")}
    return m


def record(env, agent, seed: int, agent_name: str = "") -> Trace:
    """Fly one episode of ``agent`` (an object with ``act`` and ``reset``) on the single env
    ``env`` from ``reset(seed=seed)`` to its end; the time histories."""
    base = _base(env)
    kind = task_kind(env)
    tracking = kind in TRACKING_KINDS
    omega0 = float(base.aircraft["main_rotor"]["omega_rad_s"])
    obs, info = env.reset(seed=seed)
    agent.reset()
    trim = info["trim"]
    trim_a = np.asarray(info["trim_action"], dtype=float).copy()
    names = ["t", "x", "y", "z", "u", "v", "w", "phi", "theta", "psi", "p", "q", "r", "airspeed", "height", "vn",
             "ve", "vd", "rotor_frac", "gear_contacts", "wind_n", "wind_e", "wind_d", "engines_running"]
    if tracking:
        names += ["along", "cross", "down", "v_along", "v_cross", "v_down", "dpsi"]
    rows: list[tuple] = []
    targets: list[dict] = []
    acts: list[np.ndarray] = []
    rewards: list[float] = []
    term = trunc = False
    reason = ""
    while not (term or trunc):
        a = agent.act(obs, info)
        obs, r, term, trunc, info = env.step(a)
        s, tg, w = info["state"], info["target"], info["wind"]
        vn, ve, vd = earth_velocity(np.array([s["phi"], s["theta"], s["psi"]]), np.array([s["u"], s["v"], s["w"]]))
        row = [info["time_s"], s["x"], s["y"], s["z"], s["u"], s["v"], s["w"], s["phi"], s["theta"], s["psi"],
               s["p"], s["q"], s["r"], s["airspeed"], s["height_agl"], vn, ve, vd, s["omega"] / omega0,
               s["gear_contacts"], w["n"], w["e"], w["d"], float(info.get("engines_running", np.nan))]
        if tracking:
            # errors in the frame of the target track (the trim's ground track in forward flight,
            # info["target"]["course"]; the heading where a task gives no course), heading from psi
            chi = tg.get("course", tg["psi"])
            c, sn = math.cos(chi), math.sin(chi)
            dn, de = s["x"] - tg["x"], s["y"] - tg["y"]
            row += [c * dn + sn * de, -sn * dn + c * de, s["z"] - tg["z"], c * vn + sn * ve, -sn * vn + c * ve, vd,
                    math.atan2(math.sin(s["psi"] - tg["psi"]), math.cos(s["psi"] - tg["psi"]))]
        rows.append(tuple(float(v) for v in row))
        targets.append({k: float(v) for k, v in tg.items()})
        acts.append(np.asarray(a, dtype=float).reshape(4))
        rewards.append(float(r))
        if term:
            reason = str(info["termination_reason"])
    d = np.array(rows, dtype=float).reshape(-1, len(names))
    keys = targets[0].keys() if targets else ()
    return Trace(agent=agent_name, env_id=env_name(env), kind=kind, seed=seed,
                 cols={k: d[:, i] for i, k in enumerate(names)},
                 target={k: np.array([tg.get(k, np.nan) for tg in targets]) for k in keys},
                 actions=np.array(acts).reshape(-1, 4), rewards=np.array(rewards), terminated=bool(term),
                 truncated=bool(trunc), reason=reason, touchdown=info.get("touchdown"),
                 trim_attitude=np.array([trim.roll, trim.pitch]), trim_action=trim_a,
                 meta=dict(_meta(env), failure_time_s=_failure_time(info, base)))


def _failure_time(info, base) -> float | None:
    step = info["target"].get("failure_step", -1.0)
    return None if step is None or step < 0 else float(step) / base.control_hz


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else float("nan")


def _max(x: np.ndarray) -> float:
    return float(np.max(np.abs(x))) if x.size else float("nan")


def episode_metrics(tr: Trace, settle_s: float = SETTLE_S) -> dict[str, Any]:
    """The metrics of one episode by its env's own criterion (see the module docstring)."""
    c, tg, kind = tr.cols, tr.target, tr.kind
    n = tr.rewards.size
    out: dict[str, Any] = {"return": float(tr.rewards.sum()), "length": n, "seconds": float(c["t"][-1]) if n else 0.0,
                           "terminated": tr.terminated, "reason": tr.reason, "seed": tr.seed}
    out["control_effort"] = _rms(np.linalg.norm(tr.actions - tr.trim_action, axis=1)) if n else float("nan")
    if kind in TRACKING_KINDS:
        datt = np.stack([c["phi"] - tr.trim_attitude[0], c["theta"] - tr.trim_attitude[1], c["dpsi"]], axis=1)
        out["rms_att_rad"] = _rms(np.linalg.norm(datt, axis=1))
        out["max_heading_error_deg"] = math.degrees(_max(c["dpsi"]))
    ts = min(float(settle_s), 0.5 * tr.meta["seconds"])
    hold = c["t"] >= ts - 1e-9 if n else np.zeros(0, bool)
    finished = tr.truncated and not tr.terminated
    gusty = tr.meta["gusty"]
    if kind == "hover":
        pos = np.sqrt(c["along"] ** 2 + c["cross"] ** 2 + c["down"] ** 2)
        vel = np.sqrt(c["v_along"] ** 2 + c["v_cross"] ** 2 + c["v_down"] ** 2)
        out.update(rms_pos_m=_rms(pos), max_pos_m=_max(pos), max_pos_hold_m=_max(pos[hold]),
                   rms_vel_mps=_rms(vel), rms_speed_mps=_rms(vel), max_alt_m=_max(c["down"]), settle_s=ts)
        radius = GUST_RADIUS_M if gusty else HOVER_RADIUS_M
        out["success"] = bool(finished and out["max_pos_hold_m"] <= radius)
    elif kind == "forward":
        track = np.sqrt(c["cross"] ** 2 + c["down"] ** 2)
        speed = tg["speed_mps"]
        chi = tg["course"] if "course" in tg else tg["psi"]  # the target track (see record)
        dv = np.sqrt((c["vn"] - np.cos(chi) * speed) ** 2 + (c["ve"] - np.sin(chi) * speed) ** 2 + c["vd"] ** 2)
        dair = c["airspeed"] - speed
        out.update(rms_pos_m=_rms(track), max_pos_m=_max(track), max_pos_hold_m=_max(track[hold]),
                   rms_cross_m=_rms(c["cross"]), rms_alt_m=_rms(c["down"]), rms_vel_mps=_rms(dv),
                   rms_speed_mps=_rms(dair), max_airspeed_err_kt=_max(dair[hold]) / KT_TO_MPS,
                   max_alt_m=_max(c["down"][hold]), settle_s=ts)
        if gusty:
            ok = out["max_pos_hold_m"] <= GUST_RADIUS_M
        else:
            ok = out["max_airspeed_err_kt"] <= SPEED_TOL_KT and out["max_alt_m"] <= ALT_TOL_M
        out["success"] = bool(finished and ok)
    elif kind in ("hover_mte", "accel_decel"):
        level = float(tg["mte_level"][-1]) if n else 0.0
        complete = float(tg["complete"][-1]) >= 0.5 if kind == "accel_decel" and n else True
        level = level if (not tr.terminated and complete) else 0.0
        out.update(mte_level=level, desired=bool(level >= 2), adequate=bool(level >= 1), success=bool(level >= 1))
        vel = np.sqrt(c["v_along"] ** 2 + c["v_cross"] ** 2 + c["v_down"] ** 2)
        if kind == "hover_mte":
            pos = np.sqrt(c["along"] ** 2 + c["cross"] ** 2 + c["down"] ** 2)
            out.update(rms_pos_m=_rms(pos), final_pos_m=float(pos[-1]) if n else float("nan"),
                       rms_vel_mps=_rms(vel), rms_speed_mps=_rms(vel), max_alt_m=_max(c["down"]))
        else:
            track = np.sqrt(c["cross"] ** 2 + c["down"] ** 2)
            dspeed = c["v_along"] - tg["speed_mps"]
            out.update(complete=bool(complete), rms_pos_m=_rms(c["cross"]), rms_track_m=_rms(track),
                       rms_speed_mps=_rms(dspeed), rms_vel_mps=_rms(dspeed),
                       max_speed_kt=float(np.max(c["v_along"])) / KT_TO_MPS if n else float("nan"),
                       max_track_m=_max(c["cross"]), max_height_m=float(np.max(c["height"])) if n else float("nan"),
                       end_distance_m=float(np.hypot(c["along"][-1], c["cross"][-1])) if n else float("nan"))
    elif kind == "waypoint":
        reached = float(tg["waypoint_index"][-1]) if n else 0.0
        total = float(tg["n_waypoints"][-1]) if n else float("nan")
        track = np.sqrt(c["cross"] ** 2 + c["down"] ** 2)
        dspeed = c["v_along"] - tg["speed_mps"]
        out.update(waypoints=reached, n_waypoints=total, rms_pos_m=_rms(track), max_pos_m=_max(track),
                   rms_speed_mps=_rms(dspeed), rms_vel_mps=_rms(dspeed),
                   success=bool(reached >= total and tr.reason == "course_complete"))
    elif kind in TOUCHDOWN_KINDS:
        td = tr.touchdown
        out["touched_down"] = td is not None
        out["safe"] = bool(td is not None and td["safe"])
        out["success"] = bool(out["safe"] and tr.reason == "landed")
        sink = c["vd"]
        airborne = c["gear_contacts"] <= 0
        out["max_sink_rate_mps"] = float(np.max(sink[airborne])) if airborne.any() else float("nan")
        after = c["t"] >= (tr.meta.get("failure_time_s") or 0.0)
        rotor = c["rotor_frac"][after & airborne]
        out["min_rotor_pct"] = 100.0 * float(rotor.min()) if rotor.size else float("nan")
        out["max_rotor_pct"] = 100.0 * float(rotor.max()) if rotor.size else float("nan")
        if tr.meta.get("failure_time_s") is not None:
            out["failure_time_s"] = tr.meta["failure_time_s"]
        for k, name in (("sink_rate_mps", "td_sink_mps"), ("ground_speed_mps", "td_ground_speed_mps"),
                        ("time_s", "td_time_s"), ("pad_distance_m", "td_pad_distance_m")):
            if kind == "autorotation" and k == "pad_distance_m":
                continue
            out[name] = float(td[k]) if td is not None and k in td else float("nan")
        out["td_attitude_deg"] = (math.degrees(max(abs(td["roll"]), abs(td["pitch"]))) if td is not None
                                  else float("nan"))
        out["td_failed"] = list(td["failed"]) if td is not None else []
    else:
        out["success"] = bool(finished)
    return out


def run_episode(env, agent, seed: int, settle_s: float = SETTLE_S) -> dict:
    """The metrics (``episode_metrics``) of one episode of ``agent`` on ``env`` from ``seed``."""
    return episode_metrics(record(env, agent, seed), settle_s)


# ---------------------------------------------------------------------------------------------
# Many episodes
# ---------------------------------------------------------------------------------------------
def default_reset_noise(env_id: str, **env_kwargs) -> tuple[dict, str]:
    """(reset noise, where from) for ``evaluate``: the env's own if it has one, else ``EVAL_RESET_NOISE``."""
    env = gym.make(env_id, **env_kwargs)
    try:
        own = dict(_base(env).config.reset_noise)
    finally:
        env.close()
    if own:
        return own, "the env's own"
    return dict(EVAL_RESET_NOISE), "eval's default"


def make_eval_env(env_id: str, video_dir: str | None = None, name_prefix: str = "heligym", **env_kwargs):
    """The single env ``evaluate`` and ``fly`` fly (``video_dir``: recording the first episode)."""
    if video_dir is None:
        return gym.make(env_id, **env_kwargs)
    from gymnasium.wrappers import RecordVideo

    return RecordVideo(gym.make(env_id, render_mode="rgb_array", **env_kwargs), video_dir,
                       episode_trigger=lambda e: e == 0, name_prefix=name_prefix, disable_logger=True)


def training_record(agent: str) -> dict | None:
    """``train.json`` of a learned agent (a pretrained name or a saved model path), else None."""
    from . import PRETRAINED

    if agent in PRETRAINED:
        from importlib import resources

        p = Path(str(resources.files("agents").joinpath(PRETRAINED[agent])))
    else:
        p = Path(agent)
        if not p.exists():
            return None
    if p.is_file():
        p = p.parent
    for folder in (p, p.parent):
        f = folder / "train.json"
        if f.is_file():
            try:
                return json.loads(f.read_text())
            except (OSError, ValueError):
                return None
    return None


def with_policy_action_keywords(agent: str, env_kwargs: dict) -> dict:
    """``env_kwargs`` with a learned policy's response type (``control=`` and the holds its
    ``train.json`` names) filled in where not given, so that a policy trained over ACAH is flown
    over ACAH; given values are kept (``make_agent`` refuses a mismatch with a message)."""
    from . import AGENTS, policy_action_keywords

    if agent in AGENTS:
        return dict(env_kwargs)
    rec = training_record(agent)
    if rec is None:
        return dict(env_kwargs)
    trained = policy_action_keywords(rec)
    return {**{k: v for k, v in trained.items() if k not in env_kwargs}, **env_kwargs}


def evaluate(agent: str, env_id: str, episodes: int = 5, seed: int = 0, video_dir: str | None = None,
             settle_s: float = SETTLE_S, **env_kwargs) -> dict:
    """Mean and spread of the episode metrics of ``agent`` on ``env_id`` (seeds seed..seed+N-1),
    each env by its own criterion (module docstring); ``reset_noise`` left out: the env's own or
    ``EVAL_RESET_NOISE`` (``reset_noise={}``: the exact trim); ``video_dir``: record the first
    episode as MP4 (rendering does not change the dynamics)."""
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise ValueError(f"episodes={episodes!r} must be a positive integer")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed={seed!r} must be a non-negative integer")
    if not (isinstance(settle_s, (int, float)) and math.isfinite(settle_s) and settle_s >= 0):
        raise ValueError(f"settle_s={settle_s!r} must be a non-negative number of seconds")
    env_kwargs = with_policy_action_keywords(agent, env_kwargs)
    noise_source = "given"
    if "reset_noise" not in env_kwargs or env_kwargs["reset_noise"] is None:
        env_kwargs["reset_noise"], noise_source = default_reset_noise(
            env_id, **{k: v for k, v in env_kwargs.items() if k != "reset_noise"})
    env = make_eval_env(env_id, video_dir, name_prefix=Path(str(agent)).name or "agent", **env_kwargs)
    try:
        pilot = make_agent(agent, env)
        traces = [record(env, pilot, seed + k, agent_name=str(agent)) for k in range(episodes)]
        crit = criterion(env, settle_s)
        kind = task_kind(env)
    finally:
        env.close()
    eps = [episode_metrics(t, settle_s) for t in traces]
    out: dict = {"agent": str(agent), "env": env_id, "episodes": int(episodes), "seed": int(seed),
                 "env_kwargs": env_kwargs, "aircraft": traces[0].meta["aircraft"], "kind": kind,
                 "criterion": crit, "reset_noise": dict(env_kwargs["reset_noise"]),
                 "reset_noise_source": noise_source, "episode_seconds": traces[0].meta["seconds"],
                 "gusty": traces[0].meta["gusty"]}
    for key in eps[0]:
        vals = [e.get(key) for e in eps]
        if key in ("seed", "terminated", "success", "reason", "td_failed") or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            continue
        arr = np.array(vals, dtype=float)
        finite = arr[np.isfinite(arr)]
        out[key] = float(finite.mean()) if finite.size else float("nan")
        out[key + "_std"] = float(finite.std()) if finite.size else float("nan")
        if key.startswith("max_"):  # the worst episode
            out[key + "_worst"] = float(finite.max()) if finite.size else float("nan")
    out["success_rate"] = float(np.mean([e["success"] for e in eps]))
    for flag, rate in (("desired", "desired_rate"), ("adequate", "adequate_rate"), ("complete", "complete_rate"),
                       ("safe", "safe_rate"), ("touched_down", "touchdown_rate")):
        if flag in eps[0]:
            out[rate] = float(np.mean([bool(e[flag]) for e in eps]))
    for key in ("rms_pos_m", "rms_vel_mps", "rms_att_rad", "max_pos_m"):  # the table's columns, every env
        out.setdefault(key, float("nan"))
        out.setdefault(key + "_std", float("nan"))
    out["terminations"] = [e["reason"] for e in eps if e["terminated"]]
    out["episode_results"] = eps
    meta = training_record(str(agent))
    if meta is not None:
        out["training"] = {k: meta[k] for k in ("algo", "env", "total_timesteps", "wall_clock_s", "seed")
                           if k in meta}
    return out


# ---------------------------------------------------------------------------------------------
# The benchmark table's row
# ---------------------------------------------------------------------------------------------
ROW_COLUMNS = ("env", "agent", "aircraft", "episodes", "success", "return", "RMS pos [m]", "RMS speed [m/s]",
               "task score", "training")
ROW_HEADER = "| " + " | ".join(ROW_COLUMNS) + " |\n|" + "---|" * len(ROW_COLUMNS)


def _f(x: float, fmt: str) -> str:
    return "-" if x is None or not math.isfinite(x) else format(x, fmt)


def task_score(res: dict) -> str:
    """The env's own score of an ``evaluate`` result, in words (the table's "task score")."""
    kind = res.get("kind", "generic")
    if kind == "hover":
        return f"worst {_f(res.get('max_pos_hold_m_worst'), '.2f')} m from {res.get('settle_s', 0):g} s"
    if kind == "forward":
        if res.get("gusty"):
            return f"worst track error {_f(res.get('max_pos_hold_m_worst'), '.2f')} m from {res.get('settle_s', 0):g} s"
        return (f"worst {_f(res.get('max_airspeed_err_kt_worst'), '.2f')} kt, "
                f"{_f(res.get('max_alt_m_worst'), '.2f')} m from {res.get('settle_s', 0):g} s")
    if kind == "hover_mte":
        return f"desired {100 * res['desired_rate']:.0f} %, adequate {100 * res['adequate_rate']:.0f} %"
    if kind == "accel_decel":
        return (f"desired {100 * res['desired_rate']:.0f} %, adequate {100 * res['adequate_rate']:.0f} %, "
                f"completed {100 * res['complete_rate']:.0f} %")
    if kind == "waypoint":
        return f"waypoints {_f(res['waypoints'], '.1f')} of {_f(res['n_waypoints'], '.0f')}"
    if kind in TOUCHDOWN_KINDS:
        s = (f"safe {100 * res['safe_rate']:.0f} %, sink {_f(res['td_sink_mps'], '.2f')} m/s, "
             f"ground speed {_f(res['td_ground_speed_mps'], '.1f')} m/s")
        if kind == "landing":
            s += f", pad {_f(res['td_pad_distance_m'], '.2f')} m"
        return s
    return "-"


def benchmark_row(res: dict) -> dict[str, Any]:
    """One row of the benchmark table from an ``evaluate`` result: env, agent, aircraft, episodes,
    success rate, return mean and spread, the RMS errors where they apply (NaN where not),
    the task score in words, the training steps and wall time of a learned agent (None for a
    classical one) and the criterion."""
    tr = res.get("training") or {}
    return {"env": res["env"], "agent": res["agent"], "aircraft": res.get("aircraft", ""),
            "episodes": res["episodes"], "success_rate": res["success_rate"],
            "return_mean": res["return"], "return_std": res["return_std"],
            "rms_pos_m": res.get("rms_pos_m", float("nan")), "rms_speed_mps": res.get("rms_speed_mps", float("nan")),
            "task_score": task_score(res), "training_steps": tr.get("total_timesteps"),
            "training_s": tr.get("wall_clock_s"), "training_algo": tr.get("algo"),
            "criterion": res.get("criterion", "")}


def format_row(row: dict[str, Any]) -> str:
    """A ``benchmark_row`` as a markdown table row (columns ``ROW_COLUMNS``, header ``ROW_HEADER``)."""
    steps, secs = row.get("training_steps"), row.get("training_s")
    if steps:
        # DAgger (agents.imitation): the steps are the expert-labelled ones
        what = "DAgger, {}M labelled steps" if row.get("training_algo") == "dagger" else "{}M steps"
        training = what.format(f"{steps / 1e6:.3g}") + (f", {secs:.0f} s" if secs else "")
    else:
        training = "-"
    cells = (row["env"].removeprefix("heligym/"), row["agent"], row["aircraft"], str(row["episodes"]),
             f"{100 * row['success_rate']:.0f} %", f"{row['return_mean']:.1f} +- {row['return_std']:.1f}",
             _f(row["rms_pos_m"], ".3f"), _f(row["rms_speed_mps"], ".3f"), row["task_score"], training)
    return "| " + " | ".join(cells) + " |"
