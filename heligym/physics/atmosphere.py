"""International Standard Atmosphere (ISO 2533:1975 / ICAO Doc 7488), 0 to 32 km geopotential.

Temperature is piecewise linear in geopotential altitude; pressure follows the hydrostatic
equation with the ideal-gas law; density rho = p / (R T); speed of sound a = sqrt(gamma R T).
"""

from __future__ import annotations

import math

from numba import njit

T0 = 288.15  # sea-level temperature, K (ISO 2533)
P0 = 101325.0  # sea-level pressure, Pa
RHO0 = 1.225  # sea-level density, kg/m^3
G0 = 9.80665  # standard gravity, m/s^2
R_AIR = 287.05287  # specific gas constant of dry air, J/(kg K)
GAMMA_AIR = 1.4
MAX_ALTITUDE_M = 32000.0
MIN_ALTITUDE_M = -2000.0

# Layer bases (m), base temperature (K), lapse rate (K/m), base pressure (Pa); ISO 2533 Table 4.
_H1, _L0 = 11000.0, -0.0065
_T1 = T0 + _L0 * _H1  # 216.65 K
_P1 = P0 * (_T1 / T0) ** (-G0 / (_L0 * R_AIR))
_H2 = 20000.0
_P2 = _P1 * math.exp(-G0 * (_H2 - _H1) / (R_AIR * _T1))
_L2 = 0.001


@njit(cache=True, error_model="numpy")
def isa(altitude_m: float) -> tuple[float, float, float, float]:
    """Temperature (K), pressure (Pa), density (kg/m^3), speed of sound (m/s) at an altitude.

    Altitudes outside [-2 km, 32 km] are clamped to the range (the kernel never fails on a
    state); ``check_altitude`` gives the error for user requests.
    """
    h = min(max(altitude_m, MIN_ALTITUDE_M), MAX_ALTITUDE_M)
    if h <= _H1:
        t = T0 + _L0 * h
        p = P0 * (t / T0) ** (-G0 / (_L0 * R_AIR))
    elif h <= _H2:
        t = _T1
        p = _P1 * math.exp(-G0 * (h - _H1) / (R_AIR * _T1))
    else:
        t = _T1 + _L2 * (h - _H2)
        p = _P2 * (t / _T1) ** (-G0 / (_L2 * R_AIR))
    rho = p / (R_AIR * t)
    a = math.sqrt(GAMMA_AIR * R_AIR * t)
    return t, p, rho, a


def check_altitude(altitude_m: float, field: str = "altitude_m") -> float:
    """Return the altitude as float, or raise ValueError naming the field if out of the model."""
    h = float(altitude_m)
    if not math.isfinite(h) or h < MIN_ALTITUDE_M or h > MAX_ALTITUDE_M:
        raise ValueError(
            f"{field}={altitude_m!r} is outside the ISA model range "
            f"[{MIN_ALTITUDE_M:g}, {MAX_ALTITUDE_M:g}] m"
        )
    return h


def density(altitude_m: float) -> float:
    """ISA density (kg/m^3) at ``altitude_m``."""
    return isa(check_altitude(altitude_m))[2]
