"""ISA against published table values (ICAO Doc 7488 / U.S. Standard Atmosphere 1976, which
coincide below 32 km): geopotential altitude m -> T (K), p (Pa), rho (kg/m^3), a (m/s)."""

import pytest

from heligym.physics.atmosphere import check_altitude, density, isa

TABLE = [
    (0.0, 288.15, 101325.0, 1.2250, 340.294),
    (1000.0, 281.65, 89874.6, 1.11164, 336.434),
    (3000.0, 268.65, 70108.5, 0.909122, 328.584),
    (5000.0, 255.65, 54019.9, 0.736116, 320.529),
    (11000.0, 216.65, 22632.1, 0.363918, 295.070),
    (15000.0, 216.65, 12044.6, 0.193674, 295.070),
    (20000.0, 216.65, 5474.89, 0.0880349, 295.070),
    (32000.0, 228.65, 868.019, 0.0132250, 303.131),
]


@pytest.mark.parametrize("h, t, p, rho, a", TABLE)
def test_isa_table(h, t, p, rho, a):
    tm, pm, rhom, am = isa(h)
    assert tm == pytest.approx(t, abs=0.01)
    assert pm == pytest.approx(p, rel=2e-5)
    assert rhom == pytest.approx(rho, rel=2e-5)
    assert am == pytest.approx(a, rel=2e-5)


def test_altitude_outside_model_is_an_error_naming_field():
    with pytest.raises(ValueError, match="altitude_m=40000"):
        check_altitude(40000.0)
    with pytest.raises(ValueError, match="altitude_m=nan"):
        density(float("nan"))
