"""The ``fly``, ``eval``, ``train`` and ``tune`` commands of the ``heligym`` program, a plugin.

``add_agent_commands`` is the entry point ``agents`` of the group ``heligym.commands``
(``pyproject.toml``): ``heligym.cli.main`` finds it with ``importlib.metadata`` and adds these
commands to its own (agents need heligym; ``heligym`` itself never imports this package).

``heligym fly AGENT [ENV_ID] [--aircraft A] [--seconds T] [--seed S] [--reset-noise SPEC]
[--speed-kt V] [--gust-mps A] [--gust-direction DIR] [--gust-length-m L | --gust-duration-s D]
[--gust-start-s S] [--turbulence light|moderate|severe] [--no-default-wind] [--plot FILE.png]
[--render] [--video DIR]``

``heligym eval AGENT [ENV_ID] [--episodes N] [--seed S] [--aircraft A] [--seconds T]
[--settle-s T] [--reset-noise SPEC] [--speed-kt V] [--intensity I] [--json FILE] [--video DIR]``

``heligym train {ppo,sac} [ENV_ID] [--aircraft A] [--timesteps N] [--seed S] [--out DIR]
[--hyperparams FILE.toml] [--eval-episodes E] [--seeds SPEC [--backend local|ray]]``

``heligym imitate [ENV_ID] [--expert pid|lqr|landing|autorotation] [--aircraft A] [--iterations K]
[--episodes E] [--eval-each N] [--prev-action-noise SIGMA] [--seed S] [--out DIR]
[--hyperparams FILE.toml] [--guidance KEY=VALUE] [--eval-episodes N]`` (DAgger of a classical
agent, ``agents.imitation``)

``heligym tune {ppo,sac} [ENV_ID] [--samples K] [--timesteps N] [--iterations R] [--episodes E]
[--seed S] [--out DIR] [--backend ray] [--address ADDR]`` (Ray is the only backend: the default)

Every bad argument is a one-line error naming it (exit status 2).
"""

from __future__ import annotations

import argparse
import collections
import difflib
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from heligym.physics.aircraft import BUNDLED
from heligym.wind import random_gust_recipe

from . import AGENTS, PRETRAINED
from .evaluate import EVAL_RESET_NOISE, ROW_HEADER, SETTLE_S, benchmark_row, evaluate, format_row, training_record
from .fly import fly, gust_wind

# the reset noise the bundled PPO/SAC Hover-v0 agents were trained with (agents/hyperparams)
TRAINING_RESET_NOISE = {"position_m": 1.0, "velocity_mps": 0.5, "attitude_deg": 2.0, "rates_dps": 2.0}
NOISE_UNITS = {"position_m": ("position", "m"), "velocity_mps": ("velocity", "m/s"),
               "attitude_deg": ("attitude", "deg"), "rates_dps": ("rates", "deg/s")}


# ---------------------------------------------------------------------------------------------
# Argument types: each error names the argument (argparse prefixes "argument --NAME:")
# ---------------------------------------------------------------------------------------------
def _int(text: str, low: int) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < low:
        raise argparse.ArgumentTypeError(f"{text!r} must be {'positive' if low == 1 else 'non-negative'}")
    return v


def positive_int(text: str) -> int:
    return _int(text, 1)


def nonneg_int(text: str) -> int:
    return _int(text, 0)


def _float(text: str, positive: bool) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(v) or v < 0 or (positive and v == 0):
        raise argparse.ArgumentTypeError(f"{text!r} must be a {'positive' if positive else 'non-negative'} "
                                         "finite number")
    return v


def positive_float(text: str) -> float:
    return _float(text, True)


def nonneg_float(text: str) -> float:
    return _float(text, False)


