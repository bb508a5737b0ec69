"""Command line: ``heligym trim``, ``heligym linearize`` and ``heligym aircraft``.

Examples::

    heligym trim bo105 --speed-kt 0 40 80 120 --csv trim.csv --plot trim.png
    heligym linearize bo105 --speed-kt 60 --json lin.json
    heligym aircraft

Bad input (unknown aircraft, untrimmable condition, invalid number) prints
``heligym: error: <message>`` to stderr and returns exit code 2.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from .aircraft import BUNDLED, AircraftError, load_aircraft
from .linearize import LinearModel, linearize
from .trim import TrimError, TrimResult, trim, trim_sweep

# Columns of the printed trim table (keys of TrimResult.summary(); units in the names).
TRIM_COLUMNS = (
    "speed_kt", "theta0_deg", "theta1s_deg", "theta1c_deg", "theta0T_deg", "pitch_deg", "roll_deg",
    "power_kW", "power_main_rotor_kW", "beta0_deg", "beta1c_deg", "beta1s_deg", "residual",
)
STATE_UNITS = {"u": "m/s", "w": "m/s", "q": "rad/s", "theta": "rad", "v": "m/s", "p": "rad/s",
               "phi": "rad", "r": "rad/s"}
MODE_COLUMNS = ("mode", "real_1/s", "imag_rad/s", "freq_rad/s", "damping", "period_s",
                "t_half_or_double_s", "stability")


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors raise instead of exiting (main returns 2)."""

    def error(self, message: str):
        """Raise ``_UsageError`` carrying the usage line and the message."""
        raise _UsageError(f"{message}\n{self.format_usage().rstrip()}")


class _UsageError(Exception):
    """A command-line usage error (bad or missing argument)."""


def _fmt(value, width: int = 10) -> str:
    """Format a table cell: floats fixed-point (scientific when tiny), others as text."""
    if isinstance(value, float):
        if not math.isfinite(value):
            return f"{'-':>{width}}"
        if value != 0.0 and abs(value) < 1e-3:
            return f"{value:>{width}.2e}"
        return f"{value:>{width}.3f}"
    return f"{value!s:>{width}}"


def format_table(columns: Sequence[str], rows: Sequence[Sequence], first_width: int | None = None) -> str:
    """Right-aligned text table; each column as wide as its header (at least 10 characters)."""
    widths = [max(10, len(c)) for c in columns]
    if first_width is not None:
        widths[0] = first_width
    lines = [" ".join(f"{c:>{w}}" for c, w in zip(columns, widths))]
    for row in rows:
        lines.append(" ".join(_fmt(v, w) for v, w in zip(row, widths)))
    return "\n".join(lines)


def _json_value(x):
    """A JSON-safe value: complex as [re, im], non-finite floats as null, numpy scalars as float."""
    if isinstance(x, complex):
        return [_json_value(x.real), _json_value(x.imag)]
    if isinstance(x, bool) or isinstance(x, (int, str)) or x is None:
        return x
    x = float(x)
    return x if math.isfinite(x) else None


def _write_json(path: str, obj) -> None:
    """Write ``obj`` as indented JSON (strict: no NaN/Infinity tokens)."""
    Path(path).write_text(json.dumps(obj, indent=2, allow_nan=False) + "\n", encoding="utf-8")


