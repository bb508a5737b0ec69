"""Published Bo105 reference numbers the validation plots overlay (plain data, no I/O).

Copied verbatim from the project's reference collection (``bo105.json``, entries
``trim_digitized_vs_speed``, ``trim_attitudes_helisim_0_140kt``, ``trim_hover_CR3144`` and
``hover_linear_model.eigenvalues_published``), each with its ``source`` and ``confidence``. Units
are in the key names (``_deg``, ``_kt``, ``_kW``); eigenvalues are ``[real, imag]`` in 1/s and
rad/s. Kept in the package so that ``heligym trim --plot`` works from an installed copy, which
has no ``tests/`` folder.
"""

from __future__ import annotations

# Trim vs airspeed: Padfield's figures (digitized), Helisim's attitudes (derived from its A
# matrices) and the NASA CR-3144 hover trim. Digitized curves are {"V_kt": [...], "val": [...]}.
BO105_TRIM_REFERENCE: dict = {
    "trim_digitized_vs_speed": {
        "source": (
            "Padfield, Helicopter Flight Dynamics, 1st ed. (1996) Fig 4.6(a) (pitch attitude), "
            "Fig 4.10(a-d) (theta1s, theta1c, theta0, theta0T), Fig 4.11 (power); digitized by "
            "HEROES authors (files heroes/heroesData/validationData/Bo105/*FlightTest.m). HEROES "
            "labels them flight test; whether flight or Helisim curve was digitized is not "
            "verified"
        ),
        "confidence": "seen-code (digitized, ~±0.2 deg / ±10 kW)",
        "Theta_deg": {
            "V_kt": [
                0.1,
                4.94,
                8.0,
                15.72,
                17.06,
                26.65,
                38.59,
                48.11,
                59.39,
                67.09,
                77.9,
                95.78,
            ],
            "val": [
                2.71,
                2.86,
                2.43,
                2.58,
                3.15,
                3.23,
                -0.21,
                0.12,
                -0.66,
                -1.88,
                -2.27,
                -4.34,
            ],
        },
        "theta0_deg": {
            "V_kt": [0.1, 7.78, 12.64, 19.94, 25.78, 34.04, 50.09, 60.3, 70.52, 80.73, 100.18],
            "val": [14.26, 13.83, 13.49, 13.06, 12.6, 12.29, 12.09, 12.14, 12.57, 13.06, 14.51],
        },
        "theta1c_deg": {
            "V_kt": [
                2.66,
                4.15,
                11.43,
                14.02,
                20.84,
                25.22,
                31.94,
                40.53,
                51.07,
                60.62,
                70.7,
                79.33,
                99.53,
            ],
            "val": [
                1.1,
                1.31,
                1.54,
                2.34,
                2.68,
                2.85,
                2.74,
                2.35,
                2.07,
                1.71,
                1.49,
                1.29,
                1.15,
            ],
        },
        "theta1s_deg": {
            "V_kt": [
                1.44,
                8.63,
                14.37,
                16.91,
                24.21,
                35.81,
                44.99,
                55.63,
                64.88,
                77.47,
                84.66,
                104.85,
            ],
            "val": [2.0, 1.57, 1.16, 0.02, -0.07, -0.5, -0.82, -1.2, -1.32, -1.7, -2.13, -3.17],
        },
        "theta0T_deg": {
            "V_kt": [2.4, 3.78, 12.37, 15.23, 22.53, 31.02, 39.58, 70.52, 82.62, 101.01],
            "val": [10.57, 10.0, 9.17, 8.88, 5.21, 3.54, 2.6, 3.42, 3.91, 4.59],
        },
        "power_kW": {
            "V_kt": [
                4.02,
                6.34,
                8.19,
                11.68,
                20.42,
                21.69,
                26.5,
                33.05,
                45.87,
                58.92,
                68.74,
                77.86,
                99.22,
            ],
            "val": [
                393.0,
                379.6,
                345.2,
                333.3,
                308.0,
                282.7,
                270.7,
                246.8,
                217.3,
                229.8,
                236.1,
                264.8,
                351.7,
            ],
        },
    },
    "trim_attitudes_helisim_0_140kt": {
        "source": (
            "derived here from the kinematic rows and gravity columns of Padfield's Bo105 A "
            "matrices (two independent entries agree to 0.01 deg)"
        ),
        "confidence": "derived",
        "V_kt": [0, 20, 40, 60, 80, 100, 120, 140],
        "Theta_deg": [2.25, 1.97, 1.28, 0.21, -1.17, -2.77, -4.54, -6.63],
        "Phi_deg": [-2.6, -2.2, -1.67, -1.5, -1.58, -1.87, -2.36, -3.14],
    },
    "trim_hover_CR3144": {
        "source": (
            "NASA CR-3144 Table III-3 CASE 29 (0 kt, SL, 2096 kg, mid cg) via "
            "SethKitchen/Helicopter BO105_HEFFLEY_CR3144.md"
        ),
        "confidence": (
            "seen-code+xcheck (agrees with Padfield fig digitization: theta0 14.26 vs 14.32 deg, "
            "theta0T 10.57 vs 10.17, Theta 2.71 vs 2.64)"
        ),
        "theta_MR_deg": 14.32,
        "theta_TR_deg": 10.17,
        "Theta_deg": 2.64,
        "Phi_deg": -2.97,
    },
}

# Padfield's published Bo105 hover eigenvalues (first row: the zero heading root, which the
# 8-state model [u w q theta v p phi r] does not have).
BO105_HOVER_EIGENVALUES: dict = {
    "source": (
        "Padfield, G.D., Helicopter Flight Dynamics, 2nd ed., Blackwell/AIAA 2007, Bo105 "
        "eigenvalue table (Appendix 4B); transcribed in HEROES MATLAB toolbox (UPM), as vendored "
        "in GitHub repo Musero45/TFG, commit 10dddfea8777252e00fd551db9567ab7edfe7b5c, "
        "heroes/heroesData/validationData/Padfield95/getPadfieldEigenvaluesMap.m (variable MB; "
        "first row is the zero heading root)"
    ),
    "speed_kt": 0,
    "eigenvalues_re_im": [
        [0.0, 0.0],
        [-14.2112, 0.0],
        [-3.8365, 0.0],
        [0.2361, 0.5248],
        [0.2361, -0.5248],
        [-0.2098, 0.5993],
        [-0.2098, -0.5993],
        [-0.3246, 0.0053],
        [-0.3246, -0.0053],
    ],
    "mode_labels_hover": (
        "roll subsidence -14.2; pitch subsidence -3.84; unstable phugoid +0.24+-0.52i; lateral "
        "oscillation -0.21+-0.60i; coupled heave/yaw -0.325 (+ zero heading root)"
    ),
}