def parse_reset_noise(text: str) -> dict[str, float]:
    """``--reset-noise``: "training" (``TRAINING_RESET_NOISE``), "eval" (``EVAL_RESET_NOISE``),
    "none" (the exact trim) or comma-separated KEY=VALUE pairs of the env's ``reset_noise`` keys
    (e.g. "position_m=1,attitude_deg=2")."""
    if text == "training":
        return dict(TRAINING_RESET_NOISE)
    if text == "eval":
        return dict(EVAL_RESET_NOISE)
    if text == "none":
        return {}
    out: dict[str, float] = {}
    for item in text.split(","):
        key, sep, val = item.partition("=")
        if not sep:
            raise argparse.ArgumentTypeError(f"{text!r}: expected 'training', 'eval', 'none' or KEY=VALUE pairs")
        if key.strip() not in NOISE_UNITS:
            raise argparse.ArgumentTypeError(f"{key.strip()!r} is not a reset-noise key; expected one of "
                                             f"{tuple(NOISE_UNITS)}")
        try:
            out[key.strip()] = float(val)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{key.strip()}={val!r}: not a number") from None
    return out


def describe_noise(noise: dict) -> str:
    if not noise:
        return "none (the exact trim)"
    parts = [f"{NOISE_UNITS[k][0]} {v:g} {NOISE_UNITS[k][1]}" for k, v in noise.items() if k in NOISE_UNITS]
    return ", ".join(parts) + " (uniform in +-value per axis, drawn from the seed)"


