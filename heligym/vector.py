"""Native vector environments: N aircraft stepped in one compiled, parallel kernel call.

``gymnasium.make_vec("heligym/Hover-v0", num_envs=N, vectorization_mode="vector_entry_point")``
builds one of these. Each sub-env has its own generator (seeds ``seed + i``) and runs exactly
the single environment's code (``heligym.tasks`` kernels, ``heligym.envs.initial_condition``),
so sub-env i follows the trajectory of a single env seeded ``seed + i`` with the same actions.
Autoreset follows gymnasium 1.x ``NEXT_STEP`` by default: the step after a sub-env terminates
or truncates resets it (its action is ignored) and returns the reset observation with reward 0.
``autoreset_mode="SameStep"`` resets in the same step and puts the final observation in
``info["final_obs"]`` (masked by ``info["_final_obs"]``), as stable-baselines3 expects.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv

from . import conventions as cv
from . import tasks as tk
from .aircraft import pack_params
from .dynamics import derivative
from .envs import (
    _STATE_INFO_INDEX,
    GROUND_ALTITUDE_M,
    GUST_REJECTION_WIND,
    OUTPUT_INFO_NAMES,
    STATE_INFO_NAMES,
    TrimCache,
    _finite,
    check_action,
    check_reset_options,
    initial_condition,
    make_config,
    make_wind_field,
)


class HeliVectorEnv(VectorEnv):
    """Batched heligym environment (see module docstring)."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    kind = tk.KIND_HOVER

    def __init__(self, num_envs: int = 1, autoreset_mode: "AutoresetMode | str" = AutoresetMode.NEXT_STEP,
                 **kwargs: Any) -> None:
        mode = AutoresetMode(autoreset_mode)
        if mode == AutoresetMode.DISABLED:
            raise ValueError("autoreset_mode=DISABLED is not supported; use NEXT_STEP or SAME_STEP")
        self.autoreset_mode = mode
        self.metadata = dict(self.metadata, autoreset_mode=mode)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs={num_envs!r} must be a positive integer")
        if kwargs.pop("render_mode", None) is not None:
            raise ValueError("the vector env does not render; render a single env instead")
        kwargs.pop("max_episode_steps", None)
        self.config = make_config(self.kind, **kwargs)
        n = int(num_envs)
        self.num_envs = n
        self.render_mode = None
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.single_observation_space = gym.spaces.Box(-tk.OBS_LIMIT, tk.OBS_LIMIT, (tk.N_OBS,), np.float32)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, n)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, n)
        self.obs_names = tk.OBS_NAMES
        self._cache = TrimCache()
        p = pack_params(self.config.aircraft).size
        self._x = np.zeros((n, cv.N_STATE))
        self._x_next = np.zeros((n, cv.N_STATE))
        self._aux = np.zeros((n, cv.N_AUX))
        self._prm = np.zeros((n, p))
        self._wind = np.zeros((n, cv.N_WIND))
        self._task = np.zeros((n, tk.N_TASK))
        self._obs = np.zeros((n, tk.N_OBS))
        self._terms = np.zeros((n, tk.N_TERMS))
        self._reward = np.zeros(n)
        self._code = np.zeros(n, np.int64)
        self._action = np.zeros((n, 4))
        self._steps = np.zeros(n, np.int64)
        self._needs_reset = np.zeros(n, bool)
        self._rngs: list[np.random.Generator] = [np.random.default_rng() for _ in range(n)]
        self._trim_actions = np.zeros((n, 4), np.float32)
        self._options: dict | None = None
        self._field = make_wind_field(self.config, n)

    def _reset_row(self, i: int, options: dict | None) -> None:
        speed, randomize = check_reset_options(self.config, options)
        x, prm, task, t, trim_action = initial_condition(self.config, self._cache, self._rngs[i], speed, randomize)
        self._x[i], self._prm[i], self._task[i] = x, prm, task
        self._action[i] = trim_action
        self._trim_actions[i] = trim_action
        self._steps[i] = 0
        if self._field is not None:
            self._field.reset_row(i, self._rngs[i], speed * cv.KT_TO_MPS, self.config.height_m, task[tk.T_PSI])
            sl = slice(i, i + 1)
            w = np.zeros((self.num_envs, cv.N_WIND))
            self._field.wind(-self._x[:, cv.ZD] - GROUND_ALTITUDE_M, w)
            self._wind[sl] = w[sl]
        derivative(self._x[i], t.control_vector, self._wind[i], self._prm[i], np.empty(cv.N_STATE), self._aux[i])

    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None):
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, (int, np.integer)) else list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed list has {len(seeds)} entries, expected num_envs={self.num_envs}")
            self._rngs = [np.random.default_rng(s) for s in seeds]
        self._options = options
        for i in range(self.num_envs):
            self._reset_row(i, options)
        self._needs_reset[:] = False
        tk.env_observe_parallel(self._x, self._aux, self._task, self._action, self._obs, self._terms, self._reward)
        info = {"trim_action": self._trim_actions.copy(), "state": self._state_info(), "target": self._target_info()}
        return self._obs.astype(np.float32), info

    def step(self, actions):
        a = check_action(actions, (self.num_envs, 4))
        self._action[:] = a
        cfg = self.config
        if self._field is not None:
            self._field.wind(-self._x[:, cv.ZD] - GROUND_ALTITUDE_M, self._wind)
        tk.env_step_parallel(self._x, self._action, self._wind, self._prm, self._task, cfg.dt, cfg.n_sub,
                             self._x_next, self._aux, self._obs, self._reward, self._terms, self._code)
        self._x, self._x_next = self._x_next, self._x
        self._steps += 1
        if self._field is not None:
            self._field.advance()
        terminated = self._code != tk.NOT_DONE
        truncated = ~terminated & (self._steps >= cfg.max_steps)
        reasons = np.array(tk.TERMINATION_REASONS, dtype=object)[self._code]
        extra: dict[str, Any] = {}
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            reset_rows = np.flatnonzero(self._needs_reset)
            self._reset_rows(reset_rows)
            self._reward[reset_rows] = 0.0
            terminated[reset_rows] = False
            truncated[reset_rows] = False
            reasons[reset_rows] = ""
            self._needs_reset = terminated | truncated
        else:  # SAME_STEP: reset at once, the final observation goes in info["final_obs"]
            done = np.flatnonzero(terminated | truncated)
            if done.size:
                final = self._obs.astype(np.float32)
                extra = {"final_obs": final, "_final_obs": terminated | truncated,
                         "final_state": self._state_info()}
                self._reset_rows(done)
        info = {
            "state": self._state_info(),
            "reward_terms": {k: self._terms[:, j].copy() for j, k in enumerate(tk.TERM_NAMES)},
            "termination_reason": reasons,
            "target": self._target_info(),
            "wind": {k: self._wind[:, j].copy() for k, j in (("n", cv.WIND_HUB), ("e", cv.WIND_HUB + 1),
                     ("d", cv.WIND_HUB + 2), ("p", cv.WIND_P), ("q", cv.WIND_Q), ("r", cv.WIND_R))},
            **extra,
        }
        return self._obs.astype(np.float32), self._reward.copy(), terminated, truncated, info

    def _reset_rows(self, rows: np.ndarray) -> None:
        for i in rows:
            self._reset_row(int(i), self._options)
            sl = slice(int(i), int(i) + 1)  # basic slice: the kernel writes into the arrays
            tk.env_observe(self._x[sl], self._aux[sl], self._task[sl], self._action[sl],
                           self._obs[sl], self._terms[sl], self._reward[sl])

    def _target_info(self) -> dict[str, np.ndarray]:
        return {k: self._task[:, j].copy() for k, j in (("x", tk.T_XN), ("y", tk.T_YE), ("z", tk.T_ZD),
                                                        ("psi", tk.T_PSI), ("speed_mps", tk.T_SPEED))}

    def _state_info(self) -> dict[str, np.ndarray]:
        d = {k: self._x[:, j].copy() for k, j in zip(STATE_INFO_NAMES, _STATE_INFO_INDEX)}
        d.update({k: self._aux[:, j].copy() for j, k in enumerate(OUTPUT_INFO_NAMES)})
        return d


