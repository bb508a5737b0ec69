"""The benchmark table: writes docs/baselines.md.

``python scripts/score_table.py [--episodes 20] [--aircraft bo105 uh60a] [--learned NAME=ENV_ID ...]
[--curves-dir DIR] [--autorotation-heights] [--out docs/baselines.md]``

Every registered env (its defaults: episode length, task options, reset noise or, where it has
none, ``agents.evaluate.EVAL_RESET_NOISE``) x every classical agent that fits it (``make_agent``
refuses the others: the PID and LQR on Landing-v0 and Autorotation-v0, ...) x each aircraft, each
cell ``agents.evaluate.evaluate`` over seeds 0..N-1 by the env's own criterion, printed as
``agents.evaluate.benchmark_row`` / ``format_row`` (the row ``heligym eval`` prints). Then the
learned agents' rows (``learned_rows``: the shipped policies on the env each was trained on, from
``scripts/rl_policies.py``, and whatever ``--learned`` names) and the learning curves
(``learning_curve_section``): the two places the RL side fills in. ``--autorotation-heights`` adds
the scripted autorotation controller over start heights (``scripts/autorotation_eval.py``).
"""

from __future__ import annotations

import argparse
import platform
import shlex
import sys
import time
from pathlib import Path

import gymnasium
import numpy as np

import heligym
from agents import check_fit
from agents.evaluate import ROW_HEADER, benchmark_row, evaluate, format_row

ROOT = Path(__file__).resolve().parents[1]
# the registered envs in table order, each at its registry defaults
ENVS = ("heligym/Hover-v0", "heligym/ForwardFlight-v0", "heligym/GustRejection-v0", "heligym/HoverMTE-v0",
        "heligym/AccelDecel-v0", "heligym/Waypoint-v0", "heligym/Landing-v0", "heligym/Autorotation-v0")
# the classical (non-learned) agents of agents.make_agent
CLASSICAL = ("pid", "lqr", "landing", "autorotation", "trim", "random")
AIRCRAFT = ("bo105", "uh60a")

# ---- learned agents: the RL side's place ------------------------------------------------------
# The shipped policies come from scripts/rl_policies.py (learned_rows: every agents.PRETRAINED
# policy on the env of its train.json); without that script, these (agent, env id) pairs.
# --learned NAME=ENV_ID adds more (a model path or a pretrained name).
LEARNED = (("ppo-hover", "heligym/Hover-v0"), ("ppo-gust", "heligym/GustRejection-v0"))


def fits(agent: str, env_id: str, aircraft: str) -> bool:
    """Whether ``make_agent(agent, env)`` accepts the env (``agents.check_fit``)."""
    env = gymnasium.make(env_id, aircraft=aircraft)
    try:
        check_fit(agent, env)
        return True
    except ValueError:
        return False
    finally:
        env.close()


def row(agent: str, env_id: str, episodes: int, **kw) -> str:
    t0 = time.perf_counter()
    res = evaluate(agent, env_id, episodes=episodes, seed=0, **kw)
    line = format_row(benchmark_row(res))
    print(f"{line}  ({time.perf_counter() - t0:.0f} s)", file=sys.stderr, flush=True)
    return line


def classical_rows(episodes: int, aircraft=AIRCRAFT, envs=ENVS, agents=CLASSICAL) -> tuple[list[str], list[str]]:
    """(table rows, refused pairs) of every env x classical agent x aircraft."""
    rows, refused = [], []
    for env_id in envs:
        for ac in aircraft:
            for agent in agents:
                if not fits(agent, env_id, ac):
                    if ac == aircraft[0]:
                        refused.append(f"{agent} on {env_id.removeprefix('heligym/')}")
                    continue
                rows.append(row(agent, env_id, episodes, aircraft=ac))
    return rows, refused