def check_env_id(env_id: str) -> None:
    """ValueError naming ``env_id`` (and the nearest registered ids) unless it is registered."""
    import gymnasium as gym

    if env_id in gym.registry:
        return
    ids = sorted(k for k in gym.registry if k.startswith("heligym/"))
    close = difflib.get_close_matches(env_id, ids, n=1) or difflib.get_close_matches(f"heligym/{env_id}", ids, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise ValueError(f"ENV_ID {env_id!r} is not a registered environment{hint} (heligym's: {', '.join(ids)})")


def _gym_errors(env_id: str):
    """A context that turns gymnasium's own errors (an env it cannot make) into ValueErrors naming the env."""
    import contextlib

    import gymnasium as gym

    @contextlib.contextmanager
    def ctx():
        try:
            yield
        except gym.error.Error as exc:
            raise ValueError(f"{env_id}: {exc}") from exc

    return ctx()


def _env_kwargs(args: argparse.Namespace) -> dict:
    kw: dict = {}
    if getattr(args, "aircraft", None) is not None:
        kw["aircraft"] = args.aircraft
    if getattr(args, "speed_kt", None) is not None:
        kw["speed_kt"] = args.speed_kt
    if getattr(args, "seconds", None) is not None:
        kw["max_episode_seconds"] = args.seconds
    if getattr(args, "reset_noise", None) is not None:
        kw["reset_noise"] = args.reset_noise
    return kw


def env_default_wind(env_id: str) -> dict | None:
    """The ``wind=`` an env id flies by default (its registry keyword or its task's default)."""
    import gymnasium as gym

    from heligym.envs.registration import TASKS

    spec = gym.spec(env_id)
    if "wind" in spec.kwargs:
        return spec.kwargs["wind"]
    task = TASKS.get(spec.kwargs.get("task", ""))
    return dict(task.env_defaults.get("wind") or {}) if task is not None else None


def _print_videos(folder: str | None, before: set) -> None:
    if folder is None:
        return
    new = sorted(set(Path(folder).glob("*.mp4")) - before)
    if new:
        for p in new:
            print(f"wrote {p}")
    else:
        print(f"no video written into {folder}")


def _videos(folder: str | None) -> set:
    return set(Path(folder).glob("*.mp4")) if folder is not None and Path(folder).is_dir() else set()


# ---------------------------------------------------------------------------------------------
# fly
# ---------------------------------------------------------------------------------------------
def cmd_fly(args: argparse.Namespace) -> int:
    """Fly one episode and print its summary (and write a plot)."""
    check_env_id(args.env)
    kw = _env_kwargs(args)
    default_wind = None if args.no_default_wind else env_default_wind(args.env)
    wind = gust_wind(args.gust_mps, args.gust_direction, args.gust_length_m, args.gust_duration_s,
                     args.gust_start_s, args.turbulence, base=default_wind)
    if wind is not None:
        kw["wind"] = wind
    elif args.no_default_wind:
        kw["wind"] = None
    if default_wind and (args.gust_mps or args.turbulence):
        print(f"wind: {args.env}'s own ({', '.join(sorted(default_wind))}) with the given "
              f"{'gust' if args.gust_mps else ''}{' and ' if args.gust_mps and args.turbulence else ''}"
              f"{'turbulence' if args.turbulence else ''} (--no-default-wind: without the env's own)")
    before = _videos(args.video)
    with _gym_errors(args.env):
        ep = fly(args.agent, args.env, seconds=args.seconds, seed=args.seed,
                 render="human" if args.render else None, video_dir=args.video, **kw)
    s = ep.summary()
    width = max(len(k) for k in s)
    for k, v in s.items():
        print(f"{k:>{width}}  {v:.3f}" if isinstance(v, float) else f"{k:>{width}}  {v}")
    if args.plot:
        print(f"wrote {ep.plot(args.plot)}")
    _print_videos(args.video, before)
    return 0


# ---------------------------------------------------------------------------------------------
# eval
# ---------------------------------------------------------------------------------------------
# (key, label, format): "%" a rate, "deg" radians shown in degrees; only keys present are printed
DETAILS = (
    ("return", "return", ".1f"), ("success_rate", "success rate", "%"),
    ("desired_rate", "ADS-33 desired", "%"), ("adequate_rate", "ADS-33 adequate or better", "%"),
    ("complete_rate", "stopped at the end point", "%"), ("waypoints", "waypoints reached", ".2f"),
    ("safe_rate", "safe touchdowns", "%"), ("touchdown_rate", "touched down", "%"),
    ("max_pos_hold_m", "max position error after settling [m]", ".3f"),
    ("max_pos_m", "max position error [m]", ".3f"), ("rms_pos_m", "RMS position error [m]", ".3f"),
    ("rms_cross_m", "RMS cross-track error [m]", ".3f"), ("rms_alt_m", "RMS altitude error [m]", ".3f"),
    ("rms_track_m", "RMS track error (cross, height) [m]", ".3f"),
    ("max_airspeed_err_kt", "max airspeed error after settling [kt]", ".2f"),
    ("max_alt_m", "max altitude error [m]", ".3f"),
    ("rms_speed_mps", "RMS speed error [m/s]", ".3f"), ("rms_vel_mps", "RMS ground velocity error [m/s]", ".3f"),
    ("max_speed_kt", "max ground speed [kt]", ".1f"), ("max_track_m", "max cross-track error [m]", ".2f"),
    ("max_height_m", "max height [m]", ".1f"), ("end_distance_m", "final distance to the end point [m]", ".2f"),
    ("final_pos_m", "final distance to the hover point [m]", ".3f"),
    ("max_heading_error_deg", "max heading error [deg]", ".2f"),
    ("rms_att_rad", "RMS attitude error [deg]", "deg"), ("control_effort", "control effort [stick RMS]", ".4f"),
    ("failure_time_s", "engine failure at [s]", ".2f"),
    ("min_rotor_pct", "min rotor speed after the failure [%]", ".1f"),
    ("max_rotor_pct", "max rotor speed [%]", ".1f"), ("max_sink_rate_mps", "max sink rate in the air [m/s]", ".2f"),
    ("td_time_s", "touchdown time [s]", ".1f"), ("td_sink_mps", "touchdown sink rate [m/s]", ".2f"),
    ("td_ground_speed_mps", "touchdown ground speed [m/s]", ".2f"),
    ("td_attitude_deg", "touchdown max |roll|, |pitch| [deg]", ".1f"),
    ("td_pad_distance_m", "touchdown distance to the pad [m]", ".2f"),
    ("length", "episode length [steps]", ".0f"),
)


# labels of the position metrics by task kind (what the error is measured to)
POSITION_LABELS = {
    "hover": ("distance to the target point", "distance to the target point"),
    "hover_mte": ("distance to the hover point", "distance to the hover point"),
    "forward": ("track error (cross, height)", "track error (cross, height)"),
    "accel_decel": ("cross-track error", "cross-track error"),
    "waypoint": ("track error to the leg (cross, height)", "track error to the leg (cross, height)"),
}


def _label(res: dict, key: str, label: str) -> str:
    kind = res.get("kind")
    if kind in POSITION_LABELS and key in ("max_pos_hold_m", "max_pos_m", "rms_pos_m"):
        what = POSITION_LABELS[kind][0]
        return {"max_pos_hold_m": f"max {what} after settling [m]", "max_pos_m": f"max {what} [m]",
                "rms_pos_m": f"RMS {what} [m]"}[key]
    if key == "rms_speed_mps":
        return {"hover": "RMS ground speed [m/s]", "hover_mte": "RMS ground speed [m/s]",
                "forward": "RMS airspeed error [m/s]"}.get(kind, "RMS speed error to the reference [m/s]")
    if key == "min_rotor_pct" and kind == "landing":
        return "min rotor speed in the air [%]"
    return label


def print_result(res: dict) -> None:
    """The header, the benchmark-table row and the details of an ``evaluate`` result."""
    n, s0 = res["episodes"], res["seed"]
    seeds = f"seed {s0}" if n == 1 else f"seeds {s0}-{s0 + n - 1}"
    print(f"{res['agent']} on {res['env']} ({res['aircraft']}), {n} episode{'s' if n > 1 else ''}, {seeds}, "
          f"{res['episode_seconds']:g} s each")
    print(f"reset noise ({res['reset_noise_source']}): {describe_noise(res['reset_noise'])}")
    print(f"success: {res['criterion']}")
    print(ROW_HEADER)
    print(format_row(benchmark_row(res)))
    lines = []
    for key, label, fmt in DETAILS:
        if key not in res or res[key] is None or not math.isfinite(res[key]):
            continue
        if key == "rms_vel_mps" and res[key] == res.get("rms_speed_mps"):
            continue
        label = _label(res, key, label)
        v, sd = res[key], res.get(key + "_std")
        if fmt == "%":
            text = f"{100 * v:.0f} %"
        elif fmt == "deg":
            text = f"{math.degrees(v):.2f}"
        else:
            text = format(v, fmt)
            if sd is not None and math.isfinite(sd) and sd > 0 and n > 1:
                text += f" +- {format(sd, fmt)}"
            worst = res.get(key + "_worst")
            if worst is not None and math.isfinite(worst) and n > 1:
                text += f" (worst {format(worst, fmt)})"
        if key == "waypoints":
            text += f" of {res.get('n_waypoints', float('nan')):.0f}"
        lines.append((label, text))
    counts = collections.Counter(res["terminations"])
    lines.append(("terminations", ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) or "none"))
    width = max(len(label) for label, _ in lines)
    for label, text in lines:
        print(f"  {label:>{width}}  {text}")


