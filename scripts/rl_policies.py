"""Score the RL runs by their env's own criterion, ship the ones that meet it, and give the
learned rows of the benchmark table.

Usage::

    python scripts/rl_policies.py eval runs/ppo-forward/seed_0 [RUN ...] [--episodes 20]
    python scripts/rl_policies.py ship runs/ppo-forward/seed_0 ppo-forward [--best]
    python scripts/rl_policies.py ship RUN ppo-waypoint --checkpoint N --hyperparams FILE [--stage CMD ...]
    python scripts/rl_policies.py scan RUN [--episodes 10] [--every 1] [--first 0]   # every checkpoint
    python scripts/rl_policies.py record ppo-hover [--seeds-from runs/ppo-hover]   # re-evaluate a shipped one
    python scripts/rl_policies.py rows [--episodes 20]      # the learned rows (markdown) on stdout

``eval``: ``agents.evaluate.evaluate`` of the run's final model (``RUN``) and its best evaluated
checkpoint (``RUN/best``) on the run's env id with the env's default settings (its own episode
length and reset noise, else ``evaluate``'s seeded default noise), seeds 0..N-1, as
``heligym eval RUN ENV --episodes N`` does; written to ``RUN/eval<N>.json``.

``ship``: copies the model (``model.zip``, ``vecnormalize.pkl``) into
``agents/pretrained/<name>/`` with a ``train.json`` naming the env id, the command that
reproduces it, seed, steps, wall time, which model (final or best checkpoint), its
evaluation, and the evaluations of the other seeds' runs beside it (``RUN/../seed_*``, the
spread over seeds). Add the name to ``agents.PRETRAINED``.

``learned_rows(episodes)`` (for ``scripts/score_table.py``): every ``agents.PRETRAINED`` policy
evaluated on its env (``benchmark_row``), with the training cost and the spread over seeds of
its ``train.json``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _summary(res: dict) -> dict:
    from agents.evaluate import benchmark_row, task_score

    succ = [bool(e["success"]) for e in res["episode_results"]]
    out = {"episodes": res["episodes"], "seeds": f"{res['seed']}-{res['seed'] + res['episodes'] - 1}",
           "successes": int(sum(succ)), "success_rate": res["success_rate"], "return_mean": round(res["return"], 2),
           "return_std": round(res["return_std"], 2), "task_score": task_score(res), "criterion": res["criterion"],
           "reset_noise": res["reset_noise"], "reset_noise_source": res["reset_noise_source"],
           "terminations": sorted(set(res["terminations"]))}
    for k in ("desired_rate", "adequate_rate", "complete_rate", "safe_rate", "waypoints"):
        if k in res:
            out[k] = res[k]
    row = benchmark_row(res)
    out["rms_pos_m"], out["rms_speed_mps"] = row["rms_pos_m"], row["rms_speed_mps"]
    return out


def best_step(run: Path) -> int | None:
    """Steps of the best evaluated checkpoint (the first maximum of the periodic evaluation)."""
    f = run / "eval" / "evaluations.npz"
    if not f.is_file():  # a DAgger run (agents.imitation): the last iteration marked best in its log
        meta = json.loads((run / "train.json").read_text()) if (run / "train.json").is_file() else {}
        marked = [r["samples"] for r in (meta.get("imitation") or {}).get("log", []) if r.get("best")]
        return int(marked[-1]) if marked else None
    d = np.load(f)
    return int(d["timesteps"][int(np.argmax(d["results"].mean(axis=1)))]) if d["timesteps"].size else None


def eval_run(run: Path, episodes: int = 20, which: tuple[str, ...] = ("final", "best")) -> dict:
    """Evaluate a run's final model and best checkpoint; writes and returns ``RUN/eval<N>.json``."""
    from agents.evaluate import evaluate

    meta = json.loads((run / "train.json").read_text())
    out = {"run": str(run), "algo": meta["algo"], "env": meta["env"], "seed": meta["seed"],
           "total_timesteps": meta["total_timesteps"], "wall_clock_s": round(meta["wall_clock_s"], 1)}
    kw = {"aircraft": meta["env_kwargs"]["aircraft"]} if "aircraft" in meta.get("env_kwargs", {}) else {}
    for w in which:
        path = run if w == "final" else run / "best"
        if not (path / ("model.zip" if w == "final" else "best_model.zip")).is_file():
            continue
        res = evaluate(str(path), meta["env"], episodes=episodes, seed=0, **kw)
        out[w] = _summary(res)
        if w == "best":
            out[w]["steps"] = best_step(run)
        print(f"{run} {w}: {out[w]['successes']}/{episodes} success, return {out[w]['return_mean']:.1f} "
              f"+- {out[w]['return_std']:.1f}, {out[w]['task_score']}", flush=True)
    (run / f"eval{episodes}.json").write_text(json.dumps(out, indent=1) + "\n")
    return out


