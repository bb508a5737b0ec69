"""Imitation of a classical agent by DAgger: a learned policy that flies from the observation alone.

``dagger("heligym/Waypoint-v0", expert="pid", out_dir="runs/dagger-waypoint", seed=0)`` trains the
stable-baselines3 PPO ``MlpPolicy`` of ``agents/hyperparams/ppo.toml`` (its ``net_arch``) to
imitate ``expert`` and saves it as ``heligym train`` does (``model.zip``, ``vecnormalize.pkl``,
``train.json``): ``heligym eval OUT ENV``, ``make_agent(OUT)`` and a PPO warm start
(``init_from``) take it as they take a trained PPO run.

The algorithm is DAgger (Ross, Gordon & Bagnell, "A reduction of imitation learning and structured
prediction to no-regret online learning", AISTATS 2011, Algorithm 3.1):

- iteration 0 flies the expert and records (observation, expert action);
- iteration k flies the mixture ``beta_k expert + (1 - beta_k) learner`` (per step, ``beta_k =
  beta_decay ** k``) while the expert, run in the loop on every step, labels each visited state
  with its own action; the data of all iterations are kept;
- after each iteration the policy's mean action is fitted to the labels by least squares
  (Adam), the observation statistics (``VecNormalize``) set from the data.

The expert reads the env's state and reference (``info["state"]``, ``info["target"]``: the
baselines of ``agents.STATE_READERS``); the learner sees only the observation. So the expert's
own memory (integrators, guidance phase) follows the states the learner visits, and the learner
learns to recover from its own errors, which plain behaviour cloning never sees.

The episodes start from ``seed + 10_000 + i`` with the env's evaluation reset noise
(``agents.evaluate.default_reset_noise``), apart from the evaluation seeds 0..N-1. The imitation
library (``imitation``) implements DAgger over stable-baselines3, but its releases pin
gymnasium 0.29 and stable-baselines3 2.2, older than this project's; this module is its small
special case for a stateful, state-reading expert.
"""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np


def _learner_action(policy, norm, obs: np.ndarray) -> np.ndarray:
    """The learner's deterministic action (SB3's ``predict``: clipped to the action space)."""
    a, _ = policy.predict(norm.normalize_obs(np.asarray(obs, dtype=np.float32)), deterministic=True)
    return np.asarray(a, dtype=np.float32)


def _fly(env, expert, policy, norm, seed: int, beta: float, rng: np.random.Generator
         ) -> tuple[np.ndarray, np.ndarray, dict]:
    """One episode of the mixture; (observations (T, n_obs), expert actions (T, 4), its end)."""
    from .evaluate import episode_metrics, record

    obs_rows: list[np.ndarray] = []
    labels: list[np.ndarray] = []

    class Mixture:
        def reset(self) -> None:
            expert.reset()

        def act(self, obs, info):
            a_exp = np.clip(np.asarray(expert.act(obs, info), dtype=np.float32).reshape(4), -1.0, 1.0)
            obs_rows.append(np.asarray(obs, dtype=np.float32).copy())
            labels.append(a_exp)
            # beta 0 (the learner alone) draws nothing: the mixture's draws stay those of the iterations
            if policy is None or (beta > 0.0 and rng.random() < beta):
                return a_exp
            return _learner_action(policy, norm, obs)

    m = episode_metrics(record(env, Mixture(), seed))
    return np.array(obs_rows), np.array(labels), {"success": bool(m["success"]), "return": float(m["return"]),
                                                   "reason": m.get("reason", "")}


