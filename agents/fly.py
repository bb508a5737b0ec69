"""Fly one episode of an agent on a heligym env: a summary and a plot of the env's own task.

Every env is summarised and plotted by what its task scores (``agents.evaluate.task_kind``),
the errors taken to the env's own reference, ``info["target"]`` (which moves in the mission
tasks): the hover point (Hover-v0, GustRejection-v0), the track and a point moving along it at
the target airspeed (ForwardFlight-v0), the ADS-33 hover point and its desired / adequate box
(HoverMTE-v0), the course, its end point and the reference speed profile (AccelDecel-v0), the
current waypoint and its leg (Waypoint-v0); for Autorotation-v0 and Landing-v0 the height, sink
rate, rotor speed, speeds, collective and (Landing) pad distance, the engine failure and the
touchdown marked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import heligym  # noqa: F401  (registers the environments)
from heligym.physics.units import FT_TO_M, KT_TO_MPS

from . import make_agent
from .evaluate import TOUCHDOWN_KINDS, Trace, make_eval_env, record, with_policy_action_keywords


@dataclass
class Episode:
    """Time histories of one episode (SI units, rad) and its summary."""

    agent: str
    env_id: str
    t: np.ndarray
    pos_err: np.ndarray      # (T, 3) position minus the env's reference (along, cross, down), m; forward
    #                          flight: along-track to a point that moves at the target speed from the start
    attitude: np.ndarray     # (T, 3) phi, theta, psi, rad
    airspeed: np.ndarray     # (T,) m/s
    actions: np.ndarray      # (T, 4) sticks
    wind: np.ndarray         # (T, 3) hub wind NED, m/s
    rewards: np.ndarray      # (T,)
    termination: str
    target_speed: float
    trim_attitude: np.ndarray = field(default_factory=lambda: np.zeros(2))
    hold_along_track: bool = True  # the task holds a point (hover) rather than a track
    speed_along: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (T,) ground speed along track, m/s
    height: np.ndarray = field(default_factory=lambda: np.zeros(0))       # (T,) c.g. height above ground, m
    climb_rate: np.ndarray = field(default_factory=lambda: np.zeros(0))   # (T,) vertical speed, up positive, m/s
    rotor_rpm_pct: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (T,) rotor speed, % of nominal
    touchdown: dict | None = None  # info["touchdown"] of the last step (engine-failure and landing tasks)
    drivetrain: bool = False  # the aircraft's rotor speed is a state
    task_energy: bool = False  # an engine-failure or landing task: the plot shows the energy state
    kind: str = "hover"       # agents.evaluate.task_kind
    trace: Trace | None = None  # every recorded column (agents.evaluate.record)

    # -- summary -----------------------------------------------------------------------------
    def _c(self, key: str) -> np.ndarray:
        return self.trace.cols[key] if self.trace is not None else np.zeros(0)

    def _tg(self, key: str) -> np.ndarray:
        return self.trace.target.get(key, np.zeros(0)) if self.trace is not None else np.zeros(0)

    def summary(self) -> dict[str, float | str]:
        """The numbers the env's task scores (keys per task; see the module docstring)."""
        tr = self.trace
        out: dict[str, float | str] = {
            "agent": self.agent, "env": self.env_id,
            "aircraft": tr.meta["aircraft"] if tr is not None else "",
            "seconds": float(self.t[-1]) if self.t.size else 0.0,
            "termination": self.termination or "none (time limit)",
            "return": float(self.rewards.sum()),
            "mean_reward": float(self.rewards.mean()) if self.rewards.size else 0.0,
        }
        if not self.t.size:
            return out
        k = self.kind
        datt = self.attitude[:, :2] - self.trim_attitude
        if k in ("hover", "forward", "generic"):
            err = self.pos_err if self.hold_along_track else self.pos_err[:, 1:]
            dist = np.linalg.norm(err, axis=1)
            out["max_position_error_m"] = float(dist.max())
            out["rms_position_error_m"] = float(np.sqrt((dist ** 2).mean()))
            if not self.hold_along_track:
                out["max_cross_track_error_m"] = float(np.abs(self.pos_err[:, 1]).max())
                out["max_along_track_error_m"] = float(np.abs(self.pos_err[:, 0]).max())
            out["max_altitude_error_m"] = float(np.abs(self.pos_err[:, 2]).max())
            if self.speed_along.size:  # the task's speed target is the ground speed along the track
                out["max_speed_error_kt"] = float(np.abs(self.speed_along - self.target_speed).max() / KT_TO_MPS)
            if self.target_speed > 0.0:
                out["max_airspeed_error_kt"] = float(np.abs(self.airspeed - self.target_speed).max() / KT_TO_MPS)
            out["max_attitude_change_deg"] = float(np.degrees(np.abs(datt).max()))
        elif k == "hover_mte":
            pos = np.linalg.norm(self.pos_err, axis=1)
            self._level(out)
            for key, name in (("decel_start_s", "decel_start_s"), ("desired_since_s", "desired_since_s"),
                              ("adequate_since_s", "adequate_since_s")):
                v = float(self._tg(key)[-1])
                out[name] = v if v >= 0 else "never"
            out["final_position_error_m"] = float(pos[-1])
            out["final_horizontal_error_m"] = float(np.hypot(self.pos_err[-1, 0], self.pos_err[-1, 1]))
            out["max_altitude_error_m"] = float(np.abs(self.pos_err[:, 2]).max())
            out["max_heading_error_deg"] = float(np.degrees(np.abs(self._c("dpsi")).max()))
            out["time_in_desired_box_s"] = float(np.sum(self._tg("mte_box") >= 2) / self.trace.meta["control_hz"])
        elif k == "accel_decel":
            self._level(out)
            out["complete"] = "yes" if float(self._tg("complete")[-1]) >= 0.5 else "no"
            out["max_speed_kt"] = float(self.speed_along.max() / KT_TO_MPS)
            ref = self._tg("speed_mps")
            out["rms_speed_error_kt"] = float(np.sqrt(np.mean((self.speed_along - ref) ** 2)) / KT_TO_MPS)
            out["max_speed_error_kt"] = float(np.abs(self.speed_along - ref).max() / KT_TO_MPS)
            out["max_track_error_m"] = float(np.abs(self.pos_err[:, 1]).max())
            out["max_height_m"] = float(self.height.max())
            out["max_heading_error_deg"] = float(np.degrees(np.abs(self._c("dpsi")).max()))
            out["end_distance_m"] = float(np.hypot(self.pos_err[-1, 0], self.pos_err[-1, 1]))
        elif k == "waypoint":
            out["waypoints_reached"] = f"{int(self._tg('waypoint_index')[-1])} of {int(self._tg('n_waypoints')[-1])}"
            track = np.linalg.norm(self.pos_err[:, 1:], axis=1)
            out["max_track_error_m"] = float(track.max())
            out["rms_track_error_m"] = float(np.sqrt(np.mean(track ** 2)))
            out["max_height_error_m"] = float(np.abs(self.pos_err[:, 2]).max())
            ref = self._tg("speed_mps")
            out["rms_speed_error_kt"] = float(np.sqrt(np.mean((self.speed_along - ref) ** 2)) / KT_TO_MPS)
            out["max_heading_error_deg"] = float(np.degrees(np.abs(self._c("dpsi")).max()))
            out["final_distance_to_waypoint_m"] = float(self._tg("to_go_m")[-1])
        elif k in TOUCHDOWN_KINDS:
            ft = tr.meta.get("failure_time_s")
            if k == "autorotation":
                out["failure_time_s"] = ft if ft is not None else "none"
            out["start_height_m"] = float(self.height[0])
            airborne = self._c("gear_contacts") <= 0
            out["max_sink_rate_mps"] = float((-self.climb_rate[airborne]).max()) if airborne.any() else 0.0
            after = airborne & (self.t >= (ft or 0.0))
            if self.drivetrain and after.any():
                out["min_rotor_rpm_pct"] = float(self.rotor_rpm_pct[after].min())
                out["max_rotor_rpm_pct"] = float(self.rotor_rpm_pct[after].max())
            if k == "landing":
                out["start_distance_to_pad_m"] = float(np.hypot(*self._pad_offsets()[0]))
        out["max_wind_mps"] = float(np.linalg.norm(self.wind, axis=1).max())
        if k not in TOUCHDOWN_KINDS and self.drivetrain and self.rotor_rpm_pct.size:
            out["min_rotor_rpm_pct"] = float(self.rotor_rpm_pct.min())
            out["max_rotor_rpm_pct"] = float(self.rotor_rpm_pct.max())
        if self.touchdown is not None:
            td = self.touchdown
            out["touchdown_time_s"] = td["time_s"]
            out["touchdown_safe"] = "yes" if td["safe"] else f"no ({', '.join(td['failed'])})"
            out["touchdown_sink_rate_mps"] = td["sink_rate_mps"]
            out["touchdown_ground_speed_mps"] = td["ground_speed_mps"]
            out["touchdown_pitch_deg"] = float(np.degrees(td["pitch"]))
            out["touchdown_roll_deg"] = float(np.degrees(td["roll"]))
            out["touchdown_rotor_rpm_pct"] = 100.0 * td["rotor_speed_frac"]
            if "pad_distance_m" in td:
                out["touchdown_pad_distance_m"] = td["pad_distance_m"]
        elif k in TOUCHDOWN_KINDS:
            out["touchdown"] = "none"
        return out

    def _level(self, out: dict) -> None:
        """``mte_level`` as ``agents.evaluate`` counts it (only for a manoeuvre flown to its end: not
        terminated, AccelDecel stopped at its end point), and the env's level so far beside it."""
        names = {2.0: "desired", 1.0: "adequate"}
        raw = names.get(float(self._tg("mte_level")[-1]), "none")
        done = not self.termination and (self.kind != "accel_decel" or float(self._tg("complete")[-1]) >= 0.5)
        out["mte_level"] = raw if done else "none"
        if not done:
            why = self.termination or "not stopped at the end point"
            out["mte_level_so_far"] = f"{raw} (not counted: {why})"

    def _pad_offsets(self) -> tuple[np.ndarray, np.ndarray]:
        """(pad minus position at the start (forward, right) m, horizontal distance to the pad (T,) m)."""
        px, py = float(self._tg("pad_x")[0]), float(self._tg("pad_y")[0])
        dn, de = px - self._c("x"), py - self._c("y")
        psi0 = float(self.attitude[0, 2])
        fwd0 = math.cos(psi0) * dn[0] + math.sin(psi0) * de[0]
        right0 = -math.sin(psi0) * dn[0] + math.cos(psi0) * de[0]
        return np.array([fwd0, right0]), np.hypot(dn, de)

    # -- plots -------------------------------------------------------------------------------
    def _figure(self, rows: int, cols: int, size: tuple[float, float]):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=size, layout="constrained")
        FigureCanvasAgg(fig)
        return fig, fig.subplots(rows, cols, sharex=cols == 1 or None, squeeze=False)

    def _sticks(self, ax) -> None:
        for k, lab in enumerate(("collective", "longitudinal", "lateral", "pedal")):
            ax.plot(self.t, self.actions[:, k], label=lab)
        ax.set_ylabel("stick [-1, 1]")

    def _title(self, fig, what: str) -> None:
        s = self.summary()
        fig.suptitle(f"{self.agent} on {self.env_id} ({s['aircraft']}): {what}; end: {s['termination']}")

    def _save(self, fig, axes, path, dpi: int = 110) -> Path:
        for a in np.ravel(axes):
            a.grid(alpha=0.3)
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=8, loc="best")
        out = Path(path)
        fig.savefig(out, dpi=dpi)
        return out

    def plot_energy(self, path: "str | Path") -> Path:
        """Height, sink rate, rotor rpm, speeds, collective (and the pad distance on Landing)
        against time, the engine failure and the touchdown marked (autorotation, landing)."""
        landing = self.kind == "landing" and self.trace is not None
        n = 6 if landing else 5
        fig, axes = self._figure(n, 1, (9, 11 if landing else 10))
        ax = axes[:, 0]
        ax[0].plot(self.t, self.height)
        ax[0].set_ylabel("height AGL [m]")
        ax[1].plot(self.t, -self.climb_rate, label="sink rate")
        ax[1].set_ylabel("sink rate [m/s]")
        ax[2].plot(self.t, self.rotor_rpm_pct)
        ax[2].set_ylabel("rotor rpm [%]")
        ax[3].plot(self.t, self.airspeed / KT_TO_MPS, label="airspeed")
        if self.trace is not None:
            ax[3].plot(self.t, np.hypot(self._c("vn"), self._c("ve")) / KT_TO_MPS, label="ground speed")
        ax[3].set_ylabel("speed [kt]")
        ax[4].plot(self.t, self.actions[:, 0])
        ax[4].set_ylabel("collective stick")
        if landing:
            ax[5].plot(self.t, self._pad_offsets()[1])
            ax[5].set_ylabel("distance to pad [m]")
            if self.trace is not None and "pad_radius_m" in self.trace.meta["task_options"]:
                ax[5].axhline(self.trace.meta["task_options"]["pad_radius_m"], color="g", ls="--", lw=1,
                              label="pad radius")
        ax[-1].set_xlabel("time [s]")
        ft = self.trace.meta.get("failure_time_s") if self.trace is not None else None
        if ft is not None:
            for a in ax:
                a.axvline(ft, color="r", ls="--", lw=1)
            ax[0].axvline(ft, color="r", ls="--", lw=1, label="engine failure")
        if self.touchdown is not None:
            for a in ax:
                a.axvline(self.touchdown["time_s"], color="k", ls=":", lw=1)
            ax[0].axvline(self.touchdown["time_s"], color="k", ls=":", lw=1, label="touchdown")
            ax[1].axhline(self.touchdown["limits"]["safe_sink_rate_mps"], color="g", ls="--", lw=1,
                          label="safe sink rate")
            ax[1].plot([self.touchdown["time_s"]], [self.touchdown["sink_rate_mps"]], "ko", ms=4,
                       label="touchdown sink rate")
        if self.trace is not None and self.drivetrain:
            lim = self._rotor_limits()
            if lim is not None:
                for v in lim:
                    ax[2].axhline(100.0 * v, color="g", ls="--", lw=1)
        s = self.summary()
        td = f"touchdown safe: {s['touchdown_safe']}" if "touchdown_safe" in s else "no touchdown"
        self._title(fig, td)
        return self._save(fig, ax, path, dpi=100)

    def _rotor_limits(self):
        try:
            from heligym.physics.aircraft import load_aircraft

            ac = load_aircraft(self.trace.meta["aircraft"])
            key = "power_off_rotor_speed_limits" if self.kind == "autorotation" else "power_on_rotor_speed_limits"
            return tuple(ac["drivetrain"][key])
        except Exception:  # a user aircraft given as a path: no band drawn
            return None

    def plot(self, path: "str | Path") -> Path:
        """The time histories as a PNG, by task: hover and forward flight: position error,
        attitude, sticks and wind; HoverMTE: the errors in the ADS-33 box; AccelDecel: speed
        against the reference, track, height and heading against the limits; Waypoint: the
        ground track and the errors to the current leg; Autorotation and Landing: ``plot_energy``."""
        if self.kind in TOUCHDOWN_KINDS or (self.drivetrain and self.task_energy):
            return self.plot_energy(path)
        if self.kind == "hover_mte":
            return self._plot_hover_mte(path)
        if self.kind == "accel_decel":
            return self._plot_accel_decel(path)
        if self.kind == "waypoint":
            return self._plot_waypoint(path)
        fig, ax = self._figure(2, 2, (11, 8))
        labels = ("along track", "cross track", "down") if self.hold_along_track else (
            "along track (to a point moving at the target speed)", "cross track", "down")
        for k, lab in enumerate(labels):
            ax[0, 0].plot(self.t, self.pos_err[:, k], label=lab)
        ax[0, 0].set_ylabel("position - target [m]")
        for k, lab in enumerate(("roll", "pitch")):
            ax[0, 1].plot(self.t, np.degrees(self.attitude[:, k]), label=lab)
        ax[0, 1].plot(self.t, np.degrees(np.unwrap(self.attitude[:, 2])), label="heading")
        ax[0, 1].set_ylabel("attitude [deg]")
        self._sticks(ax[1, 0])
        for k, lab in enumerate(("north", "east", "down")):
            ax[1, 1].plot(self.t, self.wind[:, k], label=lab)
        ax[1, 1].set_ylabel("wind at rotor hub [m/s]")
        for a in ax[1]:
            a.set_xlabel("time [s]")
        s = self.summary()
        what = "position error" if self.hold_along_track else "track error (cross and down)"
        self._title(fig, f"max {what} {s['max_position_error_m']:.2f} m")
        return self._save(fig, ax, path)

    def _plot_hover_mte(self, path) -> Path:
        from heligym.envs import mte

        fig, ax = self._figure(2, 2, (11, 8))
        des, adq = mte.HOVER_DESIRED_POS_FT * FT_TO_M, mte.HOVER_ADEQUATE_POS_FT * FT_TO_M
        for k, lab in enumerate(("along course", "across course")):
            ax[0, 0].plot(self.t, self.pos_err[:, k], label=lab)
        for v, style in ((des, "--"), (adq, ":")):
            ax[0, 0].axhline(v, color="g" if style == "--" else "orange", ls=style, lw=1)
            ax[0, 0].axhline(-v, color="g" if style == "--" else "orange", ls=style, lw=1)
        ax[0, 0].set_ylabel("position - hover point [m]")
        ax[0, 0].set_ylim(-4 * adq, 4 * adq)
        ax[0, 1].plot(self.t, self.pos_err[:, 2], label="height error (down)")
        hd, ha = mte.HOVER_DESIRED_ALT_FT * FT_TO_M, mte.HOVER_ADEQUATE_ALT_FT * FT_TO_M
        for v, c in ((hd, "g"), (ha, "orange")):
            ax[0, 1].axhline(v, color=c, ls="--", lw=1)
            ax[0, 1].axhline(-v, color=c, ls="--", lw=1)
        ax[0, 1].plot(self.t, np.degrees(self._c("dpsi")), label="heading error [deg]")
        ax[0, 1].set_ylabel("height error [m], heading error [deg]")
        self._sticks(ax[1, 0])
        ax[1, 1].plot(self.t, np.hypot(self._c("v_along"), self._c("v_cross")), label="ground speed [m/s]")
        ax[1, 1].step(self.t, self._tg("mte_box"), where="post", label="box now (2 desired, 1 adequate)")
        ax[1, 1].step(self.t, self._tg("mte_level"), where="post", label="level achieved")
        ax[1, 1].set_ylabel("ground speed [m/s] / ADS-33 box")
        for a in ax[1]:
            a.set_xlabel("time [s]")
        ax[0, 0].set_title("desired box green dashed, adequate orange", fontsize=9)
        self._title(fig, f"ADS-33 hover: {self.summary()['mte_level']}")
        return self._save(fig, ax, path)

    def _plot_accel_decel(self, path) -> Path:
        from heligym.envs import mte

        fig, ax = self._figure(2, 2, (11, 8))
        ax[0, 0].plot(self.t, self.speed_along / KT_TO_MPS, label="ground speed along the course")
        ax[0, 0].plot(self.t, self._tg("speed_mps") / KT_TO_MPS, "--", label="reference speed")
        ax[0, 0].set_ylabel("speed [kt]")
        ax[0, 1].plot(self.t, self.pos_err[:, 1], label="cross-track")
        for v, c in ((mte.ACCEL_DESIRED_TRACK_FT * FT_TO_M, "g"), (mte.ACCEL_ADEQUATE_TRACK_FT * FT_TO_M, "orange")):
            ax[0, 1].axhline(v, color=c, ls="--", lw=1)
            ax[0, 1].axhline(-v, color=c, ls="--", lw=1)
        ax[0, 1].plot(self.t, self.height, label="height AGL")
        for v, c in ((mte.ACCEL_DESIRED_CEILING_FT * FT_TO_M, "g"), (mte.ACCEL_ADEQUATE_CEILING_FT * FT_TO_M,
                                                                     "orange")):
            ax[0, 1].axhline(v, color=c, ls=":", lw=1)
        ax[0, 1].set_ylabel("cross-track, height [m]")
        self._sticks(ax[1, 0])
        ax[1, 1].plot(self.t, np.degrees(self._c("dpsi")), label="heading error [deg]")
        ax[1, 1].plot(self.t, np.degrees(self.attitude[:, 1]), label="pitch [deg]")
        ax[1, 1].plot(self.t, self._tg("to_go_m") / 10.0, label="distance to go / 10 [m]")
        ax[1, 1].set_ylabel("deg, m / 10")
        for a in ax[1]:
            a.set_xlabel("time [s]")
        ax[0, 1].set_title("limits: desired green, adequate orange (dashed track, dotted ceiling)", fontsize=9)
        s = self.summary()
        self._title(fig, f"ADS-33 accel-decel: {s['mte_level']}, complete {s['complete']}")
        return self._save(fig, ax, path)

    def _plot_waypoint(self, path) -> Path:
        fig, ax = self._figure(2, 2, (11, 9))
        a = ax[0, 0]
        a.plot(self._c("y"), self._c("x"), label="ground track")
        xs, ys = np.unique(np.stack([self._tg("x"), self._tg("y")], axis=1), axis=0).T
        cap = self.trace.meta["task_options"].get("capture_radius_m", 0.0)
        from matplotlib.patches import Circle

        for n_, e_ in zip(xs, ys):
            a.add_patch(Circle((e_, n_), cap, fill=False, color="g", lw=1))
        a.plot(ys, xs, "g+", label="waypoints (capture radius)")
        a.plot(self._c("y")[:1], self._c("x")[:1], "ko", label="start")
        a.set_xlabel("east [m]")
        a.set_ylabel("north [m]")
        a.set_aspect("equal", adjustable="datalim")
        ax[0, 1].plot(self.t, self.pos_err[:, 1], label="cross-track to the leg")
        ax[0, 1].plot(self.t, self.pos_err[:, 2], label="height error (down)")
        ax[0, 1].set_ylabel("error to the current leg [m]")
        ax[1, 0].plot(self.t, self.speed_along, label="ground speed along the leg")
        ax[1, 0].plot(self.t, self._tg("speed_mps"), "--", label="leg speed")
        ax[1, 0].step(self.t, self._tg("waypoint_index"), where="post", label="waypoints captured")
        ax[1, 0].set_ylabel("m/s, count")
        self._sticks(ax[1, 1])
        for b in (ax[0, 1], ax[1, 0], ax[1, 1]):
            b.set_xlabel("time [s]")
        self._title(fig, f"waypoints {self.summary()['waypoints_reached']}")
        return self._save(fig, ax, path)