def cmd_eval(args: argparse.Namespace) -> int:
    """Evaluate an agent over seeded episodes and print the benchmark row and the task's metrics."""
    import json

    import gymnasium as gym

    check_env_id(args.env)
    kw = _env_kwargs(args)
    meta = training_record(args.agent) if args.agent not in AGENTS else None
    trained_ac = ((meta or {}).get("env_kwargs") or {}).get("aircraft")
    if args.aircraft is None and trained_ac is not None:
        kw["aircraft"] = trained_ac
        print(f"aircraft {trained_ac!r}: the one {args.agent} was trained on (its train.json)")
    if args.intensity is not None:
        secs = args.seconds
        if secs is None:
            secs = float(gym.spec(args.env).kwargs.get("max_episode_seconds", 30.0))
        kw["wind"] = random_gust_recipe(args.intensity, model="dryden", start_s=(2.0, max(2.0, secs - 5.0)))
    before = _videos(args.video)
    with _gym_errors(args.env):
        res = evaluate(args.agent, args.env, episodes=args.episodes, seed=args.seed, video_dir=args.video,
                       settle_s=args.settle_s, **kw)
    print_result(res)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=1, default=str)
        print(f"wrote {args.json}")
    _print_videos(args.video, before)
    return 0


# ---------------------------------------------------------------------------------------------
# train, tune
# ---------------------------------------------------------------------------------------------
def _fmt(x: float, fmt: str) -> str:
    return format(x, fmt) if isinstance(x, (int, float)) and math.isfinite(x) else "-"