def _fit(policy, norm, obs: np.ndarray, act: np.ndarray, epochs: int, lr: float, batch: int, seed: int,
         noisy: tuple[int, ...] = (), noise: float = 0.0) -> float:
    """Least-squares fit of the policy's mean action to the labels; the final epoch's mean loss.
    ``noisy``: observation columns (the previous action's) given Gaussian noise of standard
    deviation ``noise`` (their own units), drawn afresh each epoch."""
    import torch

    norm.obs_rms.mean = obs.mean(axis=0).astype(np.float64)
    norm.obs_rms.var = obs.var(axis=0).astype(np.float64)
    norm.obs_rms.count = float(len(obs))
    x = torch.as_tensor(norm.normalize_obs(obs.astype(np.float32)), dtype=torch.float32)
    y = torch.as_tensor(act, dtype=torch.float32)
    cols = list(noisy)
    # the noise in normalized units (VecNormalize: (o - mean) / sqrt(var + eps))
    scale = torch.as_tensor(noise / np.sqrt(norm.obs_rms.var[cols] + norm.epsilon), dtype=torch.float32)
    params = list(policy.mlp_extractor.policy_net.parameters()) + list(policy.action_net.parameters())
    opt = torch.optim.Adam(params, lr=lr)
    gen = torch.Generator().manual_seed(seed)
    loss_mean = float("nan")
    for ep in range(epochs):
        for g in opt.param_groups:  # cosine decay of the step over the epochs
            g["lr"] = lr * 0.5 * (1.0 + np.cos(np.pi * ep / max(epochs, 1)))
        perm = torch.randperm(len(x), generator=gen)
        total = 0.0
        for i in range(0, len(x), batch):
            idx = perm[i:i + batch]
            xb = x[idx]
            if cols and noise > 0.0:
                xb = xb.clone()
                xb[:, cols] += scale * torch.randn((len(idx), len(cols)), generator=gen)
            feats = policy.extract_features(xb, policy.pi_features_extractor)
            mean = policy.action_net(policy.mlp_extractor.forward_actor(feats))
            loss = torch.mean((mean - y[idx]) ** 2)
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(idx)
        loss_mean = total / len(x)
    return loss_mean


def _aircraft_flag(env_kwargs: dict) -> str:
    return f" --aircraft {env_kwargs['aircraft']}" if "aircraft" in env_kwargs else ""


