"""The flight model's public module: the state derivative and state check
(``heligym.physics.state_derivative``) and the RK4 kernels that integrate it
(``heligym.physics.integrator``), under one name (``heligym.dynamics``, the README's path).

Both are imported here and neither imports this module, so the model and its integrator have
one direction between them (tests/test_import_cycles.py).
"""

from __future__ import annotations

from .integrator import N_WORK, WORK_WIDTH, simulate, step, step_batch, step_into
from .state_derivative import MAX_RATE_RADPS, MAX_SPEED_MPS, check_state, derivative

__all__ = ["MAX_RATE_RADPS", "MAX_SPEED_MPS", "N_WORK", "WORK_WIDTH", "check_state", "derivative", "simulate",
           "step", "step_batch", "step_into"]
