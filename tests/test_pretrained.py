"""The shipped policies (``agents.PRETRAINED``): each loads, fits its env, and flies its task to
the env's own criterion (``agents.evaluate``) on a few seeded episodes with the env's default
reset noise; the full 20-episode evaluation recorded in its ``train.json`` is re-run in a
``slow`` test (the same successes: the evaluation is deterministic for a seed)."""

from __future__ import annotations

import json
from importlib import resources

import gymnasium as gym
import pytest

pytest.importorskip("stable_baselines3")

from agents import PRETRAINED, make_agent  # noqa: E402
from agents.evaluate import evaluate, training_record  # noqa: E402

# the seeds of the fast test (their episodes succeed in the recorded 20-episode evaluation)
FAST_SEEDS = {name: (0, 1) for name in PRETRAINED}
REQUIRED = ("algo", "env", "seed", "total_timesteps", "reproduce", "wall_clock_s")


def _record(name: str) -> dict:
    meta = training_record(name)
    assert meta is not None, f"{name}: no train.json"
    return meta


@pytest.mark.parametrize("name", sorted(PRETRAINED))
def test_shipped_files_and_record(name):
    folder = resources.files("agents").joinpath(PRETRAINED[name])
    for f in ("model.zip", "vecnormalize.pkl", "train.json"):
        assert folder.joinpath(f).is_file(), (name, f)
    assert folder.joinpath("model.zip").stat().st_size < 3_000_000  # package data: keep it small
    meta = json.loads(folder.joinpath("train.json").read_text())
    for k in REQUIRED:
        assert k in meta, (name, k)
    assert meta["env"] in meta["reproduce"] and f"--seed {meta['seed']}" in meta["reproduce"]
    assert meta["env"] in gym.registry
    assert name.startswith(meta["algo"] + "-")


@pytest.mark.parametrize("name", sorted(PRETRAINED))
def test_shipped_policy_flies_its_task(name):
    meta = _record(name)
    for seed in FAST_SEEDS[name]:
        res = evaluate(name, meta["env"], episodes=1, seed=seed)
        assert res["success_rate"] == 1.0, (name, seed, res["criterion"], res["terminations"])


@pytest.mark.parametrize("name", sorted(PRETRAINED))
def test_shipped_policy_refuses_another_observation(name):
    """A policy trained on one observation layout is refused on an env with another."""
    meta = _record(name)
    other = "heligym/Landing-v0" if meta["env"] != "heligym/Landing-v0" else "heligym/Hover-v0"
    env = gym.make(other)
    if env.observation_space.shape == gym.make(meta["env"]).observation_space.shape:
        pytest.skip("same observation shape")
    with pytest.raises(ValueError, match="does not fit"):
        make_agent(name, env)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PRETRAINED))
def test_shipped_policy_full_evaluation(name):
    """The 20 seeded episodes of ``heligym eval NAME ENV --episodes 20``: the successes recorded
    in train.json (policies shipped with an ``evaluation`` record)."""
    meta = _record(name)
    rec = meta.get("evaluation")
    if rec is None:
        pytest.skip(f"{name}: train.json holds no 20-episode evaluation record")
    res = evaluate(name, meta["env"], episodes=rec["episodes"], seed=0)
    successes = sum(bool(e["success"]) for e in res["episode_results"])
    assert successes == rec["successes"], (name, successes, rec["successes"])
    assert res["return"] == pytest.approx(rec["return_mean"], abs=0.01)


