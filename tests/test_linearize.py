"""Linear models: the component breakdown and the mode names.

The breakdown must add up to the whole Jacobian (a sum rule), and its rigid-body part must be
the closed-form kinematic and gravity terms of Padfield (2007) eq. 4.41-4.44. Mode names are
checked against what Padfield names for the Bo105 (hover phugoid unstable, roll subsidence the
fastest root) on the Bo105 at every speed, the UH-60A and a mirrored aircraft.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from heligym.analysis.linearize import COMPONENTS, LinearModel, linearize
from heligym.analysis.trim import trim
from heligym.physics import parameters as ip

from .conftest import load_reference
from .test_mirror import mirrored

REF = load_reference("bo105_reference.json")


@pytest.fixture(scope="module", params=[0.0, 100.0])
def lin_bd(request):
    t = trim("bo105", speed_kt=request.param)
    return linearize("bo105", t, breakdown=True)


def test_breakdown_sums_to_the_jacobian(lin_bd):
    assert set(lin_bd.breakdown) == set(COMPONENTS)
    a = sum(p[0] for p in lin_bd.breakdown.values())
    b = sum(p[1] for p in lin_bd.breakdown.values())
    np.testing.assert_allclose(a, lin_bd.A, rtol=0, atol=1e-7 * np.abs(lin_bd.A).max())
    np.testing.assert_allclose(b, lin_bd.B, rtol=0, atol=1e-7 * np.abs(lin_bd.B).max())
    # controls act on the rotors and, through the downwash, on the surfaces in the wake; the
    # rigid body itself has no control terms
    assert np.abs(lin_bd.breakdown["inertia_gravity"][1]).max() == 0.0


def test_rigid_body_part_is_the_closed_form(lin_bd):
    """Padfield (2007) eq. 4.41-4.44 about a trim with rates zero: X_theta = -g cos(Theta),
    Z_theta = -g sin(Theta) cos(Phi), Y_phi = g cos(Phi) cos(Theta), X_q = -W_e, Z_q = U_e,
    theta_dot/q = cos(Phi), phi_dot/p = 1."""
    a = lin_bd.breakdown["inertia_gravity"][0]
    t = lin_bd.trim
    g = t.params[ip.GRAVITY]
    th, ph = t.pitch, t.roll
    ue, we = t.state[0], t.state[2]
    # Padfield order [u w q theta v p phi r]
    assert a[0, 3] == pytest.approx(-g * math.cos(th), abs=1e-6)
    assert a[1, 3] == pytest.approx(-g * math.sin(th) * math.cos(ph), abs=1e-6)
    assert a[4, 6] == pytest.approx(g * math.cos(ph) * math.cos(th), abs=1e-6)
    assert a[0, 2] == pytest.approx(-we, abs=1e-6)
    assert a[1, 2] == pytest.approx(ue, abs=1e-6)
    assert a[4, 7] == pytest.approx(-ue, abs=1e-6)
    assert a[3, 2] == pytest.approx(math.cos(ph), abs=1e-9)
    assert a[6, 5] == pytest.approx(1.0, abs=1e-9)
    assert a[4, 5] == pytest.approx(we, abs=1e-6)


def _names(lin):
    return [m["name"] for m in lin.modes()]


UNIQUE = ("roll subsidence", "pitch subsidence", "heave subsidence", "yaw subsidence", "phugoid", "dutch roll")


@pytest.mark.parametrize("speed_kt", [0, 20, 40, 60, 80, 100, 120, 140])
def test_bo105_mode_names(speed_kt):
    lin = linearize("bo105", trim("bo105", speed_kt=speed_kt))
    modes = lin.modes()
    names = _names(lin)
    for n in UNIQUE:
        assert names.count(n) <= 1, names
    fastest = min(modes, key=lambda m: m["eigenvalue"].real)
    assert fastest["name"] == "roll subsidence"
    if speed_kt == 0:
        # Padfield's Bo105 hover: the phugoid is the unstable oscillation, and heave and yaw
        # are a coupled pair (-0.325 +- 0.005j); the same classifier names Padfield's modes
        assert lin.mode("phugoid")["stable"] is False
        ref = REF["linear_models_0_140kt"]
        padfield = LinearModel(A=np.array(ref["A"][0]), B=np.array(ref["B"][0]), trim=lin.trim)
        assert sorted(names) == sorted(_names(padfield))
    if speed_kt >= 40:
        assert "dutch roll" in names
    # the hingeless Bo105's roll and pitch subsidences stay apart at every speed, in Padfield's
    # matrices as in the model: no coupled pitch-roll pair on either
    i = REF["linear_models_0_140kt"]["speeds_kt"].index(speed_kt)
    ref_lin = LinearModel(A=np.array(REF["linear_models_0_140kt"]["A"][i]), B=np.zeros((8, 4)), trim=lin.trim)
    assert "pitch-roll oscillation" not in names and "pitch-roll oscillation" not in _names(ref_lin)


def _soft_articulated_rotor(tmp_path):
    """A Puma-sized aircraft with a soft articulated rotor (e/R 0.038, clockwise), written from
    the Bo105 file: the numbers recall Padfield's Puma (2007, Table 4B.1) and are not validated
    data; they give a roll subsidence close to the pitch subsidence, as such rotors have."""
    from importlib import resources

    import tomllib

    from heligym.physics.aircraft import load_aircraft

    d = tomllib.loads(resources.files("heligym.physics.aircraft").joinpath("bo105.toml").read_text())
    d["meta"]["name"] = "soft_articulated"
    mr = d["main_rotor"]
    mr.pop("hub_stiffness_Nm_per_rad")
    mr.update(radius_m=7.5, omega_rad_s=27.0, chord_m=0.5373, lift_slope_per_rad=5.73, delta0=0.008, delta2=9.5,
              flap_inertia_kg_m2=1280.0, hinge_offset_ratio=0.038, shaft_tilt_rad=0.0873,
              hub_position_m=[0.0375, 0.0, -2.157], rotation="clockwise")
    d["tail_rotor"].update(radius_m=1.56, omega_rad_s=133.1, blades=5, chord_m=0.1802, lift_slope_per_rad=5.73,
                           hub_position_m=[-9.0, 0.0, -1.587])
    d["fuselage"].update(model="flat_plate", drag_area_m2=[2.0, 10.0, 20.0], volume_m3=20.0, fineness_ratio=3.5)
    d["tailplane"].update(area_m2=1.34, lift_slope_per_rad=3.5, incidence_rad=-0.0262, position_m=[-9.0, 0.0])
    d["fin"].update(area_m2=1.395, lift_slope_per_rad=3.5, incidence_rad=0.0, position_m=[-8.7, -1.0])
    d["mass"].update(mass_kg=5805.0, Ixx_kg_m2=9638.0, Iyy_kg_m2=33240.0, Izz_kg_m2=25889.0, Ixz_kg_m2=2226.0)
    d["powerplant"]["max_power_W"] = 2.4e6
    lines = []
    for section, values in d.items():
        lines.append(f"[{section}]")
        lines += [f"{k} = {v!r}".replace("'", '"') for k, v in values.items()]
    path = tmp_path / "soft_articulated.toml"
    path.write_text("\n".join(lines) + "\n")
    return load_aircraft(path)


@pytest.mark.parametrize("speed_kt", [40, 60])
def test_merged_roll_and_pitch_subsidences_are_the_pitch_roll_oscillation(tmp_path, speed_kt):
    # a soft rotor's roll and pitch subsidences merge into a well-damped pair through the
    # longitudinal-lateral cross-coupling: with the cross-coupling blocks of A removed, the two
    # are real roots again. The classifier names the pair for what it is, never a lateral
    # oscillation or a second dutch roll (issue: it had called it "lateral oscillation")
    ac = _soft_articulated_rotor(tmp_path)
    lin = linearize(ac, trim(ac, speed_kt=speed_kt))
    names = _names(lin)
    pair = lin.mode("pitch-roll oscillation")
    assert abs(pair["eigenvalue"].imag) > 0.05 and pair["damping_ratio"] > 0.5, names
    assert "roll subsidence" not in names and "lateral oscillation" not in names and names.count("dutch roll") == 1
    lon, lat = [0, 1, 2, 3], [4, 5, 6, 7]
    a = lin.A.copy()
    a[np.ix_(lon, lat)] = 0.0
    a[np.ix_(lat, lon)] = 0.0
    apart = LinearModel(A=a, B=lin.B, trim=lin.trim)
    assert "pitch-roll oscillation" not in _names(apart)
    roll, pitch = apart.mode("roll subsidence")["eigenvalue"], apart.mode("pitch subsidence")["eigenvalue"]
    # the pair lies between the two roots it grew from (their mean is the trace's share)
    assert pitch.real > pair["eigenvalue"].real > roll.real



@pytest.mark.parametrize("speed_kt", [0, 80])
def test_uh60a_and_mirrored_mode_names(speed_kt):
    lin = linearize("uh60a", trim("uh60a", speed_kt=speed_kt))
    names = _names(lin)
    for n in UNIQUE:
        assert names.count(n) <= 1, names
    assert min(lin.modes(), key=lambda m: m["eigenvalue"].real)["name"] == "roll subsidence"
    assert ("phugoid" if speed_kt == 0 else "dutch roll") in names
    mac = mirrored("bo105")
    lin_b = linearize("bo105", trim("bo105", speed_kt=speed_kt))
    lin_m = linearize(mac, trim(mac, speed_kt=speed_kt))
    assert _names(lin_m) == _names(lin_b)