def scan(run: Path, episodes: int = 10, every: int = 1, first: int = 0) -> list[dict]:
    """Evaluate the run's checkpoints (``RUN/checkpoints/rl_model_N_steps.zip``, every ``every``-th
    from step ``first``) on the env's defaults, seeds 0..N-1 (the training's 4-episode evaluation
    picks ``best`` by chance: Waypoint-v0's best of 3331 flew 6 of 10 courses, the checkpoint
    after it 7); writes and returns ``RUN/scan<N>.json``."""
    from agents.evaluate import evaluate, task_score
    from agents.train import CHECKPOINT_RE

    meta = json.loads((run / "train.json").read_text())
    kw = {"aircraft": meta["env_kwargs"]["aircraft"]} if "aircraft" in meta.get("env_kwargs", {}) else {}
    cks = sorted((int(m.group(1)), f) for f in (run / "checkpoints").glob("rl_model_*_steps.zip")
                 if (m := CHECKPOINT_RE.match(f.name)))
    out = []
    for steps, f in [c for c in cks if c[0] >= first][::every]:
        res = evaluate(str(f), meta["env"], episodes=episodes, seed=0, **kw)
        succ = int(sum(bool(e["success"]) for e in res["episode_results"]))
        out.append({"steps": steps, "successes": succ, "return_mean": round(res["return"], 2),
                    "task_score": task_score(res)})
        print(f"{run} {steps}: {succ}/{episodes} success, return {res['return']:.1f}, {task_score(res)}", flush=True)
    (run / f"scan{episodes}.json").write_text(json.dumps(out, indent=1) + "\n")
    return out


def reproduce_command(meta: dict, run: Path, hyperparams: str | None = None) -> str:
    ac = f" --aircraft {meta['env_kwargs']['aircraft']}" if "aircraft" in meta.get("env_kwargs", {}) else ""
    hp = f" --hyperparams {hyperparams}" if hyperparams else ""
    return (f"heligym train {meta['algo']} {meta['env']} --timesteps {meta['total_timesteps']} --seed {meta['seed']}"
            f"{ac}{hp} --out {run.relative_to(ROOT) if run.is_absolute() else run}")


def seed_table(run: Path, episodes: int = 20) -> list[dict]:
    """The ``eval<N>.json`` of every seed of the run's experiment (``RUN/../seed_*``)."""
    rows = []
    for d in sorted(run.parent.glob("seed_*")):
        f = d / f"eval{episodes}.json"
        if f.is_file():
            e = json.loads(f.read_text())
            rows.append({"seed": e["seed"], "total_timesteps": e["total_timesteps"],
                         "wall_clock_s": e["wall_clock_s"],
                         **{w: {k: e[w][k] for k in ("successes", "success_rate", "return_mean", "return_std",
                                                      "task_score") if k in e[w]}
                            | ({"steps": e[w]["steps"]} if "steps" in e[w] else {})
                            for w in ("final", "best") if w in e}})
    return rows


