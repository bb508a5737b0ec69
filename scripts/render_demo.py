"""Render one frame of a Bo105 hover (trimmed, 10 m above the ground) to ``docs/img/render_frame.png``.

Usage: ``python scripts/render_demo.py [--out PATH] [--roll DEG] [--pitch DEG] [--beta1c DEG] [--beta1s DEG]``
(the attitude and flapping options override the trim, to check the picture's sign conventions).
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

import numpy as np

import heligym
from heligym.envs.render import Frame, Renderer

ROOT = Path(__file__).resolve().parents[1]


def hover_frame(roll_deg: float | None = None, pitch_deg: float | None = None, beta1c_deg: float | None = None,
                beta1s_deg: float | None = None, height_m: float = 10.0) -> Frame:
    ac = heligym.load_aircraft("bo105")
    tr = heligym.trim(ac, speed_kt=0.0)
    mr, trr = ac.data["main_rotor"], ac.data["tail_rotor"]
    phi = tr.roll if roll_deg is None else math.radians(roll_deg)
    theta = tr.pitch if pitch_deg is None else math.radians(pitch_deg)
    psi = math.radians(30.0)
    b1c = tr.outputs["beta1c"] if beta1c_deg is None else math.radians(beta1c_deg)
    b1s = tr.outputs["beta1s"] if beta1s_deg is None else math.radians(beta1s_deg)
    lo, hi = ac.control_ranges[:, 0], ac.control_ranges[:, 1]
    sticks = np.clip(2.0 * (tr.control_vector - lo) / (hi - lo) - 1.0, -1.0, 1.0)
    pos = np.array([0.0, 0.0, -height_m])
    # a short curving approach trail ending at the aircraft
    s = np.linspace(1.0, 0.0, 40)
    trail = np.column_stack([-60.0 * s, 25.0 * np.sin(1.5 * s), -height_m - 12.0 * s])
    return Frame(
        position_ned=pos, euler=np.array([phi, theta, psi]), beta1c=b1c, beta1s=b1s,
        shaft_tilt=mr["shaft_tilt_rad"], hub_position_body=np.array(mr["hub_position_m"]),
        rotor_radius=mr["radius_m"], tail_position_body=np.array(trr["hub_position_m"]),
        tail_radius=trr["radius_m"], target_ned=np.array([25.0, 20.0, -10.0]), trail_ned=trail,
        airspeed_kt=0.0, altitude_m=height_m, heading_deg=math.degrees(psi), controls=sticks, time_s=12.34,
        text="bo105 hover demo   reward +0.87",
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "img" / "render_frame.png")
    ap.add_argument("--roll", type=float, default=None, help="roll angle, deg (default: trim)")
    ap.add_argument("--pitch", type=float, default=None, help="pitch angle, deg (default: trim)")
    ap.add_argument("--beta1c", type=float, default=None, help="longitudinal flapping, deg (default: trim)")
    ap.add_argument("--beta1s", type=float, default=None, help="lateral flapping, deg (default: trim)")
    args = ap.parse_args()
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    frame = hover_frame(args.roll, args.pitch, args.beta1c, args.beta1s)
    r = Renderer(640, 480, mode="rgb_array")
    img = r.draw(frame)
    r.close()
    import pygame

    args.out.parent.mkdir(parents=True, exist_ok=True)
    pygame.image.save(pygame.surfarray.make_surface(np.ascontiguousarray(img.transpose(1, 0, 2))), str(args.out))
    print(f"wrote {args.out} ({img.shape[1]}x{img.shape[0]})")


if __name__ == "__main__":
    main()
