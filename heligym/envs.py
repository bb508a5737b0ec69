"""Gymnasium environments: ``heligym/Hover-v0`` and ``heligym/ForwardFlight-v0``.

Thin ``Env`` classes over the compiled dynamics (``heligym.dynamics``) and the batched task
kernels (``heligym.tasks``). The vector environment (``heligym.vector``) runs the same kernels
and the same reset code over N rows. Resets start *exactly trimmed*: the state of the trim
solver, so holding ``info["trim_action"]`` keeps the aircraft in steady flight.

Action: ``Box(-1, 1, (4,), float32)`` sticks (collective, longitudinal, lateral, pedal), mapped
linearly onto the aircraft file's control ranges: ``control = mid + a * (max - min) / 2`` for
(theta0, theta1s, theta1c, theta0T), so +1 is each control's maximum (more collective; aft disc
tilt, nose up; disc tilt to port; more tail-rotor thrust, nose left). Out-of-range actions are
clipped to [-1, 1]; NaN or inf raise ``ValueError`` naming the element.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from . import conventions as cv
from . import params as ip
from . import tasks as tk
from .aircraft import Aircraft, load_aircraft, pack_params
from .dynamics import derivative
from .trim import TrimResult, trim
from .wind import WindConfig, WindField, make_field, parse_wind

GROUND_ALTITUDE_M = 0.0
STATE_INFO_NAMES = ("x", "y", "z", "u", "v", "w", "p", "q", "r", "phi", "theta", "psi")
_STATE_INFO_INDEX = (cv.XN, cv.YE, cv.ZD, cv.U, cv.V, cv.W, cv.P, cv.Q, cv.R, cv.PHI, cv.THETA, cv.PSI)
# rotor and flight outputs in info["state"] (SI units, rad), from conventions.AUX_NAMES
OUTPUT_INFO_NAMES = cv.AUX_NAMES
NOISE_KEYS = ("position_m", "velocity_mps", "attitude_deg", "rates_dps")
RESET_OPTION_KEYS = ("speed_kt", "randomize")


@dataclass(frozen=True)
class EnvConfig:
    """Validated environment settings shared by the single and the vector env."""

    aircraft: Aircraft
    kind: float
    speed_kt: float
    height_m: float
    control_hz: int
    physics_hz: int
    max_steps: int
    reset_noise: dict = field(default_factory=dict)
    mass_range: tuple[float, float] | None = None
    cg_range_m: tuple[float, float] | None = None
    reward_scales: tuple = (2.0, 2.0, 0.1, 0.3, 0.3)
    reward_weights: tuple = (0.4, 0.2, 0.2, 0.1, 0.1)
    max_attitude_deg: float = 60.0
    max_distance_m: float = 100.0
    wind: WindConfig | None = None

    @property
    def dt(self) -> float:
        return 1.0 / self.physics_hz

    @property
    def n_sub(self) -> int:
        return self.physics_hz // self.control_hz


def _positive_int(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}={value!r} must be an integer (Hz)")
    if value <= 0:
        raise ValueError(f"{name}={value!r} must be positive")
    return int(value)


def _finite(name: str, value: Any, positive: bool = False, nonneg: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"{name}={value!r} must be a number")
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0) or (nonneg and v < 0):
        cond = "positive" if positive else "non-negative" if nonneg else "finite"
        raise ValueError(f"{name}={value!r} must be finite and {cond}")
    return v


def make_config(
    kind: float,
    aircraft: "str | Aircraft" = "bo105",
    speed_kt: float = 0.0,
    height_m: float = 20.0,
    control_hz: int = 50,
    physics_hz: int = 100,
    max_episode_seconds: float = 30.0,
    wind: Any = None,
    reset_noise: dict | None = None,
    mass_range: tuple[float, float] | None = None,
    cg_range_m: tuple[float, float] | None = None,
    reward_scales: tuple | None = None,
    reward_weights: tuple | None = None,
    max_attitude_deg: float = 60.0,
    max_distance_m: float = 100.0,
) -> EnvConfig:
    """Validate the constructor keywords (errors name the field and the value)."""
    ac = load_aircraft(aircraft)
    chz = _positive_int("control_hz", control_hz)
    phz = _positive_int("physics_hz", physics_hz)
    if phz % chz != 0:
        raise ValueError(f"physics_hz={phz} must be an integer multiple of control_hz={chz}")
    secs = _finite("max_episode_seconds", max_episode_seconds, positive=True)
    wind_cfg = parse_wind(wind)
    if wind_cfg is not None and wind_cfg.is_calm:
        wind_cfg = None
    noise = dict(reset_noise or {})
    for k, v in noise.items():
        if k not in NOISE_KEYS:
            raise ValueError(f"reset_noise key {k!r} is unknown; expected one of {NOISE_KEYS}")
        _finite(f"reset_noise[{k!r}]", v, nonneg=True)
    for name, rng in (("mass_range", mass_range), ("cg_range_m", cg_range_m)):
        if rng is not None:
            if len(rng) != 2 or not float(rng[0]) <= float(rng[1]):
                raise ValueError(f"{name}={rng!r} must be (low, high) with low <= high")
    if mass_range is not None and float(mass_range[0]) <= 0:
        raise ValueError(f"mass_range={mass_range!r}: masses are fractions of the nominal, > 0")
    cfg = EnvConfig(
        aircraft=ac, kind=kind, speed_kt=_finite("speed_kt", speed_kt, nonneg=True),
        height_m=_finite("height_m", height_m, positive=True), control_hz=chz, physics_hz=phz,
        max_steps=max(1, int(round(secs * chz))), reset_noise=noise,
        mass_range=None if mass_range is None else (float(mass_range[0]), float(mass_range[1])),
        cg_range_m=None if cg_range_m is None else (float(cg_range_m[0]), float(cg_range_m[1])),
        reward_scales=tuple(reward_scales) if reward_scales is not None else EnvConfig.reward_scales,
        reward_weights=tuple(reward_weights) if reward_weights is not None else EnvConfig.reward_weights,
        max_attitude_deg=_finite("max_attitude_deg", max_attitude_deg, positive=True),
        max_distance_m=_finite("max_distance_m", max_distance_m, positive=True),
        wind=wind_cfg,
    )
    tk.make_task_row(kind, np.zeros(3), 0.0, 0.0, (0.0, 0.0), np.zeros(4), ac.control_ranges,
                     cfg.reward_scales, cfg.reward_weights)  # validates scales and weights
    return cfg


def check_reset_options(cfg: EnvConfig, options: dict | None) -> tuple[float, bool]:
    """(speed_kt, randomize) from reset options; unknown keys or bad values raise."""
    if options is None:
        return cfg.speed_kt, bool(cfg.reset_noise or cfg.mass_range or cfg.cg_range_m)
    if not isinstance(options, dict):
        raise TypeError(f"options={options!r} must be a dict")
    for k in options:
        if k not in RESET_OPTION_KEYS:
            raise ValueError(f"reset option {k!r} is unknown; expected one of {RESET_OPTION_KEYS}")
    speed = cfg.speed_kt
    if "speed_kt" in options:
        if cfg.kind == tk.KIND_HOVER:
            raise ValueError("reset option 'speed_kt' is for ForwardFlight-v0; Hover-v0 hovers")
        speed = _finite("options['speed_kt']", options["speed_kt"], nonneg=True)
    randomize = options.get("randomize", bool(cfg.reset_noise or cfg.mass_range or cfg.cg_range_m))
    if not isinstance(randomize, (bool, np.bool_)):
        raise TypeError(f"options['randomize']={randomize!r} must be a bool")
    return speed, bool(randomize)


class TrimCache:
    """Trims by condition, so repeated resets never solve the same trim twice."""

    def __init__(self) -> None:
        self._cache: dict[tuple, TrimResult] = {}

    def get(self, ac: Aircraft, speed_kt: float, height_m: float) -> TrimResult:
        key = (speed_kt, height_m)
        t = self._cache.get(key)
        if t is None:
            t = trim(ac, speed_kt=speed_kt, altitude_m=GROUND_ALTITUDE_M + height_m, height_agl_m=height_m)
            self._cache[key] = t
        return t


def initial_condition(cfg: EnvConfig, cache: TrimCache, rng: np.random.Generator, speed_kt: float,
                      randomize: bool):
    """Reset state, parameters, task row and trim for one environment (shared by both envs).

    Draws from ``rng`` in a fixed order only when ``randomize``: mass, c.g., then the noise on
    position, velocity, attitude and rates (uniform within +-range).
    """
    ac = cfg.aircraft
    if randomize and (cfg.mass_range or cfg.cg_range_m):
        changes = {}
        if cfg.mass_range:
            f = float(rng.uniform(*cfg.mass_range))
            changes["mass.mass_kg"] = ac.mass_kg * f
        if cfg.cg_range_m:
            dx = float(rng.uniform(*cfg.cg_range_m))
            hub = list(ac["main_rotor"]["hub_position_m"])
            hub[0] -= dx  # c.g. moved forward by dx: the hub moves aft relative to it
            changes["main_rotor.hub_position_m"] = hub
        ac = ac.replace(**changes)
        t = trim(ac, speed_kt=speed_kt, altitude_m=GROUND_ALTITUDE_M + cfg.height_m, height_agl_m=cfg.height_m)
    else:
        t = cache.get(ac, speed_kt, cfg.height_m)
    x = t.state.copy()
    x[cv.XN] = 0.0
    x[cv.YE] = 0.0
    target = x[cv.XN:cv.ZD + 1].copy()
    rngs = ac.control_ranges
    trim_action = ((t.control_vector - rngs.mean(axis=1)) / (0.5 * (rngs[:, 1] - rngs[:, 0]))).astype(np.float32)
    task = tk.make_task_row(
        cfg.kind, target, t.state[cv.PSI], speed_kt * cv.KT_TO_MPS if cfg.kind == tk.KIND_FORWARD else 0.0,
        (t.roll, t.pitch), trim_action, rngs, cfg.reward_scales, cfg.reward_weights,
        math.radians(cfg.max_attitude_deg), cfg.max_distance_m,
    )
    if randomize and cfg.reset_noise:
        n = cfg.reset_noise
        x[cv.XN:cv.ZD + 1] += rng.uniform(-1, 1, 3) * n.get("position_m", 0.0)
        x[cv.U:cv.W + 1] += rng.uniform(-1, 1, 3) * n.get("velocity_mps", 0.0)
        x[cv.PHI:cv.PSI + 1] += rng.uniform(-1, 1, 3) * math.radians(n.get("attitude_deg", 0.0))
        x[cv.P:cv.R + 1] += rng.uniform(-1, 1, 3) * math.radians(n.get("rates_dps", 0.0))
    return x, t.params, task, t, trim_action


def check_action(action: Any, shape: tuple[int, ...]) -> np.ndarray:
    """float64 copy of ``action`` clipped to [-1, 1]; ValueError naming a NaN/inf element."""
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"action={action!r} cannot be converted to float: {exc}") from exc
    if a.shape != shape:
        raise ValueError(f"action has shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        idx = tuple(int(i) for i in np.argwhere(~np.isfinite(a))[0])
        where = idx[0] if len(idx) == 1 else idx
        raise ValueError(f"action[{where}]={a[idx]} is not finite")
    return np.clip(a, -1.0, 1.0)


def make_wind_field(cfg: EnvConfig, n: int) -> WindField | None:
    """The wind field for ``n`` rows of this configuration (None in calm air)."""
    if cfg.wind is None:
        return None
    return make_field(cfg.wind, n, 1.0 / cfg.control_hz, pack_params(cfg.aircraft))


def wind_info(wind: np.ndarray) -> dict[str, float]:
    """info["wind"]: the air velocity at the main-rotor hub (NED, m/s) and the rotational
    turbulence (body, rad/s)."""
    h = cv.WIND_HUB
    return {"n": float(wind[h]), "e": float(wind[h + 1]), "d": float(wind[h + 2]),
            "p": float(wind[cv.WIND_P]), "q": float(wind[cv.WIND_Q]), "r": float(wind[cv.WIND_R])}


def target_info(task: np.ndarray) -> dict[str, float]:
    """info["target"]: the task's target point (NED, m), heading (rad) and airspeed (m/s)."""
    return {"x": float(task[tk.T_XN]), "y": float(task[tk.T_YE]), "z": float(task[tk.T_ZD]),
            "psi": float(task[tk.T_PSI]), "speed_mps": float(task[tk.T_SPEED])}


