"""Baseline agents for heligym: one interface, one factory.

Every agent has ``act(obs, info) -> action`` (float32 sticks, shape (4,) for a single env or
(N, 4) for a vector env) and ``reset()``. ``make_agent(name_or_path, env)`` builds one:
``"pid"`` (cascaded PID, gains per aircraft in ``agents/config``), ``"lqr"`` (scheduled
discrete LQR with integral action), ``"trim"`` (holds the trim sticks),
``"random"`` (uniform sticks, seeded), ``"autorotation"`` (scripted engine-failure
controller: collective down, glide, flare, cushion), ``"landing"`` (scripted powered landing on
a pad: decelerating glide-path approach, hover, vertical descent; the PID with moving targets),
the pretrained PPO policies ``"ppo-hover"`` and ``"ppo-gust"``, or the path of a model saved by
``heligym train``. ``heligym`` never imports this package.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .autorotation import AutorotationAgent
from .landing import LandingAgent
from .lqr import LQRAgent
from .pid import PIDAgent


class TrimHoldAgent:
    """Holds the reset's trim sticks (open loop); the reference for "no control"."""

    def __init__(self, env) -> None:
        self._a: np.ndarray | None = None

    def reset(self) -> None:
        self._a = None

    def act(self, obs, info) -> np.ndarray:
        if self._a is None or "trim_action" in info:
            self._a = np.asarray(info["trim_action"], dtype=np.float32).copy()
        return self._a


class RandomAgent:
    """Uniform random sticks in [-1, 1], from its own seeded generator."""

    def __init__(self, env, seed: int = 0) -> None:
        self._rng = np.random.default_rng(seed)
        self._seed = seed

    def reset(self) -> None:
        pass

    def act(self, obs, info) -> np.ndarray:
        shape = np.shape(obs)[:-1] + (4,)
        return self._rng.uniform(-1.0, 1.0, shape).astype(np.float32)


AGENTS = {"pid": PIDAgent, "lqr": LQRAgent, "trim": TrimHoldAgent, "random": RandomAgent,
          "autorotation": AutorotationAgent, "landing": LandingAgent}
# the baselines that fly from info["state"] and info["target"] (not from the observation)
STATE_READERS = ("pid", "lqr", "autorotation", "landing")
# Pretrained stable-baselines3 policies shipped with the package (train.json in each folder
# says how each was trained and the command that reproduces it).
PRETRAINED = {"ppo-hover": "pretrained/ppo-hover", "ppo-gust": "pretrained/ppo-gust"}


def make_agent(name_or_path: str, env, **kwargs: Any):
    """Build the agent ``name_or_path`` for ``env`` (a single or vector heligym env): a
    baseline name, or the path of a saved stable-baselines3 model (directory with
    ``model.zip`` and ``vecnormalize.pkl``, or the zip itself)."""
    if name_or_path in AGENTS:
        config = getattr(getattr(env, "unwrapped", env), "config", None)
        if name_or_path in STATE_READERS and getattr(config, "info", "full") != "full":
            raise ValueError(f"agent={name_or_path!r} reads info['state'] and info['target'] at every step; the env "
                             f"was made with info={config.info!r}: make it with info='full' (the default)")
        return AGENTS[name_or_path](env, **kwargs)
    from pathlib import Path

    if name_or_path in PRETRAINED:
        from importlib import resources

        from .train import SB3Agent

        folder = resources.files("agents").joinpath(PRETRAINED[name_or_path])
        if not folder.joinpath("model.zip").is_file():
            raise ValueError(f"agent={name_or_path!r}: the pretrained policy is not installed")
        return SB3Agent(env, str(folder))
    if Path(name_or_path).exists():
        from .train import SB3Agent

        return SB3Agent(env, name_or_path)
    raise ValueError(f"agent={name_or_path!r} is unknown; expected one of {tuple(AGENTS) + tuple(PRETRAINED)} "
                     "or a saved model path")


__all__ = ["AGENTS", "AutorotationAgent", "LandingAgent", "LQRAgent", "PIDAgent", "RandomAgent", "TrimHoldAgent",
           "make_agent"]
