"""Potential-based shaping of the training reward (agents.shaping, agents.sb3_vec): the added
terms telescope over an episode to the potential's change (Ng et al. 1999), so they add no
incentive of their own; the evaluation env is not shaped."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from agents.sb3_vec import HeligymSB3VecEnv  # noqa: E402
from agents.shaping import landing_pad_potential, potential  # noqa: E402

KW = {"max_episode_seconds": 1.0}


def _phi(obs: np.ndarray) -> np.ndarray:
    """A potential of Hover-v0's observation (its position errors / 10 m and speed / 10 m/s): the
    adapter's bookkeeping holds for any function of the observation (Hover-v0's vector kernel is
    the one the other fast tests compile already)."""
    o = np.asarray(obs, dtype=np.float64)
    return -10.0 * np.linalg.norm(o[:, 12:15], axis=1) - np.abs(o[:, 0])


@pytest.mark.parametrize("gamma", [1.0, 0.99])
def test_shaping_telescopes_over_an_episode(gamma):
    """Sum over an episode of gamma^k (r'_k - r_k) = gamma^T Phi(s_T) - Phi(s_0), the final
    observation's potential (not the next episode's first)."""
    plain = HeligymSB3VecEnv("heligym/Hover-v0", num_envs=2, seed=3, **KW)
    shaped = HeligymSB3VecEnv("heligym/Hover-v0", num_envs=2, seed=3, shaping=(_phi, gamma), **KW)
    o0, o1 = plain.reset(), shaped.reset()
    assert np.array_equal(o0, o1)
    phi0 = _phi(o0)
    rng = np.random.default_rng(0)
    acc = np.zeros(2)
    for k in range(200):
        a = rng.uniform(-0.3, 0.3, (2, 4)).astype(np.float32)
        plain.step_async(a)
        shaped.step_async(a)
        ob_p, r_p, d_p, i_p = plain.step_wait()
        ob_s, r_s, d_s, i_s = shaped.step_wait()
        assert np.array_equal(ob_p, ob_s) and np.array_equal(d_p, d_s)
        acc += gamma ** k * (r_s.astype(np.float64) - r_p.astype(np.float64))
        if d_p.any():
            assert d_p.all()  # same length: both rows end at the time limit
            final = np.stack([i_s[i]["terminal_observation"] for i in range(2)])
            want = gamma ** (k + 1) * _phi(final) - phi0
            np.testing.assert_allclose(acc, want, rtol=0, atol=2e-4 * (k + 1))  # float32 rewards
            break
    else:
        pytest.fail("no episode ended")


def test_potential_is_a_distance_to_the_pad():
    """Phi = -(d / 10 m + h / 5 m) from the observation's pad offsets and height (obs / 100)."""
    obs = np.zeros((1, 26))
    obs[0, 12], obs[0, 20], obs[0, 21] = 0.30, 0.30, -0.40   # 30 m high, pad 30 m ahead, 40 m left
    assert landing_pad_potential(obs)[0] == pytest.approx(-(50.0 / 10.0 + 30.0 / 5.0))


def test_unknown_potential_or_env_is_refused():
    with pytest.raises(ValueError, match=r"reward_shaping='nope'"):
        potential("nope", "heligym/Landing-v0")
    with pytest.raises(ValueError, match=r"reward_shaping='landing_pad' reads the observation of"):
        potential("landing_pad", "heligym/Hover-v0")
