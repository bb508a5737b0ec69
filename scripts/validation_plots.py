"""Write the Bo105 validation figures under ``docs/img/``.

* ``bo105_trim.png``: trim 0-140 kt (10 kt steps) against Padfield's figures, Helisim's
  attitudes and the CR-3144 hover trim (the figure of ``heligym trim --plot``).
* ``bo105_hover_eigenvalues.png``: hover eigenvalues of the linearized model against
  Padfield's published ones, full view and a zoom on the slow modes.

Usage: ``python scripts/validation_plots.py [--out-dir DIR]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import heligym
from heligym.analysis.plots import plot_trim_sweep
from heligym.analysis.reference_data import BO105_HOVER_EIGENVALUES
from heligym.analysis.trim import trim_sweep

ROOT = Path(__file__).resolve().parents[1]


def plot_hover_eigenvalues(path: Path) -> Path:
    """Complex-plane plot of the Bo105 hover eigenvalues, model vs Padfield (two panels)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    ac = heligym.load_aircraft("bo105")
    lm = heligym.linearize(ac, heligym.trim(ac, speed_kt=0.0))
    model = lm.eigenvalues
    pub = np.array([complex(re, im) for re, im in BO105_HOVER_EIGENVALUES["eigenvalues_re_im"]])
    fig = Figure(figsize=(11.0, 4.8), layout="constrained")
    FigureCanvasAgg(fig)
    ax_full, ax_zoom = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, 1.3]})
    for ax in (ax_full, ax_zoom):
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.axvline(0.0, color="0.6", lw=0.8)
        ax.plot(pub.real, pub.imag, ls="none", marker="o", ms=9, mfc="none", mew=1.5, color="k",
                label="Padfield (2007) App. 4B, published")
        ax.plot(model.real, model.imag, ls="none", marker="x", ms=8, mew=2, color="C3",
                label="heligym linearization")
        ax.set_xlabel("real part [1/s]")
        ax.set_ylabel("imaginary part [rad/s]")
        ax.grid(True, alpha=0.3)
    ax_full.set_title("all modes")
    ax_full.legend(fontsize=8, loc="upper left")
    ax_zoom.set_xlim(-0.6, 0.45)
    ax_zoom.set_ylim(-0.85, 0.85)
    ax_zoom.set_title("zoom: slow modes (Padfield's labels)")
    for text, xy, off in (
        ("unstable phugoid", (0.2361, 0.5248), (-0.12, 0.2)),
        ("lateral oscillation", (-0.2098, 0.5993), (-0.35, 0.12)),
        ("heave/yaw", (-0.3246, 0.0053), (-0.25, 0.2)),
        ("heading (zero root)", (0.0, 0.0), (0.05, -0.2)),
    ):
        ax_zoom.annotate(text, xy, (xy[0] + off[0], xy[1] + off[1]), fontsize=8,
                         arrowprops=dict(arrowstyle="-", color="0.4", lw=0.8))
    fig.suptitle("Bo105 hover eigenvalues (sea level, 8 states u w q theta v p phi r, quasi-steady rotor)")
    fig.savefig(path, dpi=110)
    return path


def main() -> None:
    """Write both figures into ``--out-dir`` (default ``docs/img``) and print their paths."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", type=Path, default=ROOT / "docs" / "img")
    out = ap.parse_args().out_dir
    out.mkdir(parents=True, exist_ok=True)
    sweep = trim_sweep("bo105", np.arange(0.0, 141.0, 10.0))
    print(plot_trim_sweep(sweep, out / "bo105_trim.png"))
    print(plot_hover_eigenvalues(out / "bo105_hover_eigenvalues.png"))


if __name__ == "__main__":
    main()