def _write_csv(path: str, columns: Sequence[str], rows: Sequence[dict]) -> None:
    """Write dict rows as CSV with a header line."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(columns))
        w.writeheader()
        w.writerows(rows)


def plot_trim_sweep(results: Sequence[TrimResult], path: "str | Path", reference: bool | None = None) -> Path:
    """Write a PNG of a trim sweep: six panels (controls, attitude, power) vs airspeed.

    ``reference``: overlay the published Bo105 data of ``heligym.reference_data`` (None: when
    the aircraft is ``bo105``). Uses matplotlib's Agg canvas (no pyplot, no display needed).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .reference_data import BO105_TRIM_REFERENCE

    if not results:
        raise ValueError("plot_trim_sweep needs at least one trim result")
    rows = [r.summary() for r in results]
    name = results[0].aircraft
    if reference is None:
        reference = name == "bo105"
    v = [r["speed_kt"] for r in rows]
    fig = Figure(figsize=(12.0, 7.5), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 3, sharex=True).ravel()
    dig = BO105_TRIM_REFERENCE["trim_digitized_vs_speed"]
    hsim = BO105_TRIM_REFERENCE["trim_attitudes_helisim_0_140kt"]
    hover = BO105_TRIM_REFERENCE["trim_hover_CR3144"]
    model = dict(color="C0", lw=1.8, marker=".", ms=5)
    pad = dict(ls="none", marker="o", mfc="none", color="k", ms=5, label="Padfield figs (digitized)")
    cr = dict(ls="none", marker="s", color="C3", ms=6, label="NASA CR-3144 (hover)")
    panels = (
        ("theta0_deg", r"collective $\theta_0$ [deg]", "theta0_deg", "theta_MR_deg"),
        ("theta1s_deg", r"longitudinal cyclic $\theta_{1s}$ [deg]", "theta1s_deg", None),
        ("theta1c_deg", r"lateral cyclic $\theta_{1c}$ [deg]", "theta1c_deg", None),
        ("theta0T_deg", r"tail rotor collective $\theta_{0T}$ [deg]", "theta0T_deg", "theta_TR_deg"),
    )
    for ax, (key, label, ref_key, hover_key) in zip(axes, panels):
        ax.plot(v, [r[key] for r in rows], label=f"heligym {name}", **model)
        if reference:
            ax.plot(dig[ref_key]["V_kt"], dig[ref_key]["val"], **pad)
            if hover_key:
                ax.plot([0.0], [hover[hover_key]], **cr)
        ax.set_ylabel(label)
    ax = axes[4]
    ax.plot(v, [r["pitch_deg"] for r in rows], label=r"heligym pitch $\Theta$", **model)
    ax.plot(v, [r["roll_deg"] for r in rows], label=r"heligym roll $\Phi$", **{**model, "color": "C1"})
    if reference:
        ax.plot(hsim["V_kt"], hsim["Theta_deg"], ls="--", color="C0", marker="^", ms=5,
                label=r"Helisim (from A matrices) $\Theta$")
        ax.plot(hsim["V_kt"], hsim["Phi_deg"], ls="--", color="C1", marker="^", ms=5,
                label=r"Helisim (from A matrices) $\Phi$")
        ax.plot(dig["Theta_deg"]["V_kt"], dig["Theta_deg"]["val"],
                **{**pad, "label": pad["label"] + r" $\Theta$"})
        ax.plot([0.0, 0.0], [hover["Theta_deg"], hover["Phi_deg"]], **cr)
    ax.set_ylabel(r"pitch $\Theta$, roll $\Phi$ [deg]")
    ax = axes[5]
    ax.plot(v, [r["power_kW"] for r in rows], label="heligym total", **model)
    ax.plot(v, [r["power_main_rotor_kW"] for r in rows], label="heligym main rotor",
            **{**model, "ls": ":", "marker": None})
    if reference:
        ax.plot(dig["power_kW"]["V_kt"], dig["power_kW"]["val"], **pad)
    ax.set_ylabel("power [kW]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes[3:]:
        ax.set_xlabel("true airspeed [kt]")
    cond = results[0]
    fig.suptitle(f"{name} trim vs airspeed (climb {cond.climb_rate_mps:g} m/s, altitude "
                 f"{cond.altitude_m:g} m, sideslip {cond.sideslip_deg:g} deg)")
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


def _no_trim(ac_name: str, speeds: Sequence[float]) -> TrimError:
    """The TrimError for a solve whose speed continuation recursed without converging."""
    return TrimError(f"trim did not converge for {ac_name} at speed_kt={list(speeds)} (the solver's "
                     "speed continuation recursed without converging); the condition is likely outside "
                     "the model's envelope")


def cmd_trim(args: argparse.Namespace) -> int:
    """``heligym trim``: trim sweep, aligned table, optional JSON/CSV/PNG."""
    ac = load_aircraft(args.aircraft)
    try:
        results = trim_sweep(ac, args.speed_kt, climb_rate_mps=args.climb_rate_mps,
                             altitude_m=args.altitude_m, sideslip_deg=args.sideslip_deg)
    except RecursionError:  # trim()'s continuation can recurse without end far outside the envelope
        raise _no_trim(ac.name, args.speed_kt) from None
    rows = [r.summary() for r in results]
    print(f"{ac.name} trim (climb {args.climb_rate_mps:g} m/s, altitude {args.altitude_m:g} m, "
          f"sideslip {args.sideslip_deg:g} deg)")
    print(format_table(TRIM_COLUMNS, [[row[c] for c in TRIM_COLUMNS] for row in rows]))
    if args.json:
        _write_json(args.json, [{k: _json_value(x) for k, x in row.items()} for row in rows])
    if args.csv:
        _write_csv(args.csv, list(rows[0]), rows)
    if args.plot:
        plot_trim_sweep(results, args.plot)
    return 0


def _mode_rows(lm: LinearModel) -> list[dict]:
    """Rows of the eigenvalue table (one per real root or complex pair)."""
    rows = []
    for m in lm.modes():
        ev = m["eigenvalue"]
        rows.append({
            "mode": m["name"], "real_1/s": float(ev.real), "imag_rad/s": abs(float(ev.imag)),
            "freq_rad/s": m["frequency_rad_s"], "damping": m["damping_ratio"],
            "period_s": m["period_s"], "t_half_or_double_s": m["time_to_half_or_double_s"],
            "stability": "stable" if m["stable"] else "UNSTABLE",
        })
    return rows


def cmd_linearize(args: argparse.Namespace) -> int:
    """``heligym linearize``: trim, linearize, print A, B and the modes; optional JSON/CSV."""
    ac = load_aircraft(args.aircraft)
    try:
        tr = trim(ac, speed_kt=args.speed_kt, altitude_m=args.altitude_m)
    except RecursionError:  # see cmd_trim
        raise _no_trim(ac.name, [args.speed_kt]) from None
    lm = linearize(ac, tr)
    labels = [f"{s} [{STATE_UNITS.get(s, '?')}]" for s in lm.state_names]
    print(f"{ac.name} linearized at {args.speed_kt:g} kt, altitude {args.altitude_m:g} m: "
          "x_dot = A x + B u (SI units: m/s, rad, rad/s; controls in rad)")
    print("\nA (d x_dot / d x); columns: states")
    print(format_table(["state", *lm.state_names], [[lab, *row] for lab, row in zip(labels, lm.A.tolist())],
                       first_width=13))
    print("\nB (d x_dot / d u); columns: controls [rad]")
    print(format_table(["state", *lm.control_names], [[lab, *row] for lab, row in zip(labels, lm.B.tolist())],
                       first_width=13))
    rows = _mode_rows(lm)
    print("\nmodes (imag: +/- for an oscillatory pair; t_half_or_double: time to half (stable) or "
          "double (unstable) amplitude)")
    print(format_table(MODE_COLUMNS, [[r[c] for c in MODE_COLUMNS] for r in rows], first_width=20))
    if args.json:
        modes = [{k: _json_value(x) for k, x in m.items()} for m in lm.modes()]
        _write_json(args.json, {
            "aircraft": ac.name, "speed_kt": tr.speed_kt, "altitude_m": tr.altitude_m,
            "A": lm.A.tolist(), "B": lm.B.tolist(), "state_names": list(lm.state_names),
            "control_names": list(lm.control_names), "modes": modes,
        })
    if args.csv:
        _write_csv(args.csv, MODE_COLUMNS, rows)
    return 0


def cmd_aircraft(args: argparse.Namespace) -> int:
    """``heligym aircraft``: list the bundled aircraft with mass and main rotor radius."""
    rows = []
    for name in BUNDLED:
        ac = load_aircraft(name)
        radius = float(ac["main_rotor"]["radius_m"])
        rows.append([name, ac.mass_kg, radius, ac["meta"].get("description", "")])
    widths = (8, 10, 15)
    print(f"{'name':<{widths[0]}} {'mass_kg':>{widths[1]}} {'rotor_radius_m':>{widths[2]}}  description")
    for name, mass, radius, desc in rows:
        print(f"{name:<{widths[0]}} {mass:>{widths[1]}.1f} {radius:>{widths[2]}.3f}  {desc}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with the ``trim``, ``linearize`` and ``aircraft`` subcommands."""
    p = _Parser(prog="heligym", description="Helicopter flight dynamics: trim and linearization.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    aircraft_help = "bundled aircraft name (" + ", ".join(BUNDLED) + ") or path to a TOML file"

    t = sub.add_parser("trim", help="trim at one or more airspeeds (warm-started sweep)")
    t.add_argument("aircraft", help=aircraft_help)
    t.add_argument("--speed-kt", type=float, nargs="+", required=True, metavar="V",
                   help="true airspeed(s), kt")
    t.add_argument("--climb-rate-mps", type=float, default=0.0, metavar="X", help="climb rate, m/s")
    t.add_argument("--altitude-m", type=float, default=0.0, metavar="H", help="altitude (ISA), m")
    t.add_argument("--sideslip-deg", type=float, default=0.0, metavar="B", help="sideslip angle, deg")
    t.add_argument("--json", metavar="FILE", help="write the rows as a JSON list")
    t.add_argument("--csv", metavar="FILE", help="write the rows as CSV")
    t.add_argument("--plot", metavar="FILE.png", help="write a PNG of the sweep")
    t.set_defaults(func=cmd_trim)

    lin = sub.add_parser("linearize", help="trim, then linearize (Padfield states u w q theta v p phi r)")
    lin.add_argument("aircraft", help=aircraft_help)
    lin.add_argument("--speed-kt", type=float, default=0.0, metavar="V", help="true airspeed, kt")
    lin.add_argument("--altitude-m", type=float, default=0.0, metavar="H", help="altitude (ISA), m")
    lin.add_argument("--json", metavar="FILE", help="write A, B and the modes as JSON")
    lin.add_argument("--csv", metavar="FILE", help="write the eigenvalue table as CSV")
    lin.set_defaults(func=cmd_linearize)

    a = sub.add_parser("aircraft", help="list the bundled aircraft")
    a.set_defaults(func=cmd_aircraft)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 ok, 2 bad input or failed trim)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except _UsageError as exc:
        print(f"heligym: error: {exc}", file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help
        return int(exc.code or 0) if not isinstance(exc.code, str) else 2
    try:
        return args.func(args)
    except (AircraftError, TrimError, ValueError, OSError) as exc:
        print(f"heligym: error: {exc}", file=sys.stderr)
        return 2
