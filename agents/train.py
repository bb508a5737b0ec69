"""Train PPO or SAC (stable-baselines3) on a heligym env; save the model with its statistics.

``train("ppo", "heligym/Hover-v0", total_timesteps=..., seed=0, out_dir="runs/ppo-hover")``
reads the hyperparameters for the env id from ``agents/hyperparams/<algo>.toml`` (RL Zoo
style), runs the native vector env through ``HeligymSB3VecEnv`` with ``VecNormalize``
(observations), logs to TensorBoard when it is installed, evaluates and checkpoints
periodically (the evaluations in ``out_dir/eval/evaluations.npz``, the learning curves of
``scripts/learning_curves.py``), and saves ``model.zip`` and ``vecnormalize.pkl`` together in
``out_dir``.

Warm start (curriculum): the hyperparameter ``init_from`` (a pretrained name such as
``"ppo-hover"`` or a saved model path) starts the policy and value networks from that trained
model (``warm_start``): an env whose observation extends the source's (the ADS-33 envs' first
23 entries are the tracking tasks') gets the source's weights with zero weights on the added
entries, and the source's observation statistics (running count ``init_stats_count``, default
1e5; ``init_zero_inputs``: entries started at zero weight and fresh statistics). With
``init_value_steps`` the first that many steps train the critic alone (the actor frozen). RL
Zoo has no such keys: its YAML (``zoo_hyperparams``) leaves them out, so Zoo trains those
entries from scratch.
"""

from __future__ import annotations

