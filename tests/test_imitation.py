"""agents.imitation (DAgger of a classical agent): the expert run in the loop leaves its own flight
unchanged, the fit reaches the least-squares optimum, bad arguments are refused, and a short run
saves a policy that ``make_agent`` and ``evaluate`` take as they take a PPO run."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from agents import make_agent  # noqa: E402
from agents.evaluate import record  # noqa: E402
from agents.imitation import _fit, _fly, dagger  # noqa: E402


def _policy_and_norm(env_id: str):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from agents.sb3_vec import HeligymSB3VecEnv

    venv = VecNormalize(HeligymSB3VecEnv(env_id, num_envs=1, seed=0), norm_obs=True, norm_reward=False,
                        training=False)
    model = PPO("MlpPolicy", venv, seed=0, device="cpu", n_steps=64, batch_size=64,
                policy_kwargs={"net_arch": [32, 32]})
    return model.policy, venv


def test_labels_of_the_experts_own_flight_are_its_actions():
    """beta = 1 (iteration 0): the labels are the actions the expert flies with, bit for bit, and
    the episode is the expert's own (labelling in the loop changes nothing)."""
    env = gym.make("heligym/Hover-v0", max_episode_seconds=2.0, reset_noise={"position_m": 0.5})
    pid = make_agent("pid", env)
    own = record(env, pid, seed=3)
    obs, labels, end = _fly(env, pid, None, None, seed=3, beta=1.0, rng=np.random.default_rng(0))
    assert labels.shape == own.actions.shape == (100, 4)
    assert np.array_equal(labels.astype(np.float64), own.actions)
    assert end["return"] == pytest.approx(float(own.rewards.sum()), abs=0.0)
    assert obs.shape == (100, env.observation_space.shape[0])


def test_fit_reaches_the_least_squares_optimum():
    """Labels that are the same action everywhere: the least-squares mean action is that action."""
    policy, norm = _policy_and_norm("heligym/Hover-v0")
    rng = np.random.default_rng(1)
    obs = rng.normal(size=(2048, 23)).astype(np.float32)
    target = np.array([0.3, -0.2, 0.1, -0.4], dtype=np.float32)
    mse = _fit(policy, norm, obs, np.tile(target, (len(obs), 1)), epochs=200, lr=3e-3, batch=256, seed=0)
    assert mse < 1e-4
    assert np.allclose(norm.obs_rms.mean, obs.mean(axis=0), atol=1e-6)
    import torch

    with torch.no_grad():
        a = policy._predict(torch.as_tensor(norm.normalize_obs(obs[:5])), deterministic=True).numpy()
    assert np.allclose(a, target, atol=0.02)


@pytest.mark.parametrize("kw, msg", [({"expert": "ppo-hover"}, "expert='ppo-hover'"),
                                     ({"iterations": 0}, "iterations=0"), ({"episodes": 1.5}, "episodes=1.5"),
                                     ({"beta_decay": 2.0}, "beta_decay=2.0")])
def test_bad_arguments_name_themselves(kw, msg, tmp_path):
    with pytest.raises(ValueError, match=msg.replace("(", r"\(").replace(".", r"\.")):
        dagger("heligym/Hover-v0", out_dir=str(tmp_path), **kw)


def test_a_short_run_saves_a_policy_and_its_record(tmp_path):
    out = dagger("heligym/Hover-v0", out_dir=str(tmp_path / "dg"), iterations=2, episodes=1, epochs=2,
                 env_kwargs={"max_episode_seconds": 2.0}, eval_episodes=0, verbose=False)
    meta = json.loads((out / "train.json").read_text())
    assert meta["algo"] == "dagger" and meta["imitation"]["expert"] == "pid"
    assert meta["total_timesteps"] == 2 * 100  # two 2-s episodes at 50 Hz
    assert [r["iteration"] for r in meta["imitation"]["log"]] == [0, 1]
    assert [r["beta"] for r in meta["imitation"]["log"]] == [1.0, 0.5]
    assert meta["reproduce"].startswith("heligym imitate heligym/Hover-v0 --expert pid")
    env = gym.make("heligym/Hover-v0", max_episode_seconds=2.0)
    agent = make_agent(str(out), env)
    obs, info = env.reset(seed=0)
    assert env.action_space.contains(agent.act(obs, info))


@pytest.mark.slow
def test_dagger_learns_the_hover(tmp_path):
    """Four iterations of four 10-s hover episodes (8000 labels): the policy holds the 1 m hover
    criterion's box from 3 s on, from three starts it never flew (seeds 7-9, eval's reset noise)."""
    out = dagger("heligym/Hover-v0", out_dir=str(tmp_path / "dg"), iterations=4, episodes=4, epochs=30,
                 env_kwargs={"max_episode_seconds": 10.0}, verbose=False)
    env = gym.make("heligym/Hover-v0", max_episode_seconds=10.0,
                   reset_noise={"position_m": 0.5, "velocity_mps": 0.3, "attitude_deg": 1.0, "rates_dps": 1.0})
    agent = make_agent(str(out), env)
    for seed in (7, 8, 9):
        tr = record(env, agent, seed=seed)
        assert not tr.terminated
        err = np.hypot(np.hypot(tr.cols["x"] - tr.target["x"], tr.cols["y"] - tr.target["y"]),
                       tr.cols["z"] - tr.target["z"])
        assert float(err[tr.cols["t"] >= 3.0].max()) < 1.0, seed


