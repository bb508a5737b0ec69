"""Adapter from heligym's native vector env to stable-baselines3's ``VecEnv``.

SB3 resets a finished sub-env in the same step and expects the final observation in
``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]`` for time limits;
the adapter runs the native env with ``autoreset_mode="SameStep"`` and translates its info.
The ``infos`` list and its dicts are made once and reused step after step (only the rows that
ended fill theirs, and are emptied at the next step): a step allocates no Python object per
row. Copy an ``infos`` entry to keep it past the next step (stable-baselines3's own wrappers
copy before they add keys).

``shaping=(phi, gamma)``: the training reward gets the potential-based term
``gamma * phi(s') - phi(s)`` (``agents.shaping``; ``phi`` of the final observation at an
episode's end).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

import heligym  # noqa: F401  (registers the environments)


class HeligymSB3VecEnv(VecEnv):
    """``HeligymSB3VecEnv("heligym/Hover-v0", num_envs=64, seed=0, **env_kwargs)``."""

    def __init__(self, env_id: str, num_envs: int, seed: int | None = None, shaping=None, **env_kwargs: Any) -> None:
        self.venv = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point",
                                 autoreset_mode="SameStep", **env_kwargs)
        base = self.venv.unwrapped if hasattr(self.venv, "unwrapped") else self.venv
        self._base = base
        super().__init__(num_envs, base.single_observation_space, base.single_action_space)
        self._seed = seed
        self._actions: np.ndarray | None = None
        self._infos: list[dict] = [{} for _ in range(num_envs)]
        self._filled = np.zeros(0, np.int64)  # the rows whose info dict holds entries
        self._shaping = shaping
        self._phi: np.ndarray | None = None  # potential of the current observations

    def reset(self) -> np.ndarray:
        obs, _ = self.venv.reset(seed=self._seed)
        self._seed = None  # seed only the first reset, as SB3 does
        if self._shaping is not None:
            self._phi = self._shaping[0](obs)
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions, dtype=np.float32).reshape(self.num_envs, -1)

    def step_wait(self):
        obs, rew, term, trunc, info = self.venv.step(self._actions)
        dones = term | trunc
        infos = self._infos
        for i in self._filled:
            infos[i].clear()
        ended = np.flatnonzero(dones)
        reasons = info["termination_reason"]
        if "final_obs" in info:
            final = info["final_obs"]
            for i in ended:
                infos[i]["terminal_observation"] = final[i]
                infos[i]["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
                infos[i]["termination_reason"] = reasons[i]
        self._filled = ended
        if self._shaping is not None:
            phi_fn, gamma = self._shaping
            phi_now = phi_fn(obs)
            phi_next = phi_now.copy()
            if ended.size and "final_obs" in info:
                phi_next[ended] = phi_fn(np.stack([info["final_obs"][i] for i in ended]))
            rew = rew + gamma * phi_next - self._phi
            self._phi = phi_now
        return obs, rew.astype(np.float32), dones, infos

    def seed(self, seed: int | None = None):
        self._seed = seed
        return [None if seed is None else seed + i for i in range(self.num_envs)]

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return [getattr(self._base, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        setattr(self._base, attr_name, value)

    def env_method(self, method_name: str, *args, indices=None, **kwargs) -> list[Any]:
        return [getattr(self._base, method_name)(*args, **kwargs)] * len(self._get_indices(indices))

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False] * len(self._get_indices(indices))

    def _get_indices(self, indices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)