def cmd_train(args: argparse.Namespace) -> int:
    """Train PPO or SAC and save the model with its normalization statistics."""
    from .train import load_hyperparams, parse_seeds, train, train_seeds

    check_env_id(args.env)
    load_hyperparams(args.algo, args.env, args.hyperparams)  # a missing entry is an error before any work
    env_kwargs = {"aircraft": args.aircraft} if args.aircraft is not None else None
    if args.seeds is not None:
        res = train_seeds(args.algo, args.env, args.timesteps, parse_seeds(args.seeds), out_dir=args.out,
                          hyperparams=args.hyperparams, backend=args.backend or "local", address=args.address,
                          env_kwargs=env_kwargs)
        print(f"{args.algo} on {args.env}, {len(res['runs'])} seeds, {args.timesteps} steps each "
              f"({res['backend']} backend); final criterion over {res['episodes']} evaluation episodes:")
        print(f"  {'seed':>6} {'return':>10} {'success':>8} {'RMS pos [m]':>12}  folder")
        for r in res["runs"]:
            print(f"  {r['seed']:>6} {r['return']:>10.1f} {100 * r['success_rate']:>7.0f}% "
                  f"{_fmt(r['rms_pos_m'], '.3f'):>12}  {r['out_dir']}")
        print(f"  return {res['return_mean']:.1f} +- {res['return_std']:.1f}, success "
              f"{100 * res['success_mean']:.0f} +- {100 * res['success_std']:.0f} %; wrote {args.out}/summary.json")
        return 0
    if args.backend is not None or args.address is not None:
        raise ValueError("--backend and --address are for --seeds runs")
    with _gym_errors(args.env):
        out = train(args.algo, args.env, total_timesteps=args.timesteps, seed=args.seed, out_dir=args.out,
                    hyperparams=args.hyperparams, progress_bar=not args.no_progress, env_kwargs=env_kwargs)
    print(f"saved {out / 'model.zip'} (+ vecnormalize.pkl, train.json; the best evaluated model in {out / 'best'})")
    if args.eval_episodes:
        _print_evaluation(out, args.env, args.eval_episodes, 100_000, env_kwargs)
    ac = f" --aircraft {args.aircraft}" if args.aircraft is not None else ""
    print(f"evaluate with: heligym eval {out} {args.env}{ac}  (or {out / 'best'})")
    return 0


def _print_evaluation(out: Path, env_id: str, episodes: int, seed: int, env_kwargs: dict | None) -> None:
    """The final model's evaluation over ``episodes`` seeded episodes, and its benchmark row."""
    res = evaluate(str(out), env_id, episodes=episodes, seed=seed, **(env_kwargs or {}))
    print(f"final model, {episodes} evaluation episodes (seeds {seed}-{seed + episodes - 1}, "
          f"reset noise: {describe_noise(res['reset_noise'])}): return {res['return']:.1f} +- "
          f"{res['return_std']:.1f}, success {100 * res['success_rate']:.0f} % ({res['criterion']})")
    print(ROW_HEADER)
    print(format_row(benchmark_row(res)))


def _guidance_setting(text: str) -> tuple[str, float]:
    key, sep, value = text.partition("=")
    try:
        v = float(value)
    except ValueError:
        v = math.nan
    if not sep or not key or not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"--guidance {text!r}: expected KEY=NUMBER, e.g. anchor_m=2")
    return key, v