def ship(run: Path, name: str, best: bool = False, episodes: int = 20, note: str = "",
         checkpoint: int | None = None, stages: list[str] | None = None, hyperparams: str | None = None) -> Path:
    """``checkpoint``: ship the run's checkpoint at that step instead of its final model;
    ``stages``: the commands of the curriculum's earlier stages (run before ``reproduce``)."""
    from agents.evaluate import evaluate

    meta = json.loads((run / "train.json").read_text())
    dest = ROOT / "agents" / "pretrained" / name
    dest.mkdir(parents=True, exist_ok=True)
    rel = run.relative_to(ROOT) if run.is_absolute() else run
    # a DAgger policy's network comes from the PPO file (agents.imitation)
    hp_file = hyperparams or f"agents/hyperparams/{'ppo' if meta['algo'] == 'dagger' else meta['algo']}.toml"
    if checkpoint is not None:
        ck = run / "checkpoints"
        shutil.copyfile(ck / f"rl_model_{checkpoint}_steps.zip", dest / "model.zip")
        shutil.copyfile(ck / f"rl_model_vecnormalize_{checkpoint}_steps.pkl", dest / "vecnormalize.pkl")
        kw = {"aircraft": meta["env_kwargs"]["aircraft"]} if "aircraft" in meta.get("env_kwargs", {}) else {}
        res = evaluate(str(ck / f"rl_model_{checkpoint}_steps.zip"), meta["env"], episodes=episodes, seed=0, **kw)
        ev = {"checkpoint": _summary(res)}
        which = "checkpoint"
        model = f"the run's checkpoint at {checkpoint} steps ({rel}/checkpoints/rl_model_{checkpoint}_steps.zip)"
    else:
        ev_file = run / f"eval{episodes}.json"
        ev = json.loads(ev_file.read_text()) if ev_file.is_file() else eval_run(run, episodes)
        which = "best" if best else "final"
        src = run / "best" if best else run
        shutil.copyfile(src / ("best_model.zip" if best else "model.zip"), dest / "model.zip")
        shutil.copyfile(src / "vecnormalize.pkl", dest / "vecnormalize.pkl")
        model = (f"the run's best evaluated checkpoint ({rel}/best, {ev['best'].get('steps') or best_step(run)} steps)"
                 if best
                 else f"the run's final model ({rel}/model.zip)")
    rec = {"algo": meta["algo"], "env": meta["env"], "seed": meta["seed"], "total_timesteps": meta["total_timesteps"],
           "n_envs": meta["n_envs"],
           "hyperparameters": f"{hp_file} [\"{meta['env']}\"]",
           "env_kwargs": meta["env_kwargs"],
           "reproduce": meta.get("reproduce") or reproduce_command(meta, rel, hyperparams),
           "model": model,
           "wall_clock_s": round(meta["wall_clock_s"], 1),
           "machine": "the 2-core development machine, shared with other work (wall time under that load)",
           "evaluation": dict(ev[which], command=f"heligym eval {name} {meta['env']} --episodes {episodes}"),
           "seeds": seed_table(run, episodes)}
    for k in ("policy", "imitation"):  # a DAgger policy (agents.imitation): its method and log
        if k in meta:
            rec[k] = meta[k]
    if stages:
        rec["curriculum"] = list(stages) + [rec["reproduce"]]
    if note:
        rec["note"] = note
    (dest / "train.json").write_text(json.dumps(rec, indent=1) + "\n")
    print(f"shipped {src} as {dest} ({ev[which]['successes']}/{episodes} success); add "
          f"\"{name}\": \"pretrained/{name}\" to agents.PRETRAINED")
    return dest


