"""Learning curves of the RL runs: one PNG per env, the mean and spread over seeds of the
evaluation return against the environment steps (as RL Zoo and CleanRL publish them).

Usage: ``python scripts/learning_curves.py [--runs runs] [--out docs/img]``. Reads every
``RUNS/<algo>-<task>/seed_<S>/eval/evaluations.npz`` (written by ``heligym train``'s periodic
evaluation: 4 deterministic episodes of the training env settings every 50,000 steps) and every
``RUNS/dagger-<task>/seed_<S>/train.json`` (``heligym imitate``: the learner alone over 4 fixed
episodes of the env's defaults after each DAgger iteration, against the steps flown), keeps
the curves' data in ``docs/learning_curves.json`` (so the figures can be redrawn without the
git-ignored runs: ``--from-json``) and writes ``OUT/learning_<task>.png``: per algorithm the
mean over seeds of the evaluation's mean return (line) and the range over seeds (band), with
the number of seeds in the legend. A run warm-started from another run (its ``train.json``
hyperparameter ``init_from`` is a run folder: a curriculum stage) has that run's curve (and its
predecessors') in front of its own, the steps counted on; one started from a shipped policy
(``init_from = "ppo-hover"``) says so in the legend, its steps counted from zero.
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
# the run folder's task name -> env id (the names of agents.PRETRAINED: <algo>-<task>)
TASKS = {"hover": "heligym/Hover-v0", "gust": "heligym/GustRejection-v0", "forward": "heligym/ForwardFlight-v0",
         "hovermte": "heligym/HoverMTE-v0", "acceldecel": "heligym/AccelDecel-v0",
         "waypoint": "heligym/Waypoint-v0", "autorotation": "heligym/Autorotation-v0",
         "landing": "heligym/Landing-v0"}
RUN_RE = re.compile(r"^(ppo|sac|td3|dagger)-([a-z0-9]+)$")


def _dagger_curve(seed_dir: Path) -> dict | None:
    """A DAgger run (``heligym imitate``): the learner alone after each iteration's fit, against the
    environment steps flown so far (the expert-labelled ones)."""
    meta_f = seed_dir / "train.json"
    if not meta_f.is_file():
        return None
    log = (json.loads(meta_f.read_text()).get("imitation") or {}).get("log") or []
    log = [r for r in log if "learner_return" in r]
    if not log:
        return None
    return {"timesteps": [int(r["samples"]) for r in log], "return": [round(r["learner_return"], 2) for r in log],
            "return_std": [round(r["learner_return_std"], 2) for r in log], "length": [0.0] * len(log),
            "success": [r["learner_success"] for r in log]}


def _curve(seed_dir: Path) -> dict | None:
    f = seed_dir / "eval" / "evaluations.npz"
    if not f.is_file():
        return _dagger_curve(seed_dir)
    d = np.load(f)
    if d["timesteps"].size == 0:
        return None
    res = d["results"]
    return {"timesteps": d["timesteps"].astype(int).tolist(), "return": res.mean(axis=1).round(2).tolist(),
            "return_std": res.std(axis=1).round(2).tolist(), "length": d["ep_lengths"].mean(axis=1).round(1).tolist()}


def _with_stages(seed_dir: Path, curve: dict, root: Path) -> dict:
    """``curve`` with the curves of the runs it was warm-started from (``init_from``) in front."""
    meta_f = seed_dir / "train.json"
    if not meta_f.is_file():
        return curve
    meta = json.loads(meta_f.read_text())
    src = (meta.get("hyperparameters") or {}).get("init_from")
    if not src:
        return curve
    src_dir = (root / src) if not Path(src).is_absolute() else Path(src)
    prev = _curve(src_dir) if src_dir.is_dir() else None
    if prev is None:
        return dict(curve, init_from=src)
    prev = _with_stages(src_dir, prev, root)
    off = int(json.loads((src_dir / "train.json").read_text())["total_timesteps"]) + prev.get("offset", 0)
    out = {k: prev[k] + curve[k] for k in ("return", "return_std", "length")}
    out["timesteps"] = prev["timesteps"] + [t + off for t in curve["timesteps"]]
    out["stages"] = prev.get("stages", [prev["timesteps"][0]]) + [off]
    if "init_from" in prev:
        out["init_from"] = prev["init_from"]
    return out


def collect(runs: Path) -> dict:
    """{task: {algo: {seed: {"timesteps": [...], "return": [...], "return_std": [...], "length": [...]}}}}."""
    out: dict = {}
    root = runs.parent
    for folder in sorted(runs.glob("*")):
        m = RUN_RE.match(folder.name)
        if not m or m.group(2) not in TASKS:
            continue
        algo, task = m.groups()
        for seed_dir in sorted(folder.glob("seed_*")):
            c = _curve(seed_dir)
            if c is not None:
                out.setdefault(task, {}).setdefault(algo, {})[seed_dir.name.removeprefix("seed_")] = \
                    _with_stages(seed_dir, c, root)
    return out


def plot(task: str, algos: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for algo, seeds in sorted(algos.items()):
        n = min(len(s["timesteps"]) for s in seeds.values())
        t = np.array(next(iter(seeds.values()))["timesteps"][:n]) / 1e6
        r = np.array([s["return"][:n] for s in seeds.values()])
        first = next(iter(seeds.values()))
        name = "DAgger, the learner alone" if algo == "dagger" else algo.upper()
        label = f"{name} ({len(seeds)} seed{'s' if len(seeds) > 1 else ''}"
        if first.get("init_from"):
            label += f", from {first['init_from']}"
        line, = ax.plot(t, r.mean(axis=0), label=label + ")")
        if len(seeds) > 1:
            ax.fill_between(t, r.min(axis=0), r.max(axis=0), color=line.get_color(), alpha=0.25, lw=0)
        for k, x in enumerate(first.get("stages", [])[1:], start=2):
            ax.axvline(x / 1e6, color=line.get_color(), ls=":", lw=1)
            ax.text(x / 1e6, ax.get_ylim()[1], f" stage {k}", va="top", fontsize=7, color=line.get_color())
    ax.set_xlabel("environment steps [millions]")
    ax.set_ylabel("evaluation return (4 episodes)")
    ax.set_title(f"{TASKS[task]}: mean over seeds, band = min to max")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", default=str(ROOT / "runs"))
    ap.add_argument("--out", default=str(ROOT / "docs" / "img"))
    ap.add_argument("--json", default=str(ROOT / "docs" / "learning_curves.json"))
    ap.add_argument("--from-json", action="store_true", help="redraw from the JSON (no runs folder needed)")
    args = ap.parse_args()
    if args.from_json:
        data = json.loads(Path(args.json).read_text())
    else:
        data = collect(Path(args.runs))
        Path(args.json).write_text(json.dumps(data, separators=(",", ":")) + "\n")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for task, algos in data.items():
        p = out / f"learning_{task}.png"
        plot(task, algos, p)
        print(f"wrote {p} ({', '.join(f'{a}: {len(s)} seeds' for a, s in sorted(algos.items()))})")


if __name__ == "__main__":
    main()