def state_info(x: np.ndarray, aux: np.ndarray) -> dict[str, float]:
    """info["state"]: the physical state and rotor outputs as floats (SI units, rad)."""
    d = dict(zip(STATE_INFO_NAMES, x[list(_STATE_INFO_INDEX)].tolist()))
    d.update(zip(OUTPUT_INFO_NAMES, aux.tolist()))
    return d


class SimCore:
    """The simulation of N rows that both environments run: arrays, resets, one agent step.

    ``parallel`` picks the parallel compilation of the task kernels (vector env) or the serial
    one (single env); both come from one source (``heligym.tasks``) and give identical numbers.
    """

    def __init__(self, cfg: EnvConfig, n: int, parallel: bool) -> None:
        self.cfg = cfg
        self.n = n
        self._step_kernel = tk.env_step_parallel if parallel else tk.env_step
        self._observe_kernel = tk.env_observe
        self.cache = TrimCache()
        self.x = np.zeros((n, cv.N_STATE))
        self.x_next = np.zeros((n, cv.N_STATE))
        self.aux = np.zeros((n, cv.N_AUX))
        self.prm = np.zeros((n, pack_params(cfg.aircraft).size))
        self.wind = np.zeros((n, cv.N_WIND))
        self.task = np.zeros((n, tk.N_TASK))
        self.obs = np.zeros((n, tk.N_OBS))
        self.terms = np.zeros((n, tk.N_TERMS))
        self.reward = np.zeros(n)
        self.code = np.zeros(n, np.int64)
        self.action = np.zeros((n, 4))
        self.steps = np.zeros(n, np.int64)
        self.trim_actions = np.zeros((n, 4), np.float32)
        self.trims: list[TrimResult | None] = [None] * n
        self.field = make_wind_field(cfg, n)

    def reset_row(self, i: int, rng: np.random.Generator, options: dict | None) -> None:
        """Reset row ``i`` to its trimmed initial condition (draws from ``rng`` in a fixed order)."""
        speed, randomize = check_reset_options(self.cfg, options)
        x, prm, task, t, trim_action = initial_condition(self.cfg, self.cache, rng, speed, randomize)
        self.x[i], self.prm[i], self.task[i] = x, prm, task
        self.action[i] = trim_action
        self.trim_actions[i] = trim_action
        self.trims[i] = t
        self.steps[i] = 0
        sl = slice(i, i + 1)  # basic slices: the kernels write into the arrays themselves
        if self.field is not None:
            self.field.reset_row(i, rng, speed * cv.KT_TO_MPS, self.cfg.height_m, task[tk.T_PSI])
            w = np.zeros((self.n, cv.N_WIND))
            self.field.wind(-self.x[:, cv.ZD] - GROUND_ALTITUDE_M, w)
            self.wind[sl] = w[sl]
        # outputs (rotor state, height) at the reset state: one derivative evaluation
        derivative(self.x[i], t.control_vector, self.wind[i], self.prm[i], np.empty(cv.N_STATE), self.aux[i])
        self._observe_kernel(self.x[sl], self.aux[sl], self.task[sl], self.action[sl], self.obs[sl],
                             self.terms[sl], self.reward[sl])

    def step(self, actions: np.ndarray) -> None:
        """One agent step of every row with clipped sticks ``actions`` (N, 4)."""
        self.action[:] = actions
        cfg = self.cfg
        if self.field is not None:  # wind at the start of the step, held over it
            self.field.wind(-self.x[:, cv.ZD] - GROUND_ALTITUDE_M, self.wind)
        self._step_kernel(self.x, self.action, self.wind, self.prm, self.task, cfg.dt, cfg.n_sub,
                          self.x_next, self.aux, self.obs, self.reward, self.terms, self.code)
        self.x, self.x_next = self.x_next, self.x
        self.steps += 1
        if self.field is not None:
            self.field.advance()