def record(name: str, episodes: int = 20, seeds_from: str | None = None, note: str = "") -> dict:
    """Re-evaluate the shipped policy ``name`` (``episodes`` seeded episodes, the env's defaults)
    and write the result into its ``train.json`` (``evaluation``; other keys kept); with
    ``seeds_from`` (an experiment folder of ``seed_*`` runs) also their ``eval<N>.json`` rows
    (``seeds_current_code``: runs of the same command with other seeds on the current code)."""
    from agents import PRETRAINED
    from agents.evaluate import evaluate

    f = ROOT / "agents" / PRETRAINED[name] / "train.json"
    meta = json.loads(f.read_text())
    res = evaluate(name, meta["env"], episodes=episodes, seed=0)
    meta["evaluation"] = dict(_summary(res), command=f"heligym eval {name} {meta['env']} --episodes {episodes}")
    if seeds_from:
        runs = sorted(Path(seeds_from).glob("seed_*"))
        meta["seeds_current_code"] = seed_table(runs[0], episodes) if runs else []
    if note:
        meta["evaluation_note"] = note
    f.write_text(json.dumps(meta, indent=1) + "\n")
    print(f"{name}: {meta['evaluation']['successes']}/{episodes} success, {meta['evaluation']['task_score']}")
    return meta


def learned_rows(episodes: int = 20) -> tuple[list[dict], list[str]]:
    """(benchmark rows, markdown lines) of every shipped policy on its env, ``episodes`` seeded
    episodes with the env's defaults; the spread over seeds and the training cost from its
    ``train.json``."""
    from agents import PRETRAINED
    from agents.evaluate import ROW_HEADER, benchmark_row, evaluate, format_row, training_record

    rows, lines = [], [ROW_HEADER]
    for name in PRETRAINED:
        meta = training_record(name) or {}
        env_id = meta.get("env")
        if env_id is None:
            continue
        row = benchmark_row(evaluate(name, env_id, episodes=episodes, seed=0))
        seeds = meta.get("seeds") or []
        if seeds:
            which = "best" if str(meta.get("model", "")).startswith("the run's best") else "final"
            s = np.array([r[which]["success_rate"] for r in seeds if which in r])
            ret = np.array([r[which]["return_mean"] for r in seeds if which in r])
            row["seeds"] = len(s)
            row["seed_success_mean"], row["seed_success_std"] = float(s.mean()), float(s.std())
            row["seed_return_mean"], row["seed_return_std"] = float(ret.mean()), float(ret.std())
        rows.append(row)
        lines.append(format_row(row))
    return rows, lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("eval")
    e.add_argument("runs", nargs="+")
    e.add_argument("--episodes", type=int, default=20)
    e.add_argument("--which", choices=("final", "best", "both"), default="both")
    s = sub.add_parser("ship")
    s.add_argument("run")
    s.add_argument("name")
    s.add_argument("--best", action="store_true")
    s.add_argument("--episodes", type=int, default=20)
    s.add_argument("--note", default="")
    s.add_argument("--checkpoint", type=int, default=None, help="ship the checkpoint at this step")
    s.add_argument("--stage", action="append", default=[], help="an earlier curriculum stage's command (repeat)")
    s.add_argument("--hyperparams", default=None, help="its hyperparameter file (default: ALGO.toml)")
    k = sub.add_parser("scan")
    k.add_argument("run")
    k.add_argument("--episodes", type=int, default=10)
    k.add_argument("--every", type=int, default=1)
    k.add_argument("--first", type=int, default=0)
    c = sub.add_parser("record")
    c.add_argument("name")
    c.add_argument("--episodes", type=int, default=20)
    c.add_argument("--seeds-from", default=None)
    c.add_argument("--note", default="")
    r = sub.add_parser("rows")
    r.add_argument("--episodes", type=int, default=20)
    args = ap.parse_args()
    if args.cmd == "eval":
        which = ("final", "best") if args.which == "both" else (args.which,)
        for run in args.runs:
            eval_run(Path(run), args.episodes, which)
    elif args.cmd == "ship":
        ship(Path(args.run), args.name, best=args.best, episodes=args.episodes, note=args.note,
             checkpoint=args.checkpoint, stages=args.stage, hyperparams=args.hyperparams)
    elif args.cmd == "scan":
        scan(Path(args.run), args.episodes, args.every, args.first)
    elif args.cmd == "record":
        record(args.name, args.episodes, args.seeds_from, args.note)
    else:
        print("\n".join(learned_rows(args.episodes)[1]))


if __name__ == "__main__":
    main()
