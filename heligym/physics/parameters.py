"""Layout of the packed parameter vector that the compiled kernels read.

One flat float64 array per aircraft (row of a batch). Built by
``heligym.aircraft.pack_params``; the kernels index it with these constants, which numba
folds in at compile time. SI units and radians throughout.
"""

# fmt: off
MR_R = 0  # main rotor radius, m
MR_OMEGA = 1  # main rotor speed, rad/s
MR_NB = 2  # number of blades
MR_SIGMA = 3  # solidity
MR_CHORD = 4  # blade chord, m
MR_A0 = 5  # blade lift slope, 1/rad
MR_DELTA0 = 6  # profile drag delta0
MR_DELTA2 = 7  # profile drag delta2 (delta = delta0 + delta2 CT^2)
MR_TWIST = 8  # linear twist root to tip, rad
MR_IBETA = 9  # blade flap inertia about the (equivalent) hinge, kg m^2
MR_KBETA = 10  # flap hub spring (or equivalent spring of a hinge offset), N m/rad
MR_SHAFT_TILT = 11  # forward shaft tilt, rad
MR_X = 12  # hub position from c.g., body x, m
MR_Y = 13  # hub position from c.g., body y, m
MR_Z = 14  # hub position from c.g., body z (negative above), m
MR_KTIP = 15  # induced power factor on the momentum inflow (1 = ideal)
TR_R = 16  # tail rotor radius, m
TR_OMEGA = 17  # tail rotor speed, rad/s
TR_SIGMA = 18  # tail rotor solidity
TR_A0 = 19  # tail rotor lift slope, 1/rad
TR_DELTA0 = 20  # tail rotor delta0
TR_DELTA2 = 21  # tail rotor delta2
TR_TWIST = 22  # tail rotor twist, rad
TR_LOCK = 23  # tail rotor Lock number at sea level (for delta-3)
TR_TAN_DELTA3 = 24  # tan(delta3) pitch-flap coupling
TR_CANT = 25  # tail rotor cant angle (thrust tilted up), rad
TR_BLOCKAGE = 26  # fin blockage: thrust multiplied by (1 - blockage)
TR_X = 27  # tail rotor hub x from c.g., m
TR_Y = 28  # tail rotor hub y from c.g., m
TR_Z = 29  # tail rotor hub z from c.g., m
FUS_HAS_TABLE = 30  # 1: Padfield polynomial fuselage; 0: flat-plate areas
FUS_VREF = 31  # reference speed of the polynomials, m/s
FUS_X0 = 32  # X_f polynomial c0..c3 (4 slots)
FUS_Z0 = 36  # Z_f polynomial (4 slots)
FUS_M0 = 40  # M_f polynomial (4 slots)
FUS_Y0 = 44  # Y_f polynomial in beta (4 slots)
FUS_N0 = 48  # N_f polynomial in beta (4 slots)
FUS_FX = 52  # flat-plate drag area along x, m^2
FUS_FY = 53  # flat-plate drag area along y, m^2
FUS_FZ = 54  # flat-plate drag area along z, m^2
FUS_ALPHA_MAX = 55  # polynomial validity limit on incidence and sideslip, rad
HT_S = 56  # tailplane area, m^2
HT_A = 57  # tailplane lift slope, 1/rad
HT_INC = 58  # tailplane incidence, rad
HT_X = 59  # tailplane x from c.g., m
HT_Z = 60  # tailplane z from c.g., m
HT_ALPHA_STALL = 61  # tailplane stall angle, rad
HT_KDW = 62  # main-rotor downwash factor at the tailplane (times lambda0 Omega R)
VF_S = 63  # fin area, m^2
VF_A = 64  # fin lift slope, 1/rad
VF_INC = 65  # fin incidence (positive: side force to starboard), rad
VF_X = 66  # fin x from c.g., m
VF_Z = 67  # fin z from c.g., m
VF_ALPHA_STALL = 68  # fin stall angle, rad
MASS = 69  # mass, kg
IXX = 70  # roll inertia, kg m^2
IYY = 71  # pitch inertia, kg m^2
IZZ = 72  # yaw inertia, kg m^2
IXZ = 73  # product of inertia, kg m^2
TRANS_LOSS = 74  # transmission loss as a fraction of shaft power
GRAVITY = 75  # gravitational acceleration, m/s^2
GROUND_ALT = 76  # ground elevation above sea level, m (sim setting)
GROUND_EFFECT = 77  # 1: Cheeseman-Bennett ground effect on; 0: off (sim setting)
MR_COS_TILT = 78  # cos(shaft tilt), precomputed
MR_SIN_TILT = 79  # sin(shaft tilt), precomputed
TR_COS_CANT = 80  # cos(tail rotor cant), precomputed
TR_SIN_CANT = 81  # sin(tail rotor cant), precomputed
HT_SIN_INC = 82  # sin(tailplane incidence), precomputed
HT_COS_INC = 83  # cos(tailplane incidence), precomputed
VF_SIN_INC = 84  # sin(fin incidence), precomputed
VF_COS_INC = 85  # cos(fin incidence), precomputed
N_PARAMS = 86
# fmt: on

PARAM_NAMES: tuple[str, ...] = (
    "MR_R",
    "MR_OMEGA",
    "MR_NB",
    "MR_SIGMA",
    "MR_CHORD",
    "MR_A0",
    "MR_DELTA0",
    "MR_DELTA2",
    "MR_TWIST",
    "MR_IBETA",
    "MR_KBETA",
    "MR_SHAFT_TILT",
    "MR_X",
    "MR_Y",
    "MR_Z",
    "MR_KTIP",
    "TR_R",
    "TR_OMEGA",
    "TR_SIGMA",
    "TR_A0",
    "TR_DELTA0",
    "TR_DELTA2",
    "TR_TWIST",
    "TR_LOCK",
    "TR_TAN_DELTA3",
    "TR_CANT",
    "TR_BLOCKAGE",
    "TR_X",
    "TR_Y",
    "TR_Z",
    "FUS_HAS_TABLE",
    "FUS_VREF",
    "FUS_X0",
    "FUS_Z0",
    "FUS_M0",
    "FUS_Y0",
    "FUS_N0",
    "FUS_FX",
    "FUS_FY",
    "FUS_FZ",
    "FUS_ALPHA_MAX",
    "HT_S",
    "HT_A",
    "HT_INC",
    "HT_X",
    "HT_Z",
    "HT_ALPHA_STALL",
    "HT_KDW",
    "VF_S",
    "VF_A",
    "VF_INC",
    "VF_X",
    "VF_Z",
    "VF_ALPHA_STALL",
    "MASS",
    "IXX",
    "IYY",
    "IZZ",
    "IXZ",
    "TRANS_LOSS",
    "GRAVITY",
    "GROUND_ALT",
    "GROUND_EFFECT",
    "MR_COS_TILT",
    "MR_SIN_TILT",
    "TR_COS_CANT",
    "TR_SIN_CANT",
    "HT_SIN_INC",
    "HT_COS_INC",
    "VF_SIN_INC",
    "VF_COS_INC",
)
PARAM_SIZES: dict[str, int] = {'FUS_X0': 4, 'FUS_Z0': 4, 'FUS_M0': 4, 'FUS_Y0': 4, 'FUS_N0': 4}
