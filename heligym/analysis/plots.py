"""Figures of the analysis layer: a trim sweep, a discrete-gust response.

matplotlib is imported inside each function (its Agg canvas, no pyplot, no display needed), so
importing this module, or anything of ``heligym.physics`` / ``heligym.wind`` /
``heligym.analysis``, never imports matplotlib. Degrees only here, at the plot edge.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..physics import conventions as cv
from .linearize import LIN_STATE_NAMES

if TYPE_CHECKING:
    from .gust import GustResponse
    from .trim import TrimResult


def plot_trim_sweep(results: Sequence[TrimResult], path: "str | Path", reference: bool | None = None) -> Path:
    """Write a PNG of a trim sweep: six panels (controls, attitude, power) vs airspeed.

    ``reference``: overlay the published Bo105 data of ``heligym.analysis.reference_data``
    (None: when the aircraft is ``bo105``). Uses matplotlib's Agg canvas (no pyplot, no display needed).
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


def plot_gust_response(response: GustResponse, path: "str | Path") -> Path:
    """Write a PNG of a ``GustResponse`` (matplotlib Agg, no display): the wind at the hub (and
    c.g., tail rotor, empennage); u v w; q p r; theta phi; thrust; flapping; height; the
    (constant) controls. States as changes from the trim, the linear prediction dashed in the
    same colour."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    t = response.t
    x0 = response.trim.state
    deg = math.degrees(1.0)
    fig = Figure(figsize=(12.0, 11.5), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(4, 2, sharex=True)
    lin_style = dict(ls="--", lw=1.3)
    index = {"u": cv.U, "v": cv.V, "w": cv.W, "p": cv.P, "q": cv.Q, "r": cv.R, "phi": cv.PHI,
             "theta": cv.THETA}
    colours = {"u": "C0", "w": "C1", "v": "C2", "q": "C0", "p": "C2", "r": "C3", "theta": "C0", "phi": "C2"}

    def gust_span(ax):
        for g in response.gusts:
            dur = g.duration_s if g.duration_s is not None else (
                g.length_m / response.v_ref_mps if g.length_m is not None else 0.0)
            if g.shape == "step" or dur <= 0:
                ax.axvline(g.start_s, color="0.6", lw=0.8, ls=":")
            else:
                ax.axvspan(g.start_s, g.start_s + dur, color="0.85", alpha=0.5, lw=0)

    def states(ax, names, scale, ylabel, unit):
        handles = []
        for name in names:
            idx, c = index[name], colours[name]
            sym = {"phi": r"\phi", "theta": r"\theta"}.get(name, name)
            trim_val = x0[idx] * scale
            trim_val = 0.0 if abs(trim_val) < 5e-3 else trim_val
            h, = ax.plot(t, (response.x[:, idx] - x0[idx]) * scale, color=c, lw=1.8,
                         label=rf"$\Delta {sym}$ (trim {trim_val:.2f} {unit})")
            ax.plot(t, response.lin_dx[:, LIN_STATE_NAMES.index(name)] * scale, color=c, **lin_style)
            handles.append(h)
        handles.append(Line2D([], [], color="0.3", **lin_style, label="linear model"))
        ax.legend(handles=handles, fontsize=7.5, loc="best")
        ax.set_ylabel(ylabel)

    ax = axes[0, 0]
    parts = (("hub", cv.WIND_HUB, "-", 1.8), ("c.g.", cv.WIND_N, ":", 1.4), ("tail rotor", cv.WIND_TAIL, "--", 1.2),
             ("empennage", cv.WIND_EMP, "-.", 1.2))
    comps = [j for j in range(3) if np.any(response.wind[:, [b + j for _, b, _, _ in parts]] != 0.0)] or [0, 1, 2]
    for j in comps:
        for pname, base, ls, lw in (parts if response.penetration else parts[:1]):
            ax.plot(t, response.wind[:, base + j], color=f"C{j}", ls=ls, lw=lw,
                    label=f"{('north', 'east', 'down')[j]}, {pname}")
    ax.set_ylabel("wind, earth axes [m/s]\n(NED: up is negative down)")
    ax.legend(fontsize=7.5, loc="best")
    states(axes[0, 1], ("u", "w", "v"), 1.0, "body velocity change [m/s]", "m/s")
    states(axes[1, 0], ("q", "p", "r"), deg, "body rate change [deg/s]", "deg/s")
    states(axes[1, 1], ("theta", "phi"), deg, "attitude change [deg]", "deg")
    ax = axes[2, 0]
    ax.plot(t, response.aux[:, cv.A_THRUST] / 1e3, color="C0", lw=1.8, label="main rotor thrust")
    ax.axhline(response.trim.outputs["thrust"] / 1e3, color="0.4", lw=0.9, ls=":", label="trim")
    ax.set_ylabel("thrust [kN]")
    ax.legend(fontsize=7.5, loc="best")
    ax = axes[2, 1]
    ax.plot(t, response.aux[:, cv.A_BETA1C] * deg, color="C0", lw=1.8, label=r"$\beta_{1c}$ (+ disc forward)")
    ax.plot(t, response.aux[:, cv.A_BETA1S] * deg, color="C2", lw=1.8, label=r"$\beta_{1s}$ (+ disc to port)")
    ax.set_ylabel("flapping, hub axes [deg]")
    ax.legend(fontsize=7.5, loc="best")
    ax = axes[3, 0]
    ax.plot(t, -(response.x[:, cv.ZD] - x0[cv.ZD]), color="C1", lw=1.8, label="height change (nonlinear)")
    ax.set_ylabel("height change [m]")
    ax.legend(fontsize=7.5, loc="best")
    ax = axes[3, 1]
    for j, lab in enumerate((r"$\theta_0$", r"$\theta_{1s}$", r"$\theta_{1c}$", r"$\theta_{0T}$")):
        ax.plot(t, np.full(t.size, response.controls[j] * deg), color=f"C{j}", lw=1.8,
                label=f"{lab} = {response.controls[j] * deg:.2f} deg")
    ax.set_ylabel("controls, held at trim [deg]")
    ax.legend(fontsize=7.5, loc="center right", ncols=2)
    for ax in axes.ravel():
        gust_span(ax)
        ax.grid(True, alpha=0.3)
        ax.margins(x=0)
    for ax in axes[3]:
        ax.set_xlabel("time [s]")
    fig.suptitle(response.description + "\nsolid: nonlinear model; dashed: linearized model (uniform gust, no "
                 "penetration delay); shaded: gust front passing the c.g.", fontsize=10.5)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
