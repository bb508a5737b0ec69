"""Soak test: millions of random-action steps over every heligym env id through the vector env.

Usage: ``python scripts/soak.py [--steps 10000000] [--num-envs 1024] [--seed 0]``. Reports
steps/s, terminations by reason, and fails (exit 1) on any exception, NaN or out-of-bounds
observation or reward.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time

import gymnasium as gym
import numpy as np

import heligym  # noqa: F401

ENV_IDS = ("heligym/Hover-v0", "heligym/ForwardFlight-v0", "heligym/GustRejection-v0")


def soak(steps: int, num_envs: int, seed: int = 0, env_ids=ENV_IDS) -> dict:
    """Run ``steps`` env-steps in total, split over ``env_ids``; returns the report dict."""
    report: dict = {"steps": 0, "seconds": 0.0, "terminations": collections.Counter(), "truncations": 0,
                    "nan_or_out_of_bounds": 0}
    per_env = max(1, steps // (len(env_ids) * num_envs))
    for k, env_id in enumerate(env_ids):
        venv = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point",
                            max_episode_seconds=20.0)
        obs, _ = venv.reset(seed=seed + 1000 * k)
        rng = np.random.default_rng(seed + k)
        space = venv.single_observation_space
        t0 = time.perf_counter()
        for _ in range(per_env):
            # random sticks around mid-range: crashes within seconds, so resets are frequent
            a = rng.uniform(-1.0, 1.0, (num_envs, 4)).astype(np.float32)
            obs, rew, term, trunc, info = venv.step(a)
            bad = ~np.isfinite(obs).all(axis=1) | (np.abs(obs) > space.high[0]).any(axis=1)
            bad |= ~np.isfinite(rew) | (rew < 0) | (rew > 1)
            report["nan_or_out_of_bounds"] += int(bad.sum())
            for reason in info["termination_reason"][term]:
                report["terminations"][reason] += 1
            report["truncations"] += int(trunc.sum())
        report["seconds"] += time.perf_counter() - t0
        report["steps"] += per_env * num_envs
        venv.close()
    report["steps_per_s"] = report["steps"] / report["seconds"]
    report["terminations"] = dict(report["terminations"])
    return report


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=10_000_000)
    ap.add_argument("--num-envs", type=int, default=1024)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    r = soak(args.steps, args.num_envs, args.seed)
    print(f"steps {r['steps']:,} in {r['seconds']:.1f} s ({r['steps_per_s']:,.0f} steps/s)")
    print(f"terminations by reason: {r['terminations']}; truncations {r['truncations']}")
    print(f"NaN or out-of-bounds observations/rewards: {r['nan_or_out_of_bounds']}")
    return 0 if r["nan_or_out_of_bounds"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