class CoreViews:
    """Read access to the core's arrays under the names tools and tests use."""

    _core: SimCore

    @property
    def _x(self) -> np.ndarray:
        return self._core.x

    @property
    def _aux(self) -> np.ndarray:
        return self._core.aux

    @property
    def _prm(self) -> np.ndarray:
        return self._core.prm

    @property
    def _wind(self) -> np.ndarray:
        return self._core.wind

    @property
    def _task(self) -> np.ndarray:
        return self._core.task

    @property
    def _action(self) -> np.ndarray:
        return self._core.action

    @property
    def _field(self) -> WindField | None:
        return self._core.field


class HeliEnv(CoreViews, gym.Env):
    """Base environment; use ``HoverEnv`` or ``ForwardFlightEnv`` (or ``gymnasium.make``)."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    kind = tk.KIND_HOVER

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        self.config = make_config(self.kind, **kwargs)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} must be one of {self.metadata['render_modes']} or None")
        self.render_mode = render_mode
        self.metadata = dict(self.metadata, render_fps=self.config.control_hz)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.observation_space = gym.spaces.Box(-tk.OBS_LIMIT, tk.OBS_LIMIT, (tk.N_OBS,), np.float32)
        self.obs_names = tk.OBS_NAMES
        self._core = SimCore(self.config, 1, parallel=False)
        self._trail: deque = deque(maxlen=250)
        self._renderer = None

    # -- gymnasium API -------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        core = self._core
        core.reset_row(0, self.np_random, options)
        t, trim_action = core.trims[0], core.trim_actions[0]
        self._trail.clear()
        self._trail.append(self._x[0, cv.XN:cv.ZD + 1].copy())
        info = {"trim": t, "trim_action": trim_action.copy(), "state": state_info(self._x[0], self._aux[0]),
                "wind": wind_info(self._wind[0]), "target": target_info(self._task[0]), "time_s": 0.0}
        if self.render_mode == "human":
            self.render()
        return core.obs[0].astype(np.float32), info

    def step(self, action):
        core = self._core
        core.step(check_action(action, (4,))[None, :])
        cfg = self.config
        steps = int(core.steps[0])
        code = int(core.code[0])
        terminated = code != tk.NOT_DONE
        truncated = (not terminated) and steps >= cfg.max_steps
        self._trail.append(self._x[0, cv.XN:cv.ZD + 1].copy())
        info = {
            "state": state_info(self._x[0], self._aux[0]),
            "reward_terms": dict(zip(tk.TERM_NAMES, core.terms[0].tolist())),
            "termination_reason": tk.TERMINATION_REASONS[code],
            "wind": wind_info(self._wind[0]),
            "target": target_info(self._task[0]),
            "time_s": steps / cfg.control_hz,
        }
        if self.render_mode == "human":
            self.render()
        return core.obs[0].astype(np.float32), float(core.reward[0]), terminated, truncated, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        from .render import Frame, Renderer

        if self._renderer is None:
            self._renderer = Renderer(640, 480, mode=self.render_mode, fps=self.config.control_hz)
        return self._renderer.draw(self._frame(Frame))

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # -- helpers -------------------------------------------------------------------------
    @property
    def trim_result(self) -> TrimResult | None:
        """The trim of the current episode's reset."""
        return self._core.trims[0]

    def _frame(self, frame_cls):
        x, aux, prm = self._x[0], self._aux[0], self._prm[0]
        return frame_cls(
            position_ned=x[cv.XN:cv.ZD + 1].copy(), euler=x[cv.PHI:cv.PSI + 1].copy(),
            beta1c=float(aux[cv.A_BETA1C]), beta1s=float(aux[cv.A_BETA1S]),
            shaft_tilt=float(prm[ip.MR_SHAFT_TILT]),
            hub_position_body=prm[ip.MR_X:ip.MR_Z + 1].copy(), rotor_radius=float(prm[ip.MR_R]),
            tail_position_body=prm[ip.TR_X:ip.TR_Z + 1].copy(), tail_radius=float(prm[ip.TR_R]),
            target_ned=self._task[0, tk.T_XN:tk.T_ZD + 1].copy(),
            trail_ned=np.array(self._trail), airspeed_kt=float(aux[cv.A_AIRSPEED] / cv.KT_TO_MPS),
            altitude_m=float(aux[cv.A_HEIGHT_AGL]), heading_deg=math.degrees(x[cv.PSI]) % 360.0,
            controls=self._action[0].copy(), time_s=int(self._core.steps[0]) / self.config.control_hz,
            text=type(self).__name__,
        )