def learned_rows(episodes: int, learned=(), shipped: bool = True) -> list[str]:
    """The learned agents' rows (RL side): the shipped policies (``shipped``: every
    ``agents.PRETRAINED`` policy on the env of its ``train.json``, from ``scripts/rl_policies.py``'s
    ``learned_rows`` where that script is present, else the ``LEARNED`` pairs), then each (agent,
    env id) of ``learned``, scored like the classical ones; a policy that is not installed is left
    out with a note on stderr."""
    pairs, out = list(learned), []
    if shipped:
        sys.path.insert(0, str(ROOT / "scripts"))
        try:
            from rl_policies import learned_rows as shipped_rows
        except ImportError:
            pairs = list(LEARNED) + pairs
        else:
            out += shipped_rows(episodes)[1][1:]  # the rows without their header
    for agent, env_id in pairs:
        try:
            out.append(row(agent, env_id, episodes))
        except (ValueError, ImportError) as exc:
            print(f"skip {agent} on {env_id}: {exc}", file=sys.stderr)
    return out


def learning_curve_section(curves_dir: str | None) -> list[str]:
    """The learning curves (RL side): one PNG per env (mean and spread over seeds), linked here.
    Fills in the PNGs found in ``curves_dir`` (``learning_<task>.png``, scripts/learning_curves.py)."""
    lines = ["## Learning curves", ""]
    pngs = sorted(Path(curves_dir).glob("learning_*.png")) if curves_dir else []  # scripts/learning_curves.py's names
    if not pngs:
        return lines + ["None yet (the RL side adds one PNG per env: return over steps, mean and spread over seeds)."]
    lines += ["`python scripts/learning_curves.py --runs DIR` over the runs (data in `docs/learning_curves.json`, "
              "`--from-json` redraws). Each curve is the training's periodic evaluation, 4 deterministic episodes "
              "with that run's own env settings (control, reward scales and weights), so its returns compare "
              "along the curve, not between envs or runs. ForwardFlight-v0 is the shipped `ppo-forward`'s run; "
              "the PPO curves of HoverMTE-v0, Waypoint-v0 and Landing-v0 are attempts that miss their criterion "
              "(one seed each, the section on the mission tasks below). Their DAgger curves (`heligym imitate`, "
              "two seeds, the shipped `dagger-*` policies' runs) are the learner flying alone, 4 fixed episodes "
              "of the env's defaults after each iteration, against the steps flown.", ""]
    for p in pngs:
        rel = p.resolve().relative_to((ROOT / "docs").resolve()) if (ROOT / "docs") in p.resolve().parents else p
        lines += [f"![{p.stem}]({rel})", ""]
    return lines