def test_guidance_settings_are_checked(tmp_path):
    with pytest.raises(ValueError, match=r"\['anchor_mm'\] are unknown to WaypointGuidance"):
        dagger("heligym/Waypoint-v0", out_dir=str(tmp_path), guidance={"anchor_mm": 2.0})
    with pytest.raises(ValueError, match=r"anchor_m=-1\.0 must be a positive distance"):
        dagger("heligym/Waypoint-v0", out_dir=str(tmp_path), guidance={"anchor_m": -1.0})
    with pytest.raises(ValueError, match="heligym/Hover-v0 has no task guidance"):
        dagger("heligym/Hover-v0", out_dir=str(tmp_path), guidance={"anchor_m": 2.0})
    with pytest.raises(ValueError, match="'landing' expert flies no task guidance"):
        dagger("heligym/Landing-v0", expert="landing", out_dir=str(tmp_path), guidance={"anchor_m": 2.0})


def test_cli_refuses_a_malformed_guidance_setting(capsys):
    from heligym.cli import main

    assert main(["imitate", "heligym/Waypoint-v0", "--guidance", "anchor_m"]) == 2
    assert "--guidance 'anchor_m': expected KEY=NUMBER" in capsys.readouterr().err


def test_anchor_keeps_the_reference_vehicle_near_the_aircraft():
    """Waypoint-v0's guidance with ``anchor_m``: an aircraft held at its start (the trim sticks)
    while the reference flies the course is never more than anchor_m from the reference's
    position, horizontally and in height; without it the reference runs away."""
    from agents.guidance import WaypointGuidance

    env = gym.make("heligym/Waypoint-v0")
    for anchor, far in ((2.0, False), (float("inf"), True)):
        g = WaypointGuidance(env, anchor_m=anchor)
        obs, info = env.reset(seed=0)
        trim = np.asarray(info["trim_action"], dtype=np.float32)
        g.reset()
        worst = 0.0
        for _ in range(300):
            ref = g.reference(info)
            s = info["state"]
            worst = max(worst, float(np.hypot(ref.pos[0] - s["x"], ref.pos[1] - s["y"])))
            obs, _, term, trunc, info = env.step(trim)
            if term or trunc:
                break
        assert (worst > 10.0) if far else (worst <= anchor + 0.5), (anchor, worst)


def test_the_learning_curves_episodes_change_no_weight(tmp_path):
    """The learner-alone episodes after each fit (``eval_episodes``) keep no data and draw nothing
    from the mixture's generator: the weights equal a run without them, bit for bit."""
    import io
    import zipfile

    import torch

    runs = {}
    for e in (0, 2):
        out = dagger("heligym/Hover-v0", out_dir=str(tmp_path / f"e{e}"), iterations=3, episodes=1, epochs=2,
                     env_kwargs={"max_episode_seconds": 2.0}, eval_episodes=e, verbose=False)
        z = zipfile.ZipFile(out / "model.zip")
        runs[e] = torch.load(io.BytesIO(z.read("policy.pth")), map_location="cpu")
        log = json.loads((out / "train.json").read_text())["imitation"]["log"]
        assert ("learner_return" in log[-1]) == (e > 0)
        # each iteration's policy is a checkpoint; the best learner alone is OUT/best
        assert len(list((out / "checkpoints").glob("rl_model_*_steps.zip"))) == 3
        assert (out / "best" / "best_model.zip").is_file() == (e > 0)
        if e:
            assert sum(bool(r.get("best")) for r in log) >= 1
    assert runs[0].keys() == runs[2].keys()
    assert all(torch.equal(runs[0][k], runs[2][k]) for k in runs[0])


def test_noise_on_the_previous_action_stops_the_copycat():
    """Labels that the observed previous action nearly equals (an expert's smooth actions): the
    plain fit leans on that input (the copycat of imitation from action histories), the fit with
    noise on it (``prev_action_noise``) learns the same labels from the state and ignores it."""
    import torch

    policy, norm = _policy_and_norm("heligym/Hover-v0")
    init = {k: v.clone() for k, v in policy.state_dict().items()}
    rng = np.random.default_rng(2)
    obs = rng.normal(size=(4096, 23)).astype(np.float32)
    w = rng.normal(size=(23, 4)).astype(np.float32) * 0.3
    w[19:23] = 0.0  # the labels are a function of the state columns only
    act = (0.5 * np.tanh(obs @ w)).astype(np.float32)
    obs[:, 19:23] = act + rng.normal(scale=0.01, size=act.shape)  # prev_collective ... prev_pedal
    slope = {}
    for noise in (0.0, 0.3):
        policy.load_state_dict(init)
        mse = _fit(policy, norm, obs, act, epochs=60, lr=3e-3, batch=256, seed=0, noisy=(19, 20, 21, 22),
                   noise=noise)
        assert mse < 1e-3
        x = obs[:256].copy()
        x2 = x.copy()
        x2[:, 19] += 0.05
        with torch.no_grad():
            a = [policy._predict(torch.as_tensor(norm.normalize_obs(o)), deterministic=True).numpy() for o in (x, x2)]
        slope[noise] = float(np.mean((a[1][:, 0] - a[0][:, 0]) / 0.05))
    assert slope[0.0] > 0.2  # the plain fit copies about half of the previous collective
    assert abs(slope[0.3]) < 0.02
