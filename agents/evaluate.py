"""Evaluate an agent on a heligym env over seeded episodes: a table of task metrics.

Metrics per episode (SI units; degrees and knots only in the printed table): return, length,
termination, RMS position error (hover: 3-D distance to the target; forward flight:
cross-track and altitude), RMS velocity error (ground velocity minus target velocity), RMS
attitude deviation from the trim attitude (roll, pitch and heading error), control effort
(RMS stick deviation from the trim sticks) and success. Success: the episode reaches its time
limit and stays inside the task tolerance: hover within ``HOVER_RADIUS_M`` of the target,
forward flight within ``SPEED_TOL_KT`` of the target airspeed and ``ALT_TOL_M`` of the target
altitude (the issue's PID/LQR criteria); in gusts the same, with the position radius
``GUST_RADIUS_M`` (gusts move the air itself).
"""

from __future__ import annotations

import math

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


def run_episode(env, agent, seed: int) -> dict:
    obs, info = env.reset(seed=seed)
    agent.reset()
    trim_a = np.asarray(info["trim_action"], dtype=float)
    trim = info["trim"]
    forward = info["target"]["speed_mps"] > 0
    gusty = env.unwrapped.wind_config is not None
    pos2 = vel2 = att2 = ctl2 = 0.0
    max_pos = max_dv = max_dz = 0.0
    ret, n, term, reason = 0.0, 0, False, ""
    done = False
    while not done:
        a = agent.act(obs, info)
        obs, r, term, trunc, info = env.step(a)
        s, t = info["state"], info["target"]
        c, sn = math.cos(t["psi"]), math.sin(t["psi"])
        dn, de, dz = s["x"] - t["x"], s["y"] - t["y"], s["z"] - t["z"]
        cross = -sn * dn + c * de
        e_pos = math.sqrt(cross * cross + dz * dz + (0.0 if forward else (c * dn + sn * de) ** 2))
        v_body = np.array([s["u"], s["v"], s["w"]])
        v_ned = earth_velocity((s["phi"], s["theta"], s["psi"]), v_body)
        dv = v_ned - np.array([c * t["speed_mps"], sn * t["speed_mps"], 0.0])
        dpsi = math.atan2(math.sin(s["psi"] - t["psi"]), math.cos(s["psi"] - t["psi"]))
        datt = math.sqrt((s["phi"] - trim.roll) ** 2 + (s["theta"] - trim.pitch) ** 2 + dpsi**2)
        pos2 += e_pos**2
        vel2 += float(dv @ dv)
        att2 += datt**2
        ctl2 += float(np.sum((np.asarray(a, dtype=float) - trim_a) ** 2))
        max_pos = max(max_pos, e_pos)
        max_dv = max(max_dv, abs(s["airspeed"] - t["speed_mps"]) / KT_TO_MPS)
        max_dz = max(max_dz, abs(dz))
        ret += r
        n += 1
        done = term or trunc
        reason = info["termination_reason"] if term else ""
    if forward:
        ok = max_dv <= SPEED_TOL_KT and max_dz <= ALT_TOL_M if not gusty else max_pos <= GUST_RADIUS_M
    else:
        ok = max_pos <= (GUST_RADIUS_M if gusty else HOVER_RADIUS_M)
    return {"return": ret, "length": n, "terminated": bool(term), "reason": reason,
            "rms_pos_m": math.sqrt(pos2 / n), "rms_vel_mps": math.sqrt(vel2 / n), "rms_att_rad": math.sqrt(att2 / n),
            "control_effort": math.sqrt(ctl2 / n), "max_pos_m": max_pos, "max_airspeed_err_kt": max_dv,
            "success": bool(ok and not term)}


def evaluate(agent: str, env_id: str, episodes: int = 5, seed: int = 0, video_dir: str | None = None,
             **env_kwargs) -> dict:
    """Mean and spread of the episode metrics of ``agent`` on ``env_id`` (seeds seed..seed+N-1);
    ``video_dir``: record the first episode as MP4 (rendering does not change the dynamics)."""
    if video_dir is not None:
        from gymnasium.wrappers import RecordVideo

        env = RecordVideo(gym.make(env_id, render_mode="rgb_array", **env_kwargs), video_dir,
                          episode_trigger=lambda e: e == 0, name_prefix=f"{agent}", disable_logger=True)
    else:
        env = gym.make(env_id, **env_kwargs)
    pilot = make_agent(agent, env)
    eps = [run_episode(env, pilot, seed + k) for k in range(episodes)]
    env.close()
    out: dict = {"agent": agent, "env": env_id, "episodes": episodes, "seed": seed, "env_kwargs": env_kwargs}
    for key in ("return", "length", "rms_pos_m", "rms_vel_mps", "rms_att_rad", "control_effort", "max_pos_m"):
        vals = np.array([e[key] for e in eps], dtype=float)
        out[key] = float(vals.mean())
        out[key + "_std"] = float(vals.std())
    out["success_rate"] = float(np.mean([e["success"] for e in eps]))
    out["terminations"] = [e["reason"] for e in eps if e["terminated"]]
    return out
