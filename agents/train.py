"""Train PPO or SAC (stable-baselines3) on a heligym env; save the model with its statistics.

``train("ppo", "heligym/Hover-v0", total_timesteps=..., seed=0, out_dir="runs/ppo-hover")``
reads the hyperparameters for the env id from ``agents/hyperparams/<algo>.toml`` (RL Zoo
style), runs the native vector env through ``HeligymSB3VecEnv`` with ``VecNormalize``
(observations), logs to TensorBoard when it is installed, evaluates and checkpoints
periodically, and saves ``model.zip`` and ``vecnormalize.pkl`` together in ``out_dir``.
"""

from __future__ import annotations

import json
import sys
import time
from importlib import resources
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ALGOS = ("ppo", "sac")


def load_hyperparams(algo: str, env_id: str, path: str | None = None) -> dict[str, Any]:
    """Hyperparameters of ``algo`` for ``env_id`` (a copy), from ``path`` or the bundled file."""
    if algo not in ALGOS:
        raise ValueError(f"algo={algo!r} is unknown; expected one of {ALGOS}")
    bundled = resources.files("agents").joinpath("hyperparams", f"{algo}.toml")
    text = Path(path).read_text() if path else bundled.read_text()
    table = tomllib.loads(text)
    if env_id not in table:
        raise ValueError(f"no {algo} hyperparameters for env={env_id!r}; have {sorted(table)}")
    return json.loads(json.dumps(table[env_id]))


def train(algo: str, env_id: str, total_timesteps: int, seed: int = 0, out_dir: str = "runs/model",
          hyperparams: str | None = None, eval_every: int = 50_000, progress_bar: bool = False,
          verbose: int = 0) -> Path:
    """Train and save; returns ``out_dir``. Deterministic for a seed on one machine (torch CPU)."""
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    from .sb3_vec import HeligymSB3VecEnv

    torch.set_num_threads(1)
    hp = load_hyperparams(algo, env_id, hyperparams)
    n_envs = int(hp.pop("n_envs", 8))
    normalize = bool(hp.pop("normalize", True))
    env_kwargs = hp.pop("env_kwargs", {})
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    venv = HeligymSB3VecEnv(env_id, num_envs=n_envs, seed=seed, **env_kwargs)
    eval_env = HeligymSB3VecEnv(env_id, num_envs=4, seed=seed + 10_000, **env_kwargs)
    if normalize:
        venv = VecNormalize(venv, norm_obs=True, norm_reward=False)
        eval_env = VecNormalize(eval_env, norm_obs=True, norm_reward=False, training=False)
    try:
        import tensorboard  # noqa: F401

        tb = str(out / "tb")
    except ImportError:
        tb = None
    cls = PPO if algo == "ppo" else SAC
    model = cls("MlpPolicy", venv, seed=seed, device="cpu", tensorboard_log=tb, verbose=verbose, **hp)
    callbacks = [
        CheckpointCallback(save_freq=max(eval_every // n_envs, 1), save_path=str(out / "checkpoints"),
                           save_vecnormalize=normalize),
        EvalCallback(eval_env, eval_freq=max(eval_every // n_envs, 1), n_eval_episodes=4,
                     best_model_save_path=str(out / "best"), deterministic=True, verbose=0),
    ]
    t0 = time.perf_counter()
    model.learn(total_timesteps=total_timesteps, callback=callbacks, progress_bar=progress_bar)
    model.save(out / "model.zip")
    if normalize:
        venv.save(str(out / "vecnormalize.pkl"))
    meta = {"algo": algo, "env": env_id, "seed": seed, "total_timesteps": total_timesteps, "n_envs": n_envs,
            "env_kwargs": env_kwargs, "wall_clock_s": time.perf_counter() - t0}
    (out / "train.json").write_text(json.dumps(meta, indent=1))
    return out


class SB3Agent:
    """A saved SB3 model (``model.zip`` + optional ``vecnormalize.pkl``) as a heligym agent."""

    def __init__(self, env, path: str) -> None:
        from stable_baselines3 import PPO, SAC

        p = Path(path)
        model_file = p / "model.zip" if p.is_dir() else p
        if not model_file.is_file():
            raise ValueError(f"agent path {path!r}: no model.zip found")
        meta = {}
        if (model_file.parent / "train.json").is_file():
            meta = json.loads((model_file.parent / "train.json").read_text())
        cls = SAC if meta.get("algo") == "sac" else PPO
        self.model = cls.load(model_file, device="cpu")
        self._norm = None
        stats = model_file.parent / "vecnormalize.pkl"
        if stats.is_file():
            import pickle

            with open(stats, "rb") as fh:
                self._norm = pickle.load(fh)

    def reset(self) -> None:
        pass

    def act(self, obs, info):
        import numpy as np

        o = np.asarray(obs, dtype=np.float32)
        if self._norm is not None:
            o = self._norm.normalize_obs(o)
        a, _ = self.model.predict(o, deterministic=True)
        return np.asarray(a, dtype=np.float32)