import json
import re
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
          verbose: int = 0, env_kwargs: dict[str, Any] | None = None) -> Path:
    """Train and save; returns ``out_dir``. Deterministic for a seed on one machine (torch CPU).
    ``env_kwargs`` (``aircraft=`` say) update the hyperparameter file's ``env_kwargs``. The best
    evaluated model goes to ``out_dir/best`` with its normalization statistics."""
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from .sb3_vec import HeligymSB3VecEnv

    torch.set_num_threads(1)
    hp = load_hyperparams(algo, env_id, hyperparams)
    n_envs = int(hp.pop("n_envs", 8))
    normalize = bool(hp.pop("normalize", True))
    init_from = hp.pop("init_from", None)
    init_stats_count = float(hp.pop("init_stats_count", 1e5))
    init_zero_inputs = tuple(hp.pop("init_zero_inputs", ()))
    init_value_steps = int(hp.pop("init_value_steps", 0))
    shaping_name = hp.pop("reward_shaping", None)
    env_kwargs = {**hp.pop("env_kwargs", {}), **(env_kwargs or {})}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    # VecMonitor: episode returns and lengths for the logs and the evaluation callback (SB3 warns
    # without it); it changes no observation or reward
    shaping = None
    if shaping_name is not None:  # the training env only (agents.shaping); evaluation sees the env's reward
        from .shaping import potential

        # gamma 1: the terms telescope to Phi(s_T) - Phi(s_0) on every episode, whatever its end;
        # with the learner's gamma < 1 a negative potential pays (1 - gamma) |Phi| per step for
        # standing still far away (0.3 per step at 60 units, gamma 0.995: PPO flew away from the pad)
        shaping = (potential(shaping_name, env_id), 1.0)
    venv = VecMonitor(HeligymSB3VecEnv(env_id, num_envs=n_envs, seed=seed, shaping=shaping, **env_kwargs))
    eval_env = VecMonitor(HeligymSB3VecEnv(env_id, num_envs=4, seed=seed + 10_000, **env_kwargs))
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
    if init_from is not None:
        warm_start(model, venv if normalize else None, init_from, stats_count=init_stats_count,
                   zero_inputs=init_zero_inputs)
    callbacks = [
        CheckpointCallback(save_freq=max(eval_every // n_envs, 1), save_path=str(out / "checkpoints"),
                           save_vecnormalize=normalize),
        EvalCallback(eval_env, eval_freq=max(eval_every // n_envs, 1), n_eval_episodes=4,
                     best_model_save_path=str(out / "best"), log_path=str(out / "eval"), deterministic=True, verbose=0,
                     callback_on_new_best=_save_stats_callback(out / "best") if normalize else None),
    ]
    # the record is written at the start too (without the wall time), so that the best model and the
    # checkpoints of a run still training are flown with their env keywords (control=: what the
    # actions mean; agents.evaluate.with_policy_action_keywords)
    (out / "train.json").write_text(json.dumps(
        {"algo": algo, "env": env_id, "seed": seed, "total_timesteps": total_timesteps, "n_envs": n_envs,
         "env_kwargs": env_kwargs, "in_progress": True,
         "hyperparameters": load_hyperparams(algo, env_id, hyperparams)}, indent=1))
    t0 = time.perf_counter()
    if init_from is not None and init_value_steps > 0:
        # value warm-up: the copied critic learns the new task's returns before the policy moves
        frozen = [p for n, p in model.policy.named_parameters() if not _is_value_param(n)]
        for p in frozen:
            p.requires_grad_(False)
        model.learn(total_timesteps=min(init_value_steps, total_timesteps), callback=callbacks,
                    progress_bar=progress_bar)
        for p in frozen:
            p.requires_grad_(True)
        model.learn(total_timesteps=max(total_timesteps - model.num_timesteps, 0), callback=callbacks,
                    progress_bar=progress_bar, reset_num_timesteps=False)
    else:
        model.learn(total_timesteps=total_timesteps, callback=callbacks, progress_bar=progress_bar)
    model.save(out / "model.zip")
    if normalize:
        venv.save(str(out / "vecnormalize.pkl"))
    meta = {"algo": algo, "env": env_id, "seed": seed, "total_timesteps": total_timesteps, "n_envs": n_envs,
            "env_kwargs": env_kwargs, "wall_clock_s": time.perf_counter() - t0,
            "hyperparameters": load_hyperparams(algo, env_id, hyperparams)}
    (out / "train.json").write_text(json.dumps(meta, indent=1))
    return out


def _is_value_param(name: str) -> bool:
    """A parameter of the critic of an SB3 actor-critic policy (``mlp_extractor.value_net``, ``value_net``)."""
    return name.startswith("value_net") or name.startswith("mlp_extractor.value_net")


def resolve_model(name_or_path: str) -> str:
    """The folder of a pretrained name (``agents.PRETRAINED``) or the path itself."""
    from . import PRETRAINED

    if name_or_path in PRETRAINED:
        return str(resources.files("agents").joinpath(PRETRAINED[name_or_path]))
    return name_or_path


def warm_start(model, venv, source: str, stats_count: float = 1e5, zero_inputs: tuple[int, ...] = ()) -> None:
    """Start ``model``'s networks from the trained model ``source`` (same algorithm and layer
    sizes): equal shapes are copied (not the exploration noise ``log_std``, which starts at the
    new model's ``log_std_init``: a converged source is near deterministic); an input layer with
    more inputs than the source's gets the source's weights on its first inputs and zeros on the
    rest (the added observations start
    with no effect). ``venv`` (the training ``VecNormalize`` or None): its observation mean and
    variance of the first inputs become the source's, with the running count set to
    ``stats_count`` (the statistics then follow the new task's observations: after N steps
    their weight is N / (N + stats_count)). ``zero_inputs``: observation indices whose input
    weights start at zero and whose statistics are not copied (entries that were constant in
    the source's task, e.g. the height above ground of a hover at one height)."""
    import pickle

    import torch
    from stable_baselines3 import PPO, SAC

    model_file, stats, meta = model_files(resolve_model(source))
    src = (SAC if meta.get("algo") == "sac" else PPO).load(model_file, device="cpu")
    new_sd = model.policy.state_dict()
    n_src = None
    with torch.no_grad():
        for k, v in src.policy.state_dict().items():
            if k == "log_std":  # the exploration noise restarts at the new model's log_std_init
                continue
            if k not in new_sd:
                raise ValueError(f"warm start from {source!r}: the networks differ ({k!r} missing)")
            w = new_sd[k]
            if w.shape == v.shape:
                w.copy_(v)
            elif w.ndim == 2 and w.shape[0] == v.shape[0] and w.shape[1] > v.shape[1]:
                w.zero_()
                w[:, :v.shape[1]] = v
                n_src = v.shape[1]
            else:
                raise ValueError(f"warm start from {source!r}: {k!r} has shape {tuple(v.shape)}, the new network "
                                 f"{tuple(w.shape)}")
    n_obs = model.observation_space.shape[0]
    with torch.no_grad():
        for w in new_sd.values():  # the input layers (policy and value): the columns of zero_inputs
            if w.ndim == 2 and w.shape[1] == n_obs:
                for i in zero_inputs:
                    w[:, i] = 0.0
    model.policy.load_state_dict(new_sd)
    if venv is not None and stats is not None:
        with open(stats, "rb") as fh:
            src_norm = pickle.load(fh)
        n = n_src or src_norm.obs_rms.mean.shape[0]
        venv.obs_rms.mean[:n] = src_norm.obs_rms.mean[:n]
        venv.obs_rms.var[:n] = src_norm.obs_rms.var[:n]
        for i in zero_inputs:
            venv.obs_rms.mean[i] = 0.0
            venv.obs_rms.var[i] = 1.0
        venv.obs_rms.count = float(stats_count)


def _save_stats_callback(folder: Path):
    """An SB3 callback that saves the training env's VecNormalize statistics into ``folder``
    (EvalCallback's ``callback_on_new_best``: the best model's statistics beside it)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class SaveStats(BaseCallback):
        def _on_step(self) -> bool:
            vn = self.model.get_vec_normalize_env()
            if vn is not None:
                folder.mkdir(parents=True, exist_ok=True)
                vn.save(str(folder / "vecnormalize.pkl"))
            return True

    return SaveStats()


CHECKPOINT_RE = re.compile(r"^rl_model_(\d+)_steps\.zip$")  # SB3 CheckpointCallback's names (OUT/checkpoints)


def model_files(path: str) -> tuple[Path, Path | None, dict]:
    """(model zip, VecNormalize statistics or None, train.json contents) of a saved model: a
    directory with ``model.zip`` (``heligym train``'s OUT) or ``best_model.zip`` (OUT/best), or a
    zip; statistics and ``train.json`` beside the zip, else in the run's folder above it. A
    checkpoint (``OUT/checkpoints/rl_model_N_steps.zip``) takes its own statistics
    (``rl_model_vecnormalize_N_steps.pkl``) and the run's ``train.json``."""
    p = Path(path)
    if p.is_dir():
        model_file = next((p / n for n in ("model.zip", "best_model.zip") if (p / n).is_file()), p / "model.zip")
    else:
        model_file = p
    if not model_file.is_file():
        raise ValueError(f"agent path {path!r}: no model.zip (or best_model.zip) found")
    folders = (model_file.parent, model_file.parent.parent)
    meta: dict = {}
    for f in folders:
        if (f / "train.json").is_file():
            meta = json.loads((f / "train.json").read_text())
            break
    stats = model_file.parent / "vecnormalize.pkl"
    ck = CHECKPOINT_RE.match(model_file.name)
    if ck is not None:  # a checkpoint of a run (RUN/checkpoints): its own statistics beside it
        stats = model_file.parent / f"rl_model_vecnormalize_{ck.group(1)}_steps.pkl"
        return model_file, (stats if stats.is_file() else None), meta
    if not stats.is_file():  # a best model saved before its statistics were: the run's final ones
        up = model_file.parent.parent / "vecnormalize.pkl"
        stats = up if model_file.name == "best_model.zip" and up.is_file() else None
    return model_file, stats, meta


class SB3Agent:
    """A saved SB3 model (``model.zip`` + optional ``vecnormalize.pkl``) as a heligym agent;
    ``trained_on``: the env id of its ``train.json`` (None if unknown); ``trained_env_kwargs``:
    its env keywords (``control=`` and the holds among them: what the policy's actions mean)."""

    def __init__(self, env, path: str) -> None:
        from stable_baselines3 import PPO, SAC

        model_file, stats, meta = model_files(path)
        self.trained_on = meta.get("env")
        # None without a train.json (a model saved elsewhere): nothing to check against; a record
        # without env_kwargs trained on the env's defaults (raw sticks)
        self.trained_env_kwargs = dict(meta.get("env_kwargs") or {}) if meta else None
        cls = SAC if meta.get("algo") == "sac" else PPO
        self.model = cls.load(model_file, device="cpu")
        self._norm = None
        if stats is not None and stats.parent != model_file.parent:
            import warnings

            warnings.warn(f"{model_file}: no vecnormalize.pkl beside it; using the run's final statistics {stats}",
                          stacklevel=2)
        if stats is not None:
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


def parse_seeds(text: str) -> list[int]:
    """``--seeds``: "0-9" (inclusive range), "0,3,5" or a mix ("0-2,7"); non-negative integers."""
    out: list[int] = []
    for part in str(text).split(","):
        lo, sep, hi = part.strip().partition("-")
        try:
            a = int(lo)
            b = int(hi) if sep else a
        except ValueError:
            raise ValueError(f"--seeds {text!r}: expected integers like 0-9 or 0,3,5") from None
        if a < 0 or b < a:
            raise ValueError(f"--seeds {text!r}: {part!r} is not a non-negative range low-high")
        out.extend(range(a, b + 1))
    if len(set(out)) != len(out):
        raise ValueError(f"--seeds {text!r} repeats a seed")
    return out


def _train_and_score(algo: str, env_id: str, total_timesteps: int, seed: int, out_dir: str,
                     hyperparams: str | None, episodes: int, env_kwargs: dict | None = None) -> dict[str, Any]:
    """One seed: train into ``out_dir``, then the final criterion of ``agents.evaluate`` over
    ``episodes`` seeded episodes (seeds 100 000 + k, apart from the training seeds)."""
    from .evaluate import evaluate

    out = train(algo, env_id, total_timesteps=total_timesteps, seed=seed, out_dir=out_dir, hyperparams=hyperparams,
                env_kwargs=env_kwargs)
    res = evaluate(str(out), env_id, episodes=episodes, seed=100_000, **(env_kwargs or {}))
    return {"seed": seed, "out_dir": str(out), "return": res["return"], "success_rate": res["success_rate"],
            "rms_pos_m": res["rms_pos_m"]}


def train_seeds(algo: str, env_id: str, total_timesteps: int, seeds: list[int], out_dir: str = "runs/model",
                hyperparams: str | None = None, episodes: int = 5, backend: str = "local",
                address: str | None = None, env_kwargs: dict | None = None) -> dict[str, Any]:
    """Train one model per seed (``out_dir/seed_S``), in turn ("local") or as parallel Ray tasks
    of one CPU each ("ray", ``pip install heligym[scale]``), and score each; returns the per-seed
    rows and the mean and spread (standard deviation) of the final return and success rate."""
    if backend not in ("local", "ray"):
        raise ValueError(f"backend={backend!r} must be 'local' or 'ray'")
    jobs = [(algo, env_id, total_timesteps, s, str(Path(out_dir) / f"seed_{s}"), hyperparams, episodes, env_kwargs)
            for s in seeds]
    if backend == "local":
        rows = [_train_and_score(*j) for j in jobs]
    else:
        try:
            import ray
        except ImportError:
            raise ImportError("backend='ray' needs Ray: pip install 'heligym[scale]'") from None
        if not ray.is_initialized():
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        task = ray.remote(num_cpus=1)(_train_and_score)
        rows = ray.get([task.remote(*j) for j in jobs])
    import numpy as np

    ret = np.array([r["return"] for r in rows])
    succ = np.array([r["success_rate"] for r in rows])
    summary = {"algo": algo, "env": env_id, "total_timesteps": total_timesteps, "episodes": episodes,
               "backend": backend, "runs": rows,
               "return_mean": float(ret.mean()), "return_std": float(ret.std()),
               "success_mean": float(succ.mean()), "success_std": float(succ.std())}
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    (Path(out_dir) / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary


def zoo_hyperparams(algo: str) -> dict[str, dict[str, Any]]:
    """The bundled hyperparameters of ``algo`` in RL Baselines3 Zoo's YAML layout (its
    ``--conf-file``): ``policy``, ``n_timesteps``, ``normalize`` as Zoo's dict string (observations
    only, as ``train`` does), ``policy_kwargs`` as Zoo's ``dict(...)`` string; ``env_kwargs`` as is."""
    if algo not in ALGOS:
        raise ValueError(f"algo={algo!r} is unknown; expected one of {ALGOS}")
    table = tomllib.loads(resources.files("agents").joinpath("hyperparams", f"{algo}.toml").read_text())
    out: dict[str, dict[str, Any]] = {}
    for env_id, hp in table.items():
        hp = dict(hp)
        # heligym's warm start: no Zoo equivalent
        for k in ("init_from", "init_stats_count", "init_zero_inputs", "init_value_steps", "reward_shaping"):
            hp.pop(k, None)
        d: dict[str, Any] = {"policy": "MlpPolicy", "n_timesteps": 1_000_000}
        pk = hp.pop("policy_kwargs", None)
        if hp.pop("normalize", True):
            d["normalize"] = "{'norm_obs': True, 'norm_reward': False}"
        d.update(hp)
        if pk:
            d["policy_kwargs"] = "dict(" + ", ".join(f"{k}={v!r}" for k, v in pk.items()) + ")"
        out[env_id] = d
    return out


def write_zoo_hyperparams() -> list[Path]:
    """Write ``agents/hyperparams/<algo>.yml`` (generated from the TOML files; needs PyYAML)."""
    import yaml

    paths = []
    for algo in ALGOS:
        p = Path(str(resources.files("agents").joinpath("hyperparams", f"{algo}.yml")))
        header = (f"# RL Baselines3 Zoo hyperparameters, generated from {algo}.toml by "
                  "agents.train.write_zoo_hyperparams\n")
        p.write_text(header + yaml.safe_dump(zoo_hyperparams(algo), sort_keys=False))
        paths.append(p)
    return paths