def episode_from_trace(tr: Trace, agent: str) -> Episode:
    """An ``Episode`` (the arrays ``fly`` has always returned) from a recorded ``Trace``."""
    c, tg = tr.cols, tr.target
    n = tr.t.size
    t = tr.t
    hold = tr.kind in ("hover", "hover_mte")
    if tr.kind in ("hover", "forward", "hover_mte", "accel_decel", "waypoint"):
        along = c["along"].copy()
        if tr.kind == "forward":  # to a point moving at the target speed from the start
            along = along - tg["speed_mps"] * t
        pos_err = np.stack([along, c["cross"], c["down"]], axis=1)
        speed_along = c["v_along"]
        target_speed = float(tg["speed_mps"][-1]) if n else 0.0
    else:  # from the start point along the start heading, height change
        psi0 = c["psi"][0] if n else 0.0
        dn, de = c["x"] - (c["x"][0] if n else 0.0), c["y"] - (c["y"][0] if n else 0.0)
        pos_err = np.stack([math.cos(psi0) * dn + math.sin(psi0) * de, -math.sin(psi0) * dn + math.cos(psi0) * de,
                            c["z"] - (c["z"][0] if n else 0.0)], axis=1)
        speed_along = math.cos(psi0) * c["vn"] + math.sin(psi0) * c["ve"]
        target_speed = 0.0
    return Episode(agent, tr.env_id, t, pos_err, np.stack([c["phi"], c["theta"], c["psi"]], axis=1), c["airspeed"],
                   tr.actions, np.stack([c["wind_n"], c["wind_e"], c["wind_d"]], axis=1), tr.rewards, tr.reason,
                   target_speed, tr.trim_attitude, hold_along_track=hold, speed_along=speed_along, height=c["height"],
                   climb_rate=-c["vd"], rotor_rpm_pct=100.0 * c["rotor_frac"], touchdown=tr.touchdown,
                   drivetrain=tr.meta["drivetrain"], task_energy=tr.kind in TOUCHDOWN_KINDS, kind=tr.kind, trace=tr)