class HoverEnv(HeliEnv):
    """Hold position and heading from a trimmed hover (``height_m`` above ground, default 20)."""

    kind = tk.KIND_HOVER

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        if "speed_kt" in kwargs:
            raise ValueError("speed_kt is not a Hover-v0 keyword; use ForwardFlight-v0")
        super().__init__(render_mode=render_mode, **kwargs)


class ForwardFlightEnv(HeliEnv):
    """Hold airspeed, altitude and heading from trimmed level flight at ``speed_kt`` (default 80)."""

    kind = tk.KIND_FORWARD

    def __init__(self, render_mode: str | None = None, speed_kt: float = 80.0, height_m: float = 100.0,
                 **kwargs: Any) -> None:
        super().__init__(render_mode=render_mode, speed_kt=speed_kt, height_m=height_m, **kwargs)


GUST_REJECTION_WIND = {
    "turbulence": {"model": "dryden", "intensity": "moderate"},
    "random_gusts": {"count": (1, 3), "amplitude_mps": (1.0, 4.0), "length_m": (15.0, 60.0), "start_s": (2.0, 25.0)},
}


def gust_rejection_setup(speed_kt: float, height_m: float | None, wind: Any) -> tuple[float, dict]:
    """Task kind and keywords of GustRejection-v0 (shared by the single and vector env)."""
    speed = _finite("speed_kt", speed_kt, nonneg=True)
    kind = tk.KIND_FORWARD if speed > 0 else tk.KIND_HOVER
    if height_m is None:
        height_m = 100.0 if speed > 0 else 20.0
    wind = GUST_REJECTION_WIND if isinstance(wind, str) and wind == "default" else wind
    return kind, {"speed_kt": speed, "height_m": height_m, "wind": wind}


class GustRejectionEnv(HeliEnv):
    """Hold hover (``speed_kt=0``, default) or level flight at ``speed_kt`` in wind.

    Default wind: moderate Dryden turbulence plus 1-3 randomly scheduled 1-cosine gusts of
    1-4 m/s over 15-60 m in random directions (``GUST_REJECTION_WIND``); same reward as
    Hover-v0 / ForwardFlight-v0.
    """

    def __init__(self, render_mode: str | None = None, speed_kt: float = 0.0, height_m: float | None = None,
                 wind: Any = "default", **kwargs: Any) -> None:
        self.kind, task_kw = gust_rejection_setup(speed_kt, height_m, wind)
        super().__init__(render_mode=render_mode, **task_kw, **kwargs)