def cmd_imitate(args: argparse.Namespace) -> int:
    """DAgger: train a policy that imitates a classical agent from the observation alone."""
    from .imitation import dagger
    from .train import load_hyperparams

    check_env_id(args.env)
    load_hyperparams("ppo", args.env, args.hyperparams)  # the policy's network comes from the PPO file
    env_kwargs = {"aircraft": args.aircraft} if args.aircraft is not None else None
    with _gym_errors(args.env):
        out = dagger(args.env, expert=args.expert, out_dir=args.out, iterations=args.iterations,
                     episodes=args.episodes, seed=args.seed, hyperparams=args.hyperparams, env_kwargs=env_kwargs,
                     guidance=dict(args.guidance or []), prev_action_noise=args.prev_action_noise,
                     eval_episodes=args.eval_each)
    print(f"saved {out / 'model.zip'} (+ vecnormalize.pkl, train.json)")
    if args.eval_episodes:  # the benchmark's seeds: DAgger flew 10000 + i and 20000 + j
        _print_evaluation(out, args.env, args.eval_episodes, 0, env_kwargs)
    ac = f" --aircraft {args.aircraft}" if args.aircraft is not None else ""
    print(f"evaluate with: heligym eval {out} {args.env}{ac}; fine-tune with PPO: init_from = \"{out}\"")
    return 0


def cmd_tune(args: argparse.Namespace) -> int:
    """Ray Tune search (ASHA) over the documented space; writes the best hyperparameter file."""
    from .tune import tune_hyperparams

    res = tune_hyperparams(args.algo, args.env, samples=args.samples, timesteps=args.timesteps,
                           iterations=args.iterations, episodes=args.episodes, seed=args.seed, out=args.out,
                           address=args.address)
    print(f"{args.algo} on {args.env}: {len(res['trials'])} trials (ASHA), best mean return "
          f"{res['best_mean_return']:.1f} with {res['best_config']}")
    print(f"wrote {res['hyperparams_file']}; train with: heligym train {args.algo} {args.env} "
          f"--hyperparams {res['hyperparams_file']}")
    return 0


AIRCRAFT_HELP = f"aircraft: {', '.join(BUNDLED)} or the path of a TOML file (default: the env's, bo105)"
ENV_HELP = "environment id (default heligym/Hover-v0)"
SECONDS_HELP = ("episode length, s (default: the env's own: 30 s for Hover, ForwardFlight and GustRejection, "
                "60 s for HoverMTE, AccelDecel and Landing, 90 s for Waypoint, 120 s for Autorotation)")


