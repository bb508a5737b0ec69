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
from .envs import (
    _STATE_INFO_INDEX,
    OUTPUT_INFO_NAMES,
    STATE_INFO_NAMES,
    CoreViews,
    SimCore,
    check_action,
    gust_rejection_setup,
    make_config,
)


class HeliVectorEnv(CoreViews, VectorEnv):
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
        self._core = SimCore(self.config, n, parallel=True)
        self._needs_reset = np.zeros(n, bool)
        self._rngs: list[np.random.Generator] = [np.random.default_rng() for _ in range(n)]
        self._options: dict | None = None

    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None):
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, (int, np.integer)) else list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed list has {len(seeds)} entries, expected num_envs={self.num_envs}")
            self._rngs = [np.random.default_rng(s) for s in seeds]
        self._options = options
        self._reset_rows(np.arange(self.num_envs))
        self._needs_reset[:] = False
        info = {"trim_action": self._core.trim_actions.copy(), "state": self._state_info(),
                "target": self._target_info()}
        return self._core.obs.astype(np.float32), info

    def step(self, actions):
        core = self._core
        core.step(check_action(actions, (self.num_envs, 4)))
        terminated = core.code != tk.NOT_DONE
        truncated = ~terminated & (core.steps >= self.config.max_steps)
        reasons = np.array(tk.TERMINATION_REASONS, dtype=object)[core.code]
        extra: dict[str, Any] = {}
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            reset_rows = np.flatnonzero(self._needs_reset)
            self._reset_rows(reset_rows)
            core.reward[reset_rows] = 0.0
            terminated[reset_rows] = False
            truncated[reset_rows] = False
            reasons[reset_rows] = ""
            self._needs_reset = terminated | truncated
        else:  # SAME_STEP: reset at once, the final observation goes in info["final_obs"]
            done = np.flatnonzero(terminated | truncated)
            if done.size:
                extra = {"final_obs": core.obs.astype(np.float32), "_final_obs": terminated | truncated,
                         "final_state": self._state_info()}
                self._reset_rows(done)
        info = {
            "state": self._state_info(),
            "reward_terms": {k: core.terms[:, j].copy() for j, k in enumerate(tk.TERM_NAMES)},
            "termination_reason": reasons,
            "target": self._target_info(),
            "wind": {k: core.wind[:, j].copy() for k, j in (("n", cv.WIND_HUB), ("e", cv.WIND_HUB + 1),
                     ("d", cv.WIND_HUB + 2), ("p", cv.WIND_P), ("q", cv.WIND_Q), ("r", cv.WIND_R))},
            **extra,
        }
        return core.obs.astype(np.float32), core.reward.copy(), terminated, truncated, info

    def _reset_rows(self, rows: np.ndarray) -> None:
        for i in rows:
            self._core.reset_row(int(i), self._rngs[int(i)], self._options)

    def _target_info(self) -> dict[str, np.ndarray]:
        t = self._core.task
        return {k: t[:, j].copy() for k, j in (("x", tk.T_XN), ("y", tk.T_YE), ("z", tk.T_ZD),
                                               ("psi", tk.T_PSI), ("speed_mps", tk.T_SPEED))}

    def _state_info(self) -> dict[str, np.ndarray]:
        x, aux = self._core.x, self._core.aux
        d = {k: x[:, j].copy() for k, j in zip(STATE_INFO_NAMES, _STATE_INFO_INDEX)}
        d.update({k: aux[:, j].copy() for j, k in enumerate(OUTPUT_INFO_NAMES)})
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
        self.kind, task_kw = gust_rejection_setup(speed_kt, height_m, wind)
        super().__init__(num_envs=num_envs, **task_kw, **kwargs)