class HoverVectorEnv(HeliVectorEnv):
    """Vector version of ``HoverEnv``."""

    kind = tk.KIND_HOVER

    def __init__(self, num_envs: int = 1, **kwargs: Any) -> None:
        if "speed_kt" in kwargs:
            raise ValueError("speed_kt is not a Hover-v0 keyword; use ForwardFlight-v0")
        super().__init__(num_envs=num_envs, **kwargs)


class ForwardFlightVectorEnv(HeliVectorEnv):
    """Vector version of ``ForwardFlightEnv``."""

    kind = tk.KIND_FORWARD

    def __init__(self, num_envs: int = 1, speed_kt: float = 80.0, height_m: float = 100.0, **kwargs: Any) -> None:
        super().__init__(num_envs=num_envs, speed_kt=speed_kt, height_m=height_m, **kwargs)


class GustRejectionVectorEnv(HeliVectorEnv):
    """Vector version of ``GustRejectionEnv``."""

    def __init__(self, num_envs: int = 1, speed_kt: float = 0.0, height_m: float | None = None,
                 wind: Any = "default", **kwargs: Any) -> None:
        speed = _finite("speed_kt", speed_kt, nonneg=True)
        self.kind = tk.KIND_FORWARD if speed > 0 else tk.KIND_HOVER
        if height_m is None:
            height_m = 100.0 if speed > 0 else 20.0
        super().__init__(num_envs=num_envs, speed_kt=speed, height_m=height_m,
                         wind=GUST_REJECTION_WIND if isinstance(wind, str) and wind == "default" else wind, **kwargs)