def test_warm_start_copies_the_source_policy(tmp_path):
    """``init_from`` (agents.train.warm_start): a HoverMTE-v0 policy started from ``ppo-hover``
    acts as ppo-hover does on the shared first 23 observations (zero weights on the 3 added
    ones, the source's observation statistics), whatever the added entries hold."""
    import numpy as np
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from agents.sb3_vec import HeligymSB3VecEnv
    from agents.train import warm_start

    venv = VecNormalize(HeligymSB3VecEnv("heligym/HoverMTE-v0", num_envs=2, seed=0), norm_obs=True,
                        norm_reward=False)
    model = PPO("MlpPolicy", venv, n_steps=8, batch_size=16, seed=0, device="cpu",
                policy_kwargs={"net_arch": [128, 128]})
    warm_start(model, venv, "ppo-hover", stats_count=1e5)
    assert venv.obs_rms.count == 1e5
    hover = make_agent("ppo-hover", gym.make("heligym/Hover-v0"))
    rng = np.random.default_rng(0)
    obs = rng.normal(0.0, 0.1, (5, 26)).astype(np.float32)
    venv.training = False
    a_new, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    a_src = np.array([hover.act(o[:23], {}) for o in obs])
    np.testing.assert_allclose(a_new, a_src, atol=1e-6)
    obs[:, 23:] = 5.0
    a_new2, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    np.testing.assert_allclose(a_new2, a_src, atol=1e-6)


def test_policy_is_refused_over_another_response_type():
    """``ppo-hover`` learned raw sticks: over ACAH its actions would mean attitudes, so it is
    refused with the keyword and both values named."""
    with pytest.raises(ValueError, match=r"agent='ppo-hover' was trained with control='sticks'.*"
                                         r"made with control='acah'"):
        make_agent("ppo-hover", gym.make("heligym/Hover-v0", control="acah"))


def test_policy_is_flown_over_its_own_response_type(tmp_path):
    """A policy whose train.json names ``control="acah"`` and the holds is flown over them by
    ``evaluate`` when the caller names none, and refused over raw sticks."""
    import shutil

    src = resources.files("agents").joinpath(PRETRAINED["ppo-hover"])
    for f in ("model.zip", "vecnormalize.pkl"):
        shutil.copy(str(src.joinpath(f)), tmp_path / f)
    meta = json.loads(src.joinpath("train.json").read_text())
    meta["env_kwargs"] = {**(meta.get("env_kwargs") or {}), "control": "acah", "height_hold": True}
    (tmp_path / "train.json").write_text(json.dumps(meta))
    res = evaluate(str(tmp_path), "heligym/Hover-v0", episodes=1, max_episode_seconds=1.0)
    assert res["env_kwargs"]["control"] == "acah" and res["env_kwargs"]["height_hold"] is True
    assert res["env_kwargs"]["heading_hold"] is False
    with pytest.raises(ValueError, match=r"control='acah', height_hold=True"):
        make_agent(str(tmp_path), gym.make("heligym/Hover-v0"))


def test_a_checkpoint_is_flown_with_its_own_statistics_and_the_runs_record(tmp_path):
    """``RUN/checkpoints/rl_model_N_steps.zip`` (stable-baselines3's CheckpointCallback names):
    its statistics are ``rl_model_vecnormalize_N_steps.pkl`` beside it, its record the run's
    ``train.json``; a policy so named flies its env."""
    import shutil

    from agents.train import model_files

    src = resources.files("agents").joinpath(PRETRAINED["ppo-hover"])
    ck = tmp_path / "checkpoints"
    ck.mkdir()
    shutil.copy(str(src.joinpath("model.zip")), ck / "rl_model_4096_steps.zip")
    shutil.copy(str(src.joinpath("vecnormalize.pkl")), ck / "rl_model_vecnormalize_4096_steps.pkl")
    shutil.copy(str(src.joinpath("train.json")), tmp_path / "train.json")
    model, stats, meta = model_files(str(ck / "rl_model_4096_steps.zip"))
    assert stats == ck / "rl_model_vecnormalize_4096_steps.pkl" and meta["env"] == "heligym/Hover-v0"
    res = evaluate(str(ck / "rl_model_4096_steps.zip"), "heligym/Hover-v0", episodes=1, seed=0)
    ref = evaluate("ppo-hover", "heligym/Hover-v0", episodes=1, seed=0)
    assert res["return"] == ref["return"]  # the same policy and statistics: the same episode
