"""The helicopter model: atmosphere, main and tail rotor, airframe, 6-DOF dynamics, the RK4
integrator, aircraft files and the packed parameter layout the compiled kernels read.

The bottom layer: imports numpy, numba and scipy only, never gymnasium, matplotlib or pygame.
"""