def add_agent_commands(sub) -> None:
    """Add ``fly``, ``eval``, ``train`` and ``tune`` to heligym's subparsers (the plugin entry point)."""
    names = ", ".join(sorted(AGENTS) + sorted(PRETRAINED))
    f = sub.add_parser("fly", help="fly one episode of an agent (summary and plot of the env's task)")
    f.add_argument("agent", help=f"agent ({names}) or a saved model (a train OUT directory, OUT/best or a zip)")
    f.add_argument("env", nargs="?", default="heligym/Hover-v0", help=ENV_HELP)
    f.add_argument("--aircraft", default=None, metavar="A", help=AIRCRAFT_HELP)
    f.add_argument("--seconds", type=positive_float, default=None, metavar="T", help=SECONDS_HELP)
    f.add_argument("--seed", type=nonneg_int, default=0, metavar="S", help="reset seed (default 0)")
    f.add_argument("--reset-noise", type=parse_reset_noise, default=None, metavar="SPEC",
                   help="random start offsets: 'eval' (0.5 m, 0.3 m/s, 1 deg, 1 deg/s), 'training' (1 m, 0.5 m/s, "
                        "2 deg, 2 deg/s), 'none' or KEY=VALUE,... (default: the env's own, none)")
    f.add_argument("--speed-kt", type=nonneg_float, default=None, metavar="V",
                   help="airspeed, kt (ForwardFlight, GustRejection, Autorotation, Landing; default: the env's)")
    f.add_argument("--gust-mps", type=float, default=0.0, metavar="A",
                   help="1-cosine gust amplitude, m/s (default 0: none), added to the env's own wind")
    f.add_argument("--gust-direction", default="up", metavar="DIR", help="gust direction (up, east, ...; default up)")
    g = f.add_mutually_exclusive_group()
    g.add_argument("--gust-length-m", type=positive_float, default=40.0, metavar="L",
                   help="gust length, m (default 40)")
    g.add_argument("--gust-duration-s", type=positive_float, default=None, metavar="D", help="gust duration, s")
    f.add_argument("--gust-start-s", type=nonneg_float, default=5.0, metavar="S", help="gust start time, s (default 5)")
    f.add_argument("--turbulence", choices=("light", "moderate", "severe"), default=None,
                   help="add Dryden turbulence (replacing the env's own turbulence)")
    f.add_argument("--no-default-wind", action="store_true",
                   help="without the env's own wind (GustRejection-v0: its turbulence and random gusts)")
    f.add_argument("--plot", metavar="FILE.png", help="write a PNG of the time histories")
    f.add_argument("--render", action="store_true", help="show the flight in a window")
    f.add_argument("--video", metavar="DIR", help="record an MP4 of the flight into DIR (needs moviepy)")
    f.set_defaults(func=cmd_fly)

    e = sub.add_parser("eval", help="evaluate an agent over seeded episodes: one row of the benchmark table")
    e.add_argument("agent", help=f"agent ({names}) or a saved model (a train OUT directory, OUT/best or a zip)")
    e.add_argument("env", nargs="?", default="heligym/Hover-v0", help=ENV_HELP)
    e.add_argument("--episodes", type=positive_int, default=5, metavar="N", help="number of episodes (default 5)")
    e.add_argument("--seed", type=nonneg_int, default=0, metavar="S", help="first seed; episode k: S + k (default 0)")
    e.add_argument("--aircraft", default=None, metavar="A", help=AIRCRAFT_HELP)
    e.add_argument("--seconds", type=positive_float, default=None, metavar="T", help=SECONDS_HELP)
    e.add_argument("--settle-s", type=nonneg_float, default=SETTLE_S, metavar="T",
                   help=f"hover and forward flight: the hold criterion starts here, at most half the episode "
                        f"(default {SETTLE_S:g} s)")
    e.add_argument("--speed-kt", type=nonneg_float, default=None, metavar="V",
                   help="airspeed, kt (ForwardFlight, GustRejection, Autorotation, Landing; default: the env's)")
    e.add_argument("--intensity", choices=("light", "moderate", "severe"), default=None,
                   help="Dryden turbulence and random gusts (replacing the env's wind; GustRejection's own: moderate)")
    e.add_argument("--reset-noise", type=parse_reset_noise, default=None, metavar="SPEC",
                   help="random start offsets, seeded: 'eval' (the default where the env has none: position 0.5 m, "
                        "velocity 0.3 m/s, attitude 1 deg, rates 1 deg/s), 'training' (the agents' training noise: "
                        "1 m, 0.5 m/s, 2 deg, 2 deg/s), 'none' (the exact trim) or KEY=VALUE,... of the env's "
                        "reset_noise keys")
    e.add_argument("--json", metavar="FILE", help="write the metrics as JSON")
    e.add_argument("--video", metavar="DIR", help="record the first episode as MP4 into DIR (needs moviepy)")
    e.set_defaults(func=cmd_eval)

    t = sub.add_parser("train", help="train PPO or SAC (stable-baselines3) on a heligym env")
    t.add_argument("algo", choices=("ppo", "sac"), help="algorithm")
    t.add_argument("env", nargs="?", default="heligym/Hover-v0", help=ENV_HELP)
    t.add_argument("--aircraft", default=None, metavar="A", help=AIRCRAFT_HELP + " (recorded in train.json)")
    t.add_argument("--timesteps", type=positive_int, default=1_000_000, metavar="N",
                   help="total environment steps (default 1000000)")
    t.add_argument("--seed", type=nonneg_int, default=0, metavar="S", help="seed (default 0)")
    t.add_argument("--out", default="runs/model", metavar="DIR", help="output directory (default runs/model)")
    t.add_argument("--hyperparams", default=None, metavar="FILE.toml",
                   help="hyperparameter file, RL Zoo style (default: agents/hyperparams/ALGO.toml)")
    t.add_argument("--eval-episodes", type=nonneg_int, default=5, metavar="E",
                   help="evaluate the final model over E episodes and print its row (default 5; 0: skip)")
    t.add_argument("--no-progress", action="store_true", help="no progress bar")
    t.add_argument("--seeds", default=None, metavar="SPEC",
                   help="train one model per seed (0-9, 0,3,5) into OUT/seed_S and print the final criterion's "
                        "mean and spread (OUT/summary.json)")
    t.add_argument("--backend", choices=("local", "ray"), default=None,
                   help="--seeds: one after another (default) or in parallel on Ray (pip install heligym[scale])")
    t.add_argument("--address", default=None, metavar="ADDR", help="--backend ray: the cluster's address")

    m = sub.add_parser("imitate", help="train a policy by DAgger from a classical agent (the expert)")
    m.add_argument("env", nargs="?", default="heligym/Hover-v0", help=ENV_HELP)
    m.add_argument("--expert", choices=("pid", "lqr", "landing", "autorotation"), default="pid",
                   help="the classical agent imitated (default pid)")
    m.add_argument("--aircraft", default=None, metavar="A", help=AIRCRAFT_HELP + " (recorded in train.json)")
    m.add_argument("--iterations", type=positive_int, default=10, metavar="K",
                   help="DAgger iterations; the expert's share of the actions halves each one (default 10)")
    m.add_argument("--episodes", type=positive_int, default=20, metavar="E",
                   help="episodes flown per iteration (default 20)")
    m.add_argument("--seed", type=nonneg_int, default=0, metavar="S", help="seed (default 0)")
    m.add_argument("--out", default="runs/dagger", metavar="DIR", help="output directory (default runs/dagger)")
    m.add_argument("--hyperparams", default=None, metavar="FILE.toml",
                   help="the PPO file whose policy_kwargs give the network (default: agents/hyperparams/ppo.toml)")
    m.add_argument("--eval-each", type=nonneg_int, default=4, metavar="N",
                   help="after each iteration the learner flies N episodes alone (the learning curve; the best "
                        "goes to OUT/best; default 4)")
    m.add_argument("--prev-action-noise", type=nonneg_float, default=0.1, metavar="SIGMA",
                   help="noise (stick units) on the observed previous action in the fit, against copying it "
                        "(default 0.1)")
    m.add_argument("--guidance", type=_guidance_setting, action="append", metavar="KEY=VALUE",
                   help="a setting of the expert's task guidance (agents.guidance), e.g. anchor_m=2 on Waypoint-v0; "
                        "repeatable (default: none)")
    m.add_argument("--eval-episodes", type=nonneg_int, default=5, metavar="N",
                   help="evaluate the policy over N episodes (seeds 0..N-1) and print its row (default 5; 0: skip)")
    m.set_defaults(func=cmd_imitate)

    u = sub.add_parser("tune", help="hyperparameter search with Ray Tune (ASHA); writes the best as a file for train")
    u.add_argument("algo", choices=("ppo", "sac"), help="algorithm")
    u.add_argument("env", nargs="?", default="heligym/Hover-v0", help=ENV_HELP)
    u.add_argument("--samples", type=int, default=8, metavar="K", help="configurations to try (default 8)")
    u.add_argument("--timesteps", type=int, default=200_000, metavar="N",
                   help="environment steps per trial (default 200000)")
    u.add_argument("--iterations", type=int, default=4, metavar="R",
                   help="evaluation rounds per trial (ASHA stops trials between them; default 4)")
    u.add_argument("--episodes", type=int, default=2, metavar="E", help="evaluation episodes per round (default 2)")
    u.add_argument("--seed", type=int, default=0, metavar="S", help="training seed of every trial (default 0)")
    u.add_argument("--out", default="runs/tune", metavar="DIR", help="output directory (default runs/tune)")
    u.add_argument("--backend", choices=("ray",), default="ray",
                   help="ray, the only backend and the default (pip install heligym[scale])")
    u.add_argument("--address", default=None, metavar="ADDR", help="the Ray cluster's address (default: local)")
    u.set_defaults(func=cmd_tune)
    t.set_defaults(func=cmd_train)


def main(argv: Sequence[str] | None = None) -> int:
    """The ``heligym`` command line, for old callers: ``heligym.cli.main(argv)`` (which adds
    these commands itself, as an installed plugin)."""
    from heligym.cli import main as heligym_main

    return heligym_main(argv)


if __name__ == "__main__":
    sys.exit(main())