def fly(agent: str, env_id: str = "heligym/Hover-v0", seconds: float | None = None, seed: int = 0,
        render: str | None = None, video_dir: str | None = None, **env_kwargs) -> Episode:
    """One seeded episode of ``agent`` (a ``make_agent`` name or model path) on ``env_id``.

    ``seconds=None``: the env id's own episode length (30 s for the tracking envs, 60 s for
    HoverMTE, AccelDecel and Landing, 90 s for Waypoint, 120 s for Autorotation-v0).
    ``render="human"`` shows it in a window; ``video_dir`` records an MP4 there (moviepy). A
    learned policy is flown over the response type it was trained on (its ``train.json``'s
    ``control=`` and holds) unless ``env_kwargs`` names one.
    """
    env_kwargs = with_policy_action_keywords(agent, env_kwargs)
    if seconds is not None:
        env_kwargs["max_episode_seconds"] = seconds
    if video_dir is not None:
        env = make_eval_env(env_id, video_dir, **env_kwargs)
    else:
        import gymnasium as gym

        env = gym.make(env_id, render_mode=render, **env_kwargs)
    try:
        pilot = make_agent(agent, env)
        tr = record(env, pilot, seed, agent_name=str(agent))
    finally:
        env.close()
    return episode_from_trace(tr, str(agent))


def gust_wind(amplitude_mps: float, direction: str, length_m: float | None, duration_s: float | None,
              start_s: float, turbulence: str | None, base: dict | None = None) -> dict | None:
    """A wind config with one 1-cosine gust (and optional Dryden turbulence), added to ``base``
    (an env's default ``wind=`` dict, kept: its turbulence replaced only by ``turbulence``)."""
    wind: dict = dict(base or {})
    if amplitude_mps:
        g = {"shape": "1-cosine", "amplitude_mps": amplitude_mps, "direction": direction, "start_s": start_s}
        g["duration_s" if duration_s is not None else "length_m"] = duration_s if duration_s is not None else length_m
        wind["gusts"] = list(wind.get("gusts", [])) + [g]
    if turbulence:
        wind["turbulence"] = {"model": "dryden", "intensity": turbulence}
    return wind or None
