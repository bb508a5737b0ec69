"""Guidance for the reference controllers: each task's moving reference as position, velocity,
acceleration and heading, for the PID (``agents.pid``) and LQR (``agents.lqr``) to track.

The inner loops of both controllers hold a point, a velocity and a heading; a mission task needs
a path and a speed profile in front of them, the way a flight director or an autopilot's flight
management sits in front of the stability augmentation. ``make_guidance(env)`` picks the guidance
from the env's task (None for the tasks that hold a fixed point or a straight track, Hover-v0,
ForwardFlight-v0 and GustRejection-v0: the controllers' own loops fly those):

* ``HoverMTEGuidance`` (HoverMTE-v0): the entry speed kept on a pursuit path towards the hover
  point (so the deceleration that ADS-33 times starts only at the final stop), then a
  jerk-limited stop (``SCurve``) that ends at rest on the point, then the point held;
* ``AccelDecelGuidance`` (AccelDecel-v0): along the course line a jerk-limited acceleration
  to the target speed, a cruise, and a jerk-limited deceleration that ends at rest on the end
  point (its start placed by the closed form ``SCurve.distance``), then the point held;
* ``WaypointGuidance`` (Waypoint-v0): a reference vehicle flying pursuit paths to the current
  waypoint at the leg's speed with bounded bank (turn radius ``turn_radius``), a speed limit from
  the pursuit circle (``pursuit_radius``) and, when the next waypoint is known, turn anticipation
  (``turn_lead_distance``) with the turn radius bounded so that the fly-by arc passes the
  waypoint inside its capture radius (``corner_cut``).

The approach and flare of Landing-v0 are ``agents.landing`` (its glide path and deceleration
profile drive the same PID), the entry, glide and flare of Autorotation-v0 ``agents.autorotation``.

What guidance reads: ``info["state"]`` and ``info["target"]`` (the task's own reference, here
the hover point, the course end point and speed, the current waypoint and its speed), the env's
documented properties (aircraft, heights, the entry speed of the task) and the trims of the
aircraft model: what an autopilot with a flight plan and a performance model knows. It never reads
the task's internal row.

Units SI and radians; positions NED (north, east, down), the ground at altitude 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from heligym.physics import conventions as cv
from heligym.physics.atmosphere import G0

# ---------------------------------------------------------------------------------------------
# Closed forms
# ---------------------------------------------------------------------------------------------


def turn_radius(speed_mps: float, bank_rad: float) -> float:
    """Radius of a level coordinated turn at ``speed_mps`` and bank ``bank_rad``: V^2 / (g tan phi), m."""
    return speed_mps ** 2 / (G0 * math.tan(bank_rad))


def turn_lead_distance(radius_m: float, course_change_rad: float) -> float:
    """Distance before a corner at which a fly-by turn of ``radius_m`` through ``course_change_rad``
    starts, so that the arc is tangent to both legs: R tan(|dchi| / 2), m."""
    return radius_m * math.tan(0.5 * abs(course_change_rad))


def corner_cut(radius_m: float, course_change_rad: float) -> float:
    """Closest distance of that fly-by arc to the corner: R (1 / cos(|dchi| / 2) - 1), m."""
    return radius_m * (1.0 / math.cos(0.5 * abs(course_change_rad)) - 1.0)


def fly_by_radius(capture_m: float, course_change_rad: float) -> float:
    """Largest fly-by turn radius whose arc passes within ``capture_m`` of the corner (the inverse of
    ``corner_cut``), m; infinite for a straight leg."""
    k = 1.0 / math.cos(0.5 * abs(course_change_rad)) - 1.0
    return math.inf if k <= 1e-12 else capture_m / k


def pursuit_radius(distance_m: float, bearing_off_rad: float) -> float:
    """Radius of the circle tangent to the current course through a point ``distance_m`` away and
    ``bearing_off_rad`` off the course (pure pursuit's path): d / (2 |sin(off)|), m."""
    s = abs(math.sin(bearing_off_rad))
    return math.inf if s < 1e-12 else distance_m / (2.0 * s)


def wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


@dataclass(frozen=True)
class SCurve:
    """Jerk-limited speed change from ``v0`` to ``v1`` (m/s): the acceleration ramps linearly to
    ``a_max`` in ``ramp_s``, holds, and ramps back to zero (a trapezoid; a triangle with a lower peak
    when the change is too small for the plateau). Closed forms: ``duration`` =
    |dv| / a_max + ramp_s; ``distance`` = (v0 + v1) duration / 2 (the acceleration is antisymmetric
    about the midpoint); the peak acceleration is a_max (triangle: sqrt(|dv| a_max / ramp_s))."""

    v0: float
    v1: float
    a_max: float
    ramp_s: float

    @property
    def _shape(self) -> tuple[float, float, float]:
        """(peak acceleration, ramp time, duration)."""
        dv = abs(self.v1 - self.v0)
        if dv == 0.0:
            return 0.0, 0.0, 0.0
        if self.ramp_s <= 0.0:
            return self.a_max, 0.0, dv / self.a_max
        if dv >= self.a_max * self.ramp_s:
            return self.a_max, self.ramp_s, dv / self.a_max + self.ramp_s
        jerk = self.a_max / self.ramp_s
        a = math.sqrt(dv * jerk)
        return a, a / jerk, 2.0 * a / jerk

    @property
    def duration(self) -> float:
        return self._shape[2]

    @property
    def peak_acceleration(self) -> float:
        return self._shape[0]

    @property
    def distance(self) -> float:
        return 0.5 * (self.v0 + self.v1) * self.duration

    def at(self, t: float) -> tuple[float, float, float]:
        """(distance, speed, acceleration) at ``t`` s from the start of the change (held after its end)."""
        a, tau, T = self._shape
        sg = 1.0 if self.v1 >= self.v0 else -1.0
        if T == 0.0:
            return self.v0 * t, self.v0, 0.0
        if t >= T:
            return self.distance + self.v1 * (t - T), self.v1, 0.0
        t = max(t, 0.0)
        j = a / tau if tau > 0.0 else 0.0
        if t <= tau and tau > 0.0:  # ramp up
            return self.v0 * t + sg * j * t ** 3 / 6.0, self.v0 + sg * j * t * t / 2.0, sg * j * t
        if t <= T - tau:  # plateau
            s1 = self.v0 * tau + sg * j * tau ** 3 / 6.0
            v1 = self.v0 + sg * a * tau / 2.0
            dt = t - tau
            return s1 + v1 * dt + sg * a * dt * dt / 2.0, v1 + sg * a * dt, sg * a
        u = T - t  # ramp down, by symmetry from the end
        if tau == 0.0:
            return self.distance - self.v1 * u + sg * a * u * u / 2.0, self.v1 - sg * a * u, sg * a
        return self.distance - (self.v1 * u - sg * j * u ** 3 / 6.0), self.v1 - sg * j * u * u / 2.0, sg * j * u


def stop_acceleration(speed_mps: float, distance_m: float, ramp_s: float) -> float:
    """The ``a_max`` of an ``SCurve`` from ``speed_mps`` to rest that covers exactly ``distance_m``
    (with its plateau): v^2 / (2 d - v ramp_s), m/s^2 (inf when the ramps alone take longer)."""
    den = 2.0 * distance_m - speed_mps * ramp_s
    return math.inf if den <= 0.0 else speed_mps ** 2 / den


# ---------------------------------------------------------------------------------------------
# The reference
# ---------------------------------------------------------------------------------------------
@dataclass
class Reference:
    """What the controllers track: position (NED, m), ground velocity (NED, m/s), acceleration (NED,
    m/s^2), heading (rad) and its rate (rad/s); ``phase`` names the guidance phase."""

    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    psi: float
    r: float = 0.0
    phase: str = ""
    acc_ff: np.ndarray | None = None  # the acceleration to feed forward (a planned profile's, ``lead_s`` ahead)

    @property
    def speed(self) -> float:
        """Horizontal reference speed, m/s (the gain schedule's variable)."""
        return float(math.hypot(self.vel[0], self.vel[1]))

    def frame(self) -> tuple[float, float, float, float]:
        """(forward speed, lateral speed, forward acceleration, lateral acceleration) in the frame of
        the reference heading."""
        c, s = math.cos(self.psi), math.sin(self.psi)
        a = self.acc if self.acc_ff is None else self.acc_ff
        return (c * self.vel[0] + s * self.vel[1], -s * self.vel[0] + c * self.vel[1],
                c * a[0] + s * a[1], -s * a[0] + c * a[1])


def ground_velocity(s) -> np.ndarray:
    """NED ground velocity from ``info["state"]``."""
    return cv.earth_velocity(np.array([s["phi"], s["theta"], s["psi"]]), np.array([s["u"], s["v"], s["w"]]))


# ---------------------------------------------------------------------------------------------
# Trim schedule (feed-forward)
# ---------------------------------------------------------------------------------------------
_TRIMS: dict[bytes, "TrimSchedule"] = {}


@dataclass
class TrimSchedule:
    """Level-flight trims of the aircraft at ``speeds`` (m/s, still air) at a c.g. height above the
    ground (ground effect included, ``heligym.analysis.trim.trim_at_height``): controls (rad),
    sticks, roll and pitch (rad), the 12 rigid-body states; interpolated in forward speed."""

    speeds: np.ndarray
    controls: np.ndarray
    sticks: np.ndarray
    roll: np.ndarray
    pitch: np.ndarray
    states: np.ndarray
    trims: list = field(default_factory=list)

    @classmethod
    def build(cls, aircraft, height_m: float, controls, speeds_kt=(0, 5, 10, 15, 20, 30, 40, 50, 60)):
        from heligym.analysis.trim import trim_at_height

        key = (np.asarray(aircraft.params if hasattr(aircraft, "params") else [], dtype=float).tobytes()
               + str(getattr(aircraft, "source", aircraft.name)).encode() + np.array([height_m, *speeds_kt]).tobytes())
        hit = _TRIMS.get(key)
        if hit is not None:
            return hit
        trims = [trim_at_height(aircraft, float(v), float(height_m)) for v in speeds_kt]
        u = np.array([t.control_vector for t in trims])
        out = cls(speeds=np.asarray(speeds_kt, dtype=float) * cv.KT_TO_MPS, controls=u,
                  sticks=np.clip(np.array([controls.to_sticks(x) for x in u]), -1.0, 1.0),
                  roll=np.array([t.roll for t in trims]), pitch=np.array([t.pitch for t in trims]),
                  states=np.array([t.state[:cv.N_RIGID] for t in trims]), trims=trims)
        _TRIMS[key] = out
        return out

    def at(self, forward_mps: float) -> tuple[np.ndarray, np.ndarray, float, float]:
        """(controls (4,), sticks (4,), roll, pitch) at ``forward_mps`` (clipped to the schedule)."""
        v = min(max(forward_mps, self.speeds[0]), self.speeds[-1])
        ctl = np.array([np.interp(v, self.speeds, self.controls[:, i]) for i in range(4)])
        st = np.array([np.interp(v, self.speeds, self.sticks[:, i]) for i in range(4)])
        return ctl, st, float(np.interp(v, self.speeds, self.roll)), float(np.interp(v, self.speeds, self.pitch))


# ---------------------------------------------------------------------------------------------
# Guidance per task
# ---------------------------------------------------------------------------------------------
class Guidance:
    """Base: ``reset()``; ``reference(info) -> Reference`` once per agent step (``dt`` s)."""

    def __init__(self, env) -> None:
        base = env.unwrapped if hasattr(env, "unwrapped") else env
        self.dt = 1.0 / base.control_hz
        self.base = base
        self.reset()

    def reset(self) -> None:
        self._started = False
        self.t = 0.0

    def reference(self, info) -> Reference:
        s, tg = info["state"], info["target"]
        if not self._started or "trim_action" in info:
            self.reset()
            self._started = True
            self.start(s, tg, info)
        else:
            self.t += self.dt
        return self.step(s, tg, info)

    def start(self, s, tg, info) -> None:  # pragma: no cover - overridden
        raise NotImplementedError

    def step(self, s, tg, info) -> Reference:  # pragma: no cover - overridden
        raise NotImplementedError


class _SpeedTracker:
    """Along-path speed that follows a commanded speed with bounded acceleration and jerk (the
    reference vehicle's throttle): the acceleration towards sign(e) min(a_max, sqrt(2 j |e|)), slewed
    at the jerk j (no overshoot for a step in the command)."""

    def __init__(self, v: float, a_max: float, jerk: float) -> None:
        self.v, self.a, self.a_max, self.jerk = float(v), 0.0, a_max, jerk

    def step(self, v_cmd: float, dt: float) -> tuple[float, float]:
        e = v_cmd - self.v
        a_des = math.copysign(min(self.a_max, math.sqrt(2.0 * self.jerk * abs(e)), abs(e) / dt), e)
        self.a += max(-self.jerk * dt, min(self.jerk * dt, a_des - self.a))
        self.v = max(self.v + self.a * dt, 0.0)
        return self.v, self.a


class _Pursuit:
    """A reference vehicle in the horizontal plane: position, course chi, speed; flies towards a goal
    point with the course rate of pure pursuit (2 V sin(off) / d, the circle through the goal) or
    ``k_chi`` off, whichever is larger, the lateral acceleration bounded by ``a_lat`` and slewed at
    ``lat_jerk``: a large course change is a turn at the bank limit and then a straight line, which
    reaches the goal when its radius is below ``pursuit_radius`` (the goal outside the turn circle)."""

    def __init__(self, pos, chi: float, speed: float, a_max: float, jerk: float, a_lat: float,
                 lat_jerk: float) -> None:
        self.p = np.array(pos[:2], dtype=float)
        self.chi = float(chi)
        self.speed = _SpeedTracker(speed, a_max, jerk)
        self.a_lat, self.lat_jerk = a_lat, lat_jerk
        self.k_chi = 0.5  # course rate per rad of bearing error, 1/s
        self.lat = 0.0  # current lateral (centripetal) acceleration, m/s^2, right positive

    def step(self, goal, v_cmd: float, dt: float):
        """Advance by ``dt`` towards ``goal`` (2,) at the commanded speed; (velocity (2,), acceleration (2,),
        chi_dot)."""
        v, a_long = self.speed.step(v_cmd, dt)
        d = goal[:2] - self.p
        dist = float(math.hypot(d[0], d[1]))
        off = wrap(math.atan2(d[1], d[0]) - self.chi) if dist > 1e-6 else 0.0
        # the course rate of pure pursuit (the circle through the goal) or k_chi times the bearing
        # error, whichever turns harder: a large course change is flown at the bank limit, then straight
        rate = max(abs(2.0 * v * math.sin(off) / max(dist, 1e-6)), self.k_chi * abs(off))
        lat_des = max(-self.a_lat, min(self.a_lat, math.copysign(v * rate, off)))
        self.lat += max(-self.lat_jerk * dt, min(self.lat_jerk * dt, lat_des - self.lat))
        chi_dot = self.lat / max(v, 0.5)
        self.chi = wrap(self.chi + chi_dot * dt)
        c, s = math.cos(self.chi), math.sin(self.chi)
        self.p += v * np.array([c, s]) * dt
        vel = v * np.array([c, s])
        acc = a_long * np.array([c, s]) + self.lat * np.array([-s, c])
        return vel, acc, chi_dot


class HoverMTEGuidance(Guidance):
    """HoverMTE-v0 (ADS-33 hover): hold the entry speed on a pursuit path to the hover point, then stop
    on it with an ``SCurve`` (peak deceleration ``stop_decel_mps2``) that starts where its closed-form
    distance equals the distance left, then hold the point; heading and height: the target's."""

    DEFAULTS = {"stop_decel_mps2": 1.5, "stop_ramp_s": 0.8, "lead_s": 0.5, "a_max_mps2": 1.0, "jerk_mps3": 2.0,
                "a_lat_mps2": 2.0, "lat_jerk_mps3": 4.0}

    def __init__(self, env, **settings) -> None:
        self.g = dict(self.DEFAULTS, **settings)
        super().__init__(env)

    def start(self, s, tg, info) -> None:
        g = self.g
        v = ground_velocity(s)
        # the task's entry speed (its trim speed): kept until the stop so the deceleration begins there
        self.v_entry = max(float(self.base.speed_kt) * cv.KT_TO_MPS, float(math.hypot(v[0], v[1])))
        chi = math.atan2(v[1], v[0]) if math.hypot(v[0], v[1]) > 0.3 else float(tg["psi"])
        self.veh = _Pursuit([s["x"], s["y"]], chi, math.hypot(v[0], v[1]), g["a_max_mps2"], g["jerk_mps3"],
                            g["a_lat_mps2"], g["lat_jerk_mps3"])
        self.goal = np.array([tg["x"], tg["y"], tg["z"]], dtype=float)
        self.z0 = float(s["z"])
        self.stop: SCurve | None = None
        self.phase = "approach"

    def step(self, s, tg, info) -> Reference:
        g = self.g
        self.goal = np.array([tg["x"], tg["y"], tg["z"]], dtype=float)
        zero = np.zeros(3)
        if self.phase == "hold":
            return Reference(self.goal.copy(), zero, zero.copy(), float(tg["psi"]), phase="hold")
        if self.phase == "approach":
            vel, acc, _ = self.veh.step(self.goal, self.v_entry, self.dt)
            v = self.veh.speed.v
            dist = float(np.hypot(*(self.goal[:2] - self.veh.p)))
            trial = SCurve(v, 0.0, g["stop_decel_mps2"], g["stop_ramp_s"])
            if trial.distance >= dist:  # start the stop: along the line to the point, ending on it
                a = min(max(stop_acceleration(v, dist, g["stop_ramp_s"]), 0.5 * g["stop_decel_mps2"]),
                        1.5 * g["stop_decel_mps2"])
                self.stop = SCurve(v, 0.0, a, g["stop_ramp_s"])
                self.stop_t0, self.stop_p0 = self.t, self.veh.p.copy()
                d = self.goal[:2] - self.veh.p
                self.stop_dir = d / max(np.hypot(*d), 1e-9)
                self.stop_len = dist
                self.phase = "stop"
            else:
                pos = np.array([self.veh.p[0], self.veh.p[1], self.goal[2]])
                return Reference(pos, np.array([vel[0], vel[1], 0.0]), np.array([acc[0], acc[1], 0.0]),
                                 float(tg["psi"]), phase="approach")
        # stop
        tt = self.t - self.stop_t0
        if tt >= self.stop.duration:
            self.phase = "hold"
            return Reference(self.goal.copy(), zero, zero.copy(), float(tg["psi"]), phase="hold")
        d, v, a = self.stop.at(tt)
        a_lead = self.stop.at(tt + g["lead_s"])[2]
        frac = min(d / max(self.stop.distance, 1e-9), 1.0)
        p2 = self.stop_p0 + self.stop_dir * frac * self.stop_len
        scale = self.stop_len / max(self.stop.distance, 1e-9)
        return Reference(np.array([p2[0], p2[1], self.goal[2]]), np.r_[self.stop_dir * v * scale, 0.0],
                         np.r_[self.stop_dir * a * scale, 0.0], float(tg["psi"]), phase="stop",
                         acc_ff=np.r_[self.stop_dir * a_lead * scale, 0.0])


class AccelDecelGuidance(Guidance):
    """AccelDecel-v0: along the course line (through the end point along the target heading) an
    ``SCurve`` from rest to the target speed (``accel_mps2``), a cruise, an ``SCurve`` back to rest
    (``decel_mps2``) that starts ``SCurve.distance`` short of the end point and ends on it; then the
    end point held. Height: the start's (the target's ``z``); heading: the course."""

    DEFAULTS = {"accel_mps2": 2.5, "decel_mps2": 2.5, "ramp_s": 1.5, "speed_margin": 1.0, "lead_s": 0.5}

    def __init__(self, env, **settings) -> None:
        self.g = dict(self.DEFAULTS, **settings)
        super().__init__(env)

    def start(self, s, tg, info) -> None:
        g = self.g
        self.psi = float(tg["psi"])
        self.end = np.array([tg["x"], tg["y"], tg["z"]], dtype=float)
        c, sn = math.cos(self.psi), math.sin(self.psi)
        self.u = np.array([c, sn, 0.0])
        # the aircraft's projection on the course line: the profile's start
        d = np.array([s["x"], s["y"]]) - self.end[:2]
        self.length = max(-(c * d[0] + sn * d[1]), 1.0)
        self.v_c = float(tg["speed_mps"]) * g["speed_margin"]
        self.acc = SCurve(0.0, self.v_c, g["accel_mps2"], g["ramp_s"])
        self.dec = SCurve(self.v_c, 0.0, g["decel_mps2"], g["ramp_s"])
        if self.acc.distance + self.dec.distance > self.length:  # too short a course: scale the speed down
            k = math.sqrt(self.length / (self.acc.distance + self.dec.distance))
            self.v_c *= k
            self.acc = SCurve(0.0, self.v_c, g["accel_mps2"], g["ramp_s"])
            self.dec = SCurve(self.v_c, 0.0, g["decel_mps2"], g["ramp_s"])
        self.cruise_s = (self.length - self.acc.distance - self.dec.distance) / max(self.v_c, 1e-9)
        self.t_dec = self.acc.duration + self.cruise_s
        self.t_end = self.t_dec + self.dec.duration

    def along(self, t: float) -> tuple[float, float, float]:
        """(distance from the start, speed, acceleration) of the profile at ``t``."""
        if t <= self.acc.duration:
            return self.acc.at(t)
        if t <= self.t_dec:
            return self.acc.distance + self.v_c * (t - self.acc.duration), self.v_c, 0.0
        if t <= self.t_end:
            d, v, a = self.dec.at(t - self.t_dec)
            return self.acc.distance + self.v_c * self.cruise_s + d, v, a
        return self.length, 0.0, 0.0

    def step(self, s, tg, info) -> Reference:
        d, v, a = self.along(self.t)
        a_lead = self.along(self.t + self.g["lead_s"])[2]
        pos = self.end - self.u * (self.length - d)
        phase = ("accelerate" if self.t <= self.acc.duration else "cruise" if self.t <= self.t_dec
                 else "decelerate" if self.t <= self.t_end else "hold")
        return Reference(pos, self.u * v, self.u * a, self.psi, phase=phase, acc_ff=self.u * a_lead)


NEXT_FIELDS = ("next_x", "next_y", "next_z", "next_psi", "next_speed_mps")


class WaypointGuidance(Guidance):
    """Waypoint-v0: a reference vehicle flies pursuit paths to the current waypoint (``info["target"]``
    ``x, y, z``) at the leg's speed (``speed_mps``), bank at most ``bank_deg`` (lateral acceleration
    g tan(bank)); its speed is held below the speed at which the pursuit circle to the waypoint
    (``pursuit_radius``) is flown at that bank, so it never circles a waypoint; the height follows a
    straight climb or descent to the waypoint's height, arriving with it; the heading is the
    reference's course (rate limited from a hover start).

    Turn anticipation: when ``info["target"]`` also gives the next waypoint (``NEXT_FIELDS``; not in
    heligym's Waypoint-v0 today), the reference turns onto the next leg ``turn_lead_distance`` before
    the waypoint, with the turn radius at most ``fly_by_radius(capture_margin * capture radius,
    course change)`` (the arc passes the waypoint inside the capture radius) and the speed slowed
    (``a_max_mps2``) to the turn's speed, sqrt(R g tan(bank)), before it. Without it the turn begins
    at the capture (a fly-over path).

    ``anchor_m`` (default inf: off): the reference vehicle is pulled back to within that distance
    of the aircraft (horizontally and in height) before each step, so the reference never runs
    away from an aircraft flown by someone else (the expert of ``agents.imitation``, whose labels
    then depend on the aircraft's state and the course, not on a hidden vehicle far away)."""

    DEFAULTS = {"bank_deg": 20.0, "a_max_mps2": 1.5, "jerk_mps3": 1.5, "lat_jerk_mps3": 3.0,
                "yaw_rate_dps": 20.0, "capture_margin": 0.5, "max_climb_mps": 3.0, "min_speed_mps": 2.0,
                "anchor_m": math.inf}

    def __init__(self, env, **settings) -> None:
        self.g = dict(self.DEFAULTS, **settings)
        a = self.g["anchor_m"]
        if isinstance(a, bool) or not isinstance(a, (int, float)) or not a > 0.0:
            raise ValueError(f"anchor_m={a!r} must be a positive distance in m (inf: no anchor)")
        super().__init__(env)
        self.capture_m = float(self.base.task_options.get("capture_radius_m", 10.0))

    def start(self, s, tg, info) -> None:
        g = self.g
        v = ground_velocity(s)
        vh = math.hypot(v[0], v[1])
        d = np.array([tg["x"] - s["x"], tg["y"] - s["y"]])
        chi = math.atan2(v[1], v[0]) if vh > 1.0 else math.atan2(d[1], d[0])
        self.a_lat = G0 * math.tan(math.radians(g["bank_deg"]))
        self.veh = _Pursuit([s["x"], s["y"]], chi, vh, g["a_max_mps2"], g["jerk_mps3"], self.a_lat,
                            g["lat_jerk_mps3"])
        self.z = float(s["z"])
        self.psi = float(s["psi"])
        self.index = int(tg.get("waypoint_index", 0))
        self.anticipating = False

    def _speed_limit(self, goal, dist: float) -> float:
        """Highest speed at which the pursuit circle to ``goal`` is flown at the bank limit."""
        off = wrap(math.atan2(goal[1] - self.veh.p[1], goal[0] - self.veh.p[0]) - self.veh.chi)
        r = pursuit_radius(dist, off)
        return math.sqrt(self.a_lat * r) if math.isfinite(r) else math.inf

    def step(self, s, tg, info) -> Reference:
        g = self.g
        idx = int(tg.get("waypoint_index", 0))
        if idx != self.index:
            self.index = idx
            self.anticipating = False
        wp = np.array([tg["x"], tg["y"], tg["z"]], dtype=float)
        goal, v_leg = wp, float(tg["speed_mps"])
        nxt = None
        if all(k in tg for k in NEXT_FIELDS) and np.isfinite(tg["next_x"]):
            nxt = np.array([tg["next_x"], tg["next_y"], tg["next_z"]], dtype=float)
        if math.isfinite(g["anchor_m"]):
            off = np.array([s["x"], s["y"]], dtype=float) - self.veh.p
            d_off = float(np.hypot(*off))
            if d_off > g["anchor_m"]:
                self.veh.p += off * (1.0 - g["anchor_m"] / d_off)
            dz = float(s["z"]) - self.z
            if abs(dz) > g["anchor_m"]:
                self.z += dz - math.copysign(g["anchor_m"], dz)
        dist = float(np.hypot(*(wp[:2] - self.veh.p)))
        v_cmd = v_leg
        if nxt is not None:
            leg_in = math.atan2(wp[1] - self.veh.p[1], wp[0] - self.veh.p[0])
            leg_out = math.atan2(nxt[1] - wp[1], nxt[0] - wp[0])
            dchi = wrap(leg_out - leg_in)
            r = min(fly_by_radius(g["capture_margin"] * self.capture_m, dchi),
                    turn_radius(max(self.veh.speed.v, g["min_speed_mps"]), math.radians(g["bank_deg"])))
            v_turn = max(math.sqrt(r * self.a_lat), g["min_speed_mps"])
            lead = turn_lead_distance(r, dchi)
            # slow to the turn's speed before the lead point (the speed tracker's deceleration)
            brake = max((self.veh.speed.v ** 2 - v_turn ** 2) / (2.0 * g["a_max_mps2"]), 0.0)
            if dist <= lead + brake + self.veh.speed.v * g["a_max_mps2"] / g["jerk_mps3"]:
                v_cmd = min(v_cmd, v_turn)
            if dist <= lead or self.anticipating:
                self.anticipating = True
                goal = nxt
                v_cmd = min(float(tg["next_speed_mps"]), max(v_turn, self.veh.speed.v))
        gdist = float(np.hypot(*(goal[:2] - self.veh.p)))
        v_cmd = max(min(v_cmd, 0.8 * self._speed_limit(goal, gdist)), g["min_speed_mps"])
        vel, acc, chi_dot = self.veh.step(goal, v_cmd, self.dt)
        vh = self.veh.speed.v
        # height: a straight line to the waypoint's height, arriving with the horizontal distance
        tgo = gdist / max(vh, 0.5)
        vz = max(-g["max_climb_mps"], min(g["max_climb_mps"], (goal[2] - self.z) / max(tgo, 1.0)))
        self.z += vz * self.dt
        # heading: the reference course, rate limited (a hover start turns towards the first leg)
        rate = math.radians(g["yaw_rate_dps"])
        dpsi = wrap(self.veh.chi - self.psi)
        r_ref = max(-rate, min(rate, dpsi / self.dt))
        if abs(dpsi) < 1e-3:
            r_ref = chi_dot
        self.psi = wrap(self.psi + r_ref * self.dt)
        return Reference(np.array([self.veh.p[0], self.veh.p[1], self.z]), np.array([vel[0], vel[1], vz]),
                         np.array([acc[0], acc[1], 0.0]), self.psi, r=r_ref,
                         phase="turn" if self.anticipating else "leg")


def guidance_kind(env) -> str | None:
    """The guidance an env's task needs: "hover_mte", "accel_decel", "waypoint", or None (a fixed
    point or a straight track: the controllers' own loops)."""
    base = env.unwrapped if hasattr(env, "unwrapped") else env
    task = getattr(getattr(base, "config", None), "task", None)
    if task is None:
        return None
    mte = task.attributes.get("mte")
    if mte == "hover":
        return "hover_mte"
    if mte == "acceleration_deceleration":
        return "accel_decel"
    if "waypoint_index" in {f for f, _ in task.target_fields}:
        return "waypoint"
    return None


GUIDANCE = {"hover_mte": HoverMTEGuidance, "accel_decel": AccelDecelGuidance, "waypoint": WaypointGuidance}


def make_guidance(env, **settings) -> Guidance | None:
    """The guidance of ``env``'s task (``guidance_kind``), or None where the controller's own loops
    fly the task; a vector env gets None (the guidance keeps one episode's state)."""
    kind = guidance_kind(env)
    if kind is None or getattr(env, "num_envs", 1) != 1:
        return None
    unknown = sorted(set(settings) - set(GUIDANCE[kind].DEFAULTS))
    if unknown:
        raise ValueError(f"guidance settings {unknown} are unknown to {GUIDANCE[kind].__name__}; "
                         f"it has {sorted(GUIDANCE[kind].DEFAULTS)}")
    return GUIDANCE[kind](env, **settings)