def autorotation_height_rows(episodes: int = 20) -> list[str]:
    """The scripted autorotation controller over start heights (scripts/autorotation_eval.py: seed i,
    height stepped over the range, failure at 1-5 s drawn, reset noise 0.5 m/s, 2 deg, 2 deg/s)."""
    sys.path.insert(0, str(ROOT / "scripts"))
    from autorotation_eval import evaluate as evaluate_autorotation

    cases = (("bo105", 60.0, (300.0, 500.0)), ("bo105", 0.0, (400.0, 600.0)), ("bo105", 0.0, (150.0, 260.0)),
             ("bo105", 0.0, (60.0, 150.0)), ("uh60a", 60.0, (300.0, 500.0)), ("uh60a", 0.0, (400.0, 600.0)))
    out = ["## Autorotation-v0 over start heights", "",
           f"`scripts/autorotation_eval.py --aircraft A --speed-kt V --height-m LO HI`: {episodes} episodes per row, "
           "seed i, start height stepped evenly over the range, all engines failed at a time drawn in 1-5 s from the "
           "seeded episode generator, reset noise 0.5 m/s, 2 deg, 2 deg/s. Safe: as the env's touchdown criteria and "
           "at rest on the gear (`landed`).", "",
           "| aircraft | case | agent | safe touchdowns | mean sink [m/s] | mean ground speed [m/s] | terminations |",
           "|---|---|---|---|---|---|---|"]
    for ac, speed, heights in cases:
        r = evaluate_autorotation("autorotation", episodes, speed, heights, aircraft=ac)
        term = ", ".join(f"{k} {v}" for k, v in sorted(r["terminations"].items()))
        case = f"{'hover' if speed == 0 else f'{speed:g} kt'}, {heights[0]:g}-{heights[1]:g} m"
        n_safe = round(r["safe_fraction"] * episodes)
        out.append(f"| {ac} | {case} | autorotation | {n_safe}/{episodes} | {r['mean_sink_rate_mps']:.2f} | "
                   f"{r['mean_ground_speed_mps']:.1f} | {term} |")
        print(out[-1], file=sys.stderr, flush=True)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--aircraft", nargs="+", default=list(AIRCRAFT))
    ap.add_argument("--envs", nargs="+", default=list(ENVS))
    ap.add_argument("--agents", nargs="+", default=list(CLASSICAL))
    ap.add_argument("--learned", action="append", default=[], metavar="NAME=ENV_ID",
                    help="also score a learned agent (a pretrained name or a model path) on an env")
    ap.add_argument("--no-learned", action="store_true", help="leave out the shipped policies' rows")
    ap.add_argument("--curves-dir", default=None, help="folder of learning-curve PNGs (one per env)")
    ap.add_argument("--autorotation-heights", action="store_true", help="add the autorotation start-height section")
    ap.add_argument("--note", action="append", default=[], help="a line of text added under the header")
    ap.add_argument("--out", default=str(ROOT / "docs" / "baselines.md"))
    args = ap.parse_args()
    t0 = time.perf_counter()
    cmd = "python scripts/score_table.py " + shlex.join(sys.argv[1:])
    lines = ["# Benchmark table", "",
             f"Generated by `{cmd.strip()}`: every registered env at its registry defaults (episode length, task "
             "options; the env's own reset noise, or where it has none `agents.evaluate.EVAL_RESET_NOISE`: 0.5 m, "
             "0.3 m/s, 1 deg, 1 deg/s) x every classical agent that fits it x aircraft, "
             f"{args.episodes} episodes per row (seeds 0-{args.episodes - 1}), each env scored by its own criterion "
             "(`agents.evaluate`: its docstring, and the criterion column of `heligym eval`). Rows as "
             "`heligym eval AGENT ENV --episodes N` prints them (`agents.evaluate.benchmark_row`). RMS pos / speed: "
             "to the env's own (moving) reference; the task score: the env's own score.", "",
             f"Versions: heligym {heligym.__version__}, gymnasium {gymnasium.__version__}, numpy {np.__version__}, "
             f"Python {platform.python_version()}.", ""]
    lines += list(args.note) + ([""] if args.note else [])
    rows, refused = classical_rows(args.episodes, tuple(args.aircraft), tuple(args.envs), tuple(args.agents))
    lines += ["## Classical agents", "", ROW_HEADER, *rows, "",
              "Refused by `make_agent` (the agent does not fly the task): " + "; ".join(refused) + ".", ""]
    learned = [tuple(e.split("=", 1)) for e in args.learned]
    lines += ["## Learned agents", "", "<!-- learned agents' rows: scripts/score_table.py learned_rows -->", ""]
    lr = learned_rows(args.episodes, learned, shipped=not args.no_learned)
    lines += [ROW_HEADER, *lr] if lr else ["None."]
    lines += ["", *learning_curve_section(args.curves_dir)]
    if args.autorotation_heights:
        lines += ["", *autorotation_height_rows(args.episodes)]
    lines += kept_sections(Path(args.out))
    Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out} ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)


# sections of the table's file written by other scripts (their own commands in their text), kept
# as they are when the table is regenerated
KEPT_SECTIONS = ("## RL over a stabilized aircraft", "## RL on the mission tasks")


def kept_sections(path: Path) -> list[str]:
    """The ``KEPT_SECTIONS`` of the file at ``path`` (each to the next ``## `` heading), as lines."""
    if not path.is_file():
        return []
    out, keep = [], False
    for line in path.read_text().splitlines():
        if line.startswith("## "):
            keep = line.startswith(KEPT_SECTIONS)
            if keep:
                out.append("")
        if keep:
            out.append(line)
    return out


if __name__ == "__main__":
    main()