def dagger(env_id: str, expert: str = "pid", out_dir: str = "runs/dagger", iterations: int = 8,
           episodes: int = 16, seed: int = 0, beta_decay: float = 0.5, epochs: int = 20, lr: float = 1e-3,
           batch_size: int = 1024, hyperparams: str | None = None, env_kwargs: dict[str, Any] | None = None,
           guidance: dict[str, float] | None = None, eval_episodes: int = 4, prev_action_noise: float = 0.1,
           verbose: bool = True) -> Path:
    """Train by DAgger (module docstring) and save into ``out_dir``; returns it.

    ``expert``: a classical agent of ``agents.STATE_READERS`` ("pid", "lqr", "landing",
    "autorotation"); ``iterations`` x ``episodes``: the episodes flown (full episodes of the env's
    own length); ``epochs``, ``lr``, ``batch_size``: the fit after each iteration; ``env_kwargs``:
    the env's keywords (the expert's and the learner's env; its actions are the expert's sticks);
    ``guidance``: settings of the PID's task guidance (``agents.guidance``; Waypoint-v0's
    ``anchor_m`` keeps the expert's reference vehicle near an aircraft the learner flies);
    ``eval_episodes``: after each fit the learner flies that many episodes alone (seeds
    ``seed + 20_000 + j``, the same each iteration; no data kept): the learning curve's points
    (``learner_success``, ``learner_return`` in the log; 0: none); ``prev_action_noise``: the
    standard deviation (stick units) of the noise on the observed previous action in the fit.

    Why the noise: the observation holds the previous action, and an expert's actions are smooth,
    so the label is nearly the previous action. A fit that leans on it copies its own last action
    (the "copycat" problem of imitation with an action history: Wen et al., "Fighting copycat
    agents in behavioral cloning from observation histories", NeurIPS 2020); fed back through the
    observation with a gain below -1 it became a 25 Hz collective limit cycle in Landing-v0's
    final descent. The noise makes that input unreliable, so the fit leans on the state."""
    import gymnasium as gym
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from . import STATE_READERS, make_agent
    from .evaluate import default_reset_noise
    from .sb3_vec import HeligymSB3VecEnv
    from .train import load_hyperparams

    if expert not in STATE_READERS:
        raise ValueError(f"expert={expert!r}: DAgger's expert is a state-reading baseline, one of {STATE_READERS}")
    for name, v in (("iterations", iterations), ("episodes", episodes), ("epochs", epochs)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise ValueError(f"{name}={v!r} must be a positive integer")
    if not (isinstance(prev_action_noise, (int, float)) and np.isfinite(prev_action_noise)
            and prev_action_noise >= 0.0):
        raise ValueError(f"prev_action_noise={prev_action_noise!r} must be a non-negative number (stick units)")
    if isinstance(eval_episodes, bool) or not isinstance(eval_episodes, (int, np.integer)) or eval_episodes < 0:
        raise ValueError(f"eval_episodes={eval_episodes!r} must be a non-negative integer")
    if not (0.0 <= beta_decay <= 1.0):
        raise ValueError(f"beta_decay={beta_decay!r} must lie in [0, 1]")
    torch.set_num_threads(1)
    torch.manual_seed(seed)
    hp = load_hyperparams("ppo", env_id, hyperparams)
    policy_kwargs = hp.get("policy_kwargs", {})
    env_kwargs = dict(env_kwargs or {})
    if env_kwargs.get("reset_noise") is None:
        env_kwargs["reset_noise"], _ = default_reset_noise(env_id, **env_kwargs)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)

    # the expert and its env first: a bad expert or guidance is refused before the learner's
    # vector env is built (its kernel compiles on first use)
    env = gym.make(env_id, **env_kwargs)
    pilot = make_agent(expert, env)
    prev_cols = tuple(i for i, n in enumerate(env.unwrapped.obs_names) if n.startswith("prev_"))
    if guidance:
        from .guidance import make_guidance

        if expert not in ("pid", "lqr"):
            raise ValueError(f"guidance={guidance!r}: the {expert!r} expert flies no task guidance (pid, lqr do)")
        if make_guidance(env) is None:
            raise ValueError(f"guidance={guidance!r}: {env_id} has no task guidance (agents.guidance)")
        pilot.guidance = make_guidance(env, **guidance)
    # the learner: the PPO model that heligym train would build (so that PPO can start from it)
    venv = VecNormalize(HeligymSB3VecEnv(env_id, num_envs=1, seed=seed, **env_kwargs), norm_obs=True,
                        norm_reward=False, training=False)
    ppo_kw = {k: hp[k] for k in ("n_steps", "batch_size", "n_epochs", "learning_rate", "gamma", "gae_lambda",
                                 "clip_range", "ent_coef", "max_grad_norm", "target_kl") if k in hp}
    # one env: a minibatch of the whole rollout (no effect on DAgger; spares SB3's minibatch warning)
    ppo_kw["batch_size"] = int(ppo_kw.get("n_steps", 2048))
    model = PPO("MlpPolicy", venv, seed=seed, device="cpu", policy_kwargs=policy_kwargs, verbose=0, **ppo_kw)
    policy = model.policy
    rng = np.random.default_rng(seed)
    ck = out / "checkpoints"
    ck.mkdir(exist_ok=True)

    def write_record(steps: int, wall_s: float | None) -> None:
        """train.json: at the start (``in_progress``: the checkpoints of a run still going are flown
        with it, as ``heligym train``'s are) and at the end."""
        # algo "dagger": the policy is stable-baselines3's PPO MlpPolicy (agents.train.SB3Agent loads it as PPO)
        meta = {"algo": "dagger", "policy": "stable-baselines3 PPO MlpPolicy", "env": env_id, "seed": seed,
                "total_timesteps": steps, "n_envs": 1,
                "env_kwargs": {k: v for k, v in env_kwargs.items() if k != "reset_noise"},
                "hyperparameters": load_hyperparams("ppo", env_id, hyperparams),
                "imitation": {"method": "dagger", "expert": expert, "iterations": iterations, "episodes": episodes,
                              "beta_decay": beta_decay, "guidance": dict(guidance or {}),
                              "eval_episodes": eval_episodes, "prev_action_noise": prev_action_noise,
                              "epochs": epochs, "lr": lr, "batch_size": batch_size,
                              "reset_noise": env_kwargs["reset_noise"], "log": log},
                "reproduce": (f"heligym imitate {env_id} --expert {expert}{_aircraft_flag(env_kwargs)} --iterations "
                              f"{iterations} --episodes {episodes} --prev-action-noise {prev_action_noise:g} "
                              f"--eval-each {eval_episodes} --seed {seed} --out {out_dir}"
                              + "".join(f" --guidance {k}={v:g}" for k, v in (guidance or {}).items())
                              + (f" --hyperparams {hyperparams}" if hyperparams else ""))}
        if wall_s is None:
            meta["in_progress"] = True
        else:
            meta["wall_clock_s"] = wall_s
        (out / "train.json").write_text(json.dumps(meta, indent=1) + "\n")

    all_obs: list[np.ndarray] = []
    all_act: list[np.ndarray] = []
    log: list[dict] = []
    t0 = time.perf_counter()
    steps = 0
    write_record(steps, None)
    best: tuple[float, float] | None = None
    try:
        for k in range(iterations):
            beta = 1.0 if k == 0 else beta_decay ** k
            ends = []
            for i in range(episodes):
                o, a, end = _fly(env, pilot, None if k == 0 else policy, venv, seed + 10_000 + k * episodes + i,
                                 beta, rng)
                all_obs.append(o)
                all_act.append(a)
                steps += len(o)
                ends.append(end)
            loss = _fit(policy, venv, np.concatenate(all_obs), np.concatenate(all_act), epochs, lr, batch_size,
                        seed + k, noisy=prev_cols, noise=prev_action_noise)
            row = {"iteration": k, "beta": beta, "samples": int(sum(len(x) for x in all_obs)),
                   "mixture_success": float(np.mean([e["success"] for e in ends])),
                   "mixture_return": float(np.mean([e["return"] for e in ends])), "fit_mse": loss}
            if eval_episodes:  # the learner alone (beta 0) on fixed seeds: the learning curve
                alone = [_fly(env, pilot, policy, venv, seed + 20_000 + j, 0.0, rng)[2] for j in range(eval_episodes)]
                row["learner_success"] = float(np.mean([e["success"] for e in alone]))
                row["learner_return"] = float(np.mean([e["return"] for e in alone]))
                row["learner_return_std"] = float(np.std([e["return"] for e in alone]))
            row["wall_s"] = round(time.perf_counter() - t0, 1)
            log.append(row)
            # each iteration's policy as a checkpoint (agents.train.CHECKPOINT_RE: eval, scan, ship --checkpoint)
            model.save(ck / f"rl_model_{steps}_steps.zip")
            venv.save(str(ck / f"rl_model_vecnormalize_{steps}_steps.pkl"))
            if eval_episodes:  # the best learner alone (success, then return; the later on ties) -> OUT/best
                score = (row["learner_success"], row["learner_return"])
                if best is None or score >= best:
                    best = score
                    (out / "best").mkdir(exist_ok=True)
                    shutil.copyfile(ck / f"rl_model_{steps}_steps.zip", out / "best" / "best_model.zip")
                    shutil.copyfile(ck / f"rl_model_vecnormalize_{steps}_steps.pkl", out / "best" / "vecnormalize.pkl")
                    row["best"] = True
            if verbose:
                print(f"dagger {env_id} iteration {k}: beta {beta:.3f}, {row['samples']} samples, mixture "
                      f"success {row['mixture_success']:.2f}, return {row['mixture_return']:.1f}, "
                      f"fit mse {loss:.5f}" + (f", learner alone: success {row['learner_success']:.2f}, return "
                                               f"{row['learner_return']:.1f}" if eval_episodes else "")
                      + f" ({row['wall_s']} s)", flush=True)
    finally:
        env.close()
    model.save(out / "model.zip")
    venv.save(str(out / "vecnormalize.pkl"))
    venv.close()
    write_record(steps, time.perf_counter() - t0)
    return out
