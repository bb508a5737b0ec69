"""Unit conversions at the edges (knots, feet); everything inside heligym is SI and radians."""

KT_TO_MPS = 1852.0 / 3600.0  # one knot in m/s (international nautical mile)
FT_TO_M = 0.3048             # one international foot in m
