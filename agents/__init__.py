"""Baseline agents for heligym: one interface, one factory.

Every agent has ``act(obs, info) -> action`` (float32 sticks, shape (4,) for a single env or
(N, 4) for a vector env) and ``reset()``. ``make_agent(name_or_path, env)`` builds one:
``"pid"`` (cascaded PID, gains per aircraft in ``agents/config``), ``"lqr"`` (scheduled
discrete LQR with integral action), ``"trim"`` (holds the trim sticks),
``"random"`` (uniform sticks, seeded), ``"autorotation"`` (scripted engine-failure
controller: collective down, glide, flare, cushion), ``"landing"`` (scripted powered landing on
a pad: decelerating glide-path approach, hover, vertical descent; the PID with moving targets),
the pretrained PPO policies of ``PRETRAINED`` (``"ppo-<task>"``: ``"ppo-hover"``,
``"ppo-gust"``, ``"ppo-forward"``, ...; ``"dagger-<task>"``: learned by DAgger from a classical
agent, ``agents.imitation``), or the path of a model saved by ``heligym train``.
``heligym`` never imports this package.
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
# "dagger-<task>": a policy learned by DAgger from a classical agent (agents.imitation), no reward used.
PRETRAINED = {"ppo-hover": "pretrained/ppo-hover", "ppo-gust": "pretrained/ppo-gust",
              "ppo-forward": "pretrained/ppo-forward", "dagger-hovermte": "pretrained/dagger-hovermte",
              "dagger-landing": "pretrained/dagger-landing",
              "dagger-waypoint": "pretrained/dagger-waypoint"}


# the target entries the PID and LQR hold (position, heading, speed of the env's reference)
TRACKING_TARGET = ("x", "y", "z", "psi", "speed_mps")


def _env_label(env) -> str:
    spec = getattr(env, "spec", None)
    if spec is not None and getattr(spec, "id", None):
        return spec.id
    task = getattr(getattr(env, "unwrapped", env), "task", None)
    if task is None:
        return "this env"
    return f"heligym/{task.env_name}" if task.env_name else f"the {task.name!r} task env"


def check_fit(name: str, env) -> None:
    """ValueError naming the agent and the env when the baseline ``name`` cannot fly ``env``'s task
    (what it reads is missing, or it flies another task); nothing for an agent that fits."""
    base = getattr(env, "unwrapped", env)
    config = getattr(base, "config", None)
    task = getattr(config, "task", None)
    if task is None:  # not a heligym env: nothing to check
        return
    label = _env_label(env)
    if name in STATE_READERS and getattr(config, "info", "full") != "full":
        raise ValueError(f"agent={name!r} reads info['state'] and info['target'] at every step; the env "
                         f"was made with info={config.info!r}: make it with info='full' (the default)")
    fields = {f for f, _ in task.target_fields}
    attrs = task.attributes
    if name in ("pid", "lqr"):
        missing = [k for k in TRACKING_TARGET if k not in fields]
        if missing:
            hint = ("; use agent='autorotation'" if attrs.get("autorotation") else
                    "; use agent='landing'" if attrs.get("landing") else "")
            raise ValueError(f"agent={name!r} does not fly {label}: it holds the target point, heading and speed "
                             f"of info['target'] ({', '.join(TRACKING_TARGET)}), and the {task.name!r} task has no "
                             f"{', '.join(missing)}{hint}")
    elif name == "autorotation":
        if not (attrs.get("autorotation") or task.engine_failure_slots is not None):
            raise ValueError(f"agent={name!r} flies the engine-failure task (heligym/Autorotation-v0): collective "
                             f"down, glide, flare; {label} ({task.name!r} task) has no engine failure")
        if not base.aircraft.has_drivetrain:
            raise ValueError(f"agent={name!r} does not fly {label}: aircraft {base.aircraft.name!r} has no "
                             "[drivetrain] (no rotor-speed state, no engine failure)")
    elif name == "landing":
        if not attrs.get("landing") or "pad_x" not in fields:
            raise ValueError(f"agent={name!r} flies the approach to a pad (heligym/Landing-v0); {label} "
                             f"({task.name!r} task) has no landing pad")
        if base.task_options.get("start", "air") != "air":
            raise ValueError(f"agent={name!r} flies the approach (start='air'); {label} was made with "
                             f"start={base.task_options['start']!r} (a take-off)")
        if not base.aircraft.has_landing_gear:
            raise ValueError(f"agent={name!r} does not fly {label}: aircraft {base.aircraft.name!r} has no "
                             "[landing_gear]")


#: Env keywords that say what an action means (docs/control.md): a learned policy flies only an
#: env with the values it was trained with (its ``train.json``; absent there: the env default).
ACTION_KEYWORDS: dict[str, Any] = {"control": "sticks", "height_hold": False, "heading_hold": False}


def policy_action_keywords(record: dict | None) -> dict[str, Any]:
    """The ``ACTION_KEYWORDS`` a learned policy was trained with, from its ``train.json`` record
    (defaults where the record names none)."""
    kw = dict((record or {}).get("env_kwargs") or {})
    return {k: kw.get(k, default) for k, default in ACTION_KEYWORDS.items()}


def _check_policy_fit(name: str, agent, env) -> None:
    """A learned policy must see the observation it was trained on (same shape) and fly the
    response type it was trained on (``control=`` and the holds, ``ACTION_KEYWORDS``)."""
    cfg = getattr(getattr(env, "unwrapped", env), "config", None)
    trained_kw = getattr(agent, "trained_env_kwargs", None)
    if cfg is not None and trained_kw is not None:
        want_kw = policy_action_keywords({"env_kwargs": trained_kw})
        have_kw = {k: getattr(cfg, k, d) for k, d in ACTION_KEYWORDS.items()}
        if want_kw != have_kw:
            diff = ", ".join(f"{k}={want_kw[k]!r}" for k in ACTION_KEYWORDS if want_kw[k] != have_kw[k])
            got = ", ".join(f"{k}={have_kw[k]!r}" for k in ACTION_KEYWORDS if want_kw[k] != have_kw[k])
            raise ValueError(f"agent={name!r} was trained with {diff} (its actions mean that); "
                             f"{_env_label(env)} was made with {got}: make the env with {diff}")
    model = getattr(agent, "model", None)
    space = getattr(env, "single_observation_space", None) or getattr(env, "observation_space", None)
    want = getattr(getattr(model, "observation_space", None), "shape", None)
    have = getattr(space, "shape", None)
    if want is not None and have is not None and tuple(want) != tuple(have):
        trained = getattr(agent, "trained_on", None)
        where = f" (trained on {trained})" if trained else ""
        raise ValueError(f"agent={name!r}{where} does not fit {_env_label(env)}: the policy takes observations of "
                         f"shape {tuple(want)}, the env gives {tuple(have)}")


def make_agent(name_or_path: str, env, **kwargs: Any):
    """Build the agent ``name_or_path`` for ``env`` (a single or vector heligym env): a
    baseline name, or the path of a saved stable-baselines3 model (directory with
    ``model.zip`` and ``vecnormalize.pkl``, or the zip itself, or a run's ``best`` folder).

    An agent that does not fit the env's task (the PID or LQR on Autorotation-v0, the landing
    agent on Hover-v0, a policy trained on other observations) is refused with a ValueError
    naming the agent and the env."""
    if name_or_path in AGENTS:
        check_fit(name_or_path, env)
        return AGENTS[name_or_path](env, **kwargs)
    from pathlib import Path

    if name_or_path in PRETRAINED:
        from importlib import resources

        from .train import SB3Agent

        folder = resources.files("agents").joinpath(PRETRAINED[name_or_path])
        if not folder.joinpath("model.zip").is_file():
            raise ValueError(f"agent={name_or_path!r}: the pretrained policy is not installed")
        agent = SB3Agent(env, str(folder))
        _check_policy_fit(name_or_path, agent, env)
        return agent
    if Path(name_or_path).exists():
        from .train import SB3Agent

        agent = SB3Agent(env, name_or_path)
        _check_policy_fit(name_or_path, agent, env)
        return agent
    raise ValueError(f"agent={name_or_path!r} is unknown; expected one of {tuple(AGENTS) + tuple(PRETRAINED)} "
                     "or a saved model path")


__all__ = ["AGENTS", "AutorotationAgent", "LandingAgent", "LQRAgent", "PIDAgent", "RandomAgent", "TrimHoldAgent",
           "check_fit", "make_agent"]
