"""heligym: helicopter flight dynamics (Bo105, UH-60A) with trim and linearization.

Not the older, unrelated ``heli-gym`` project, which also imports as ``heligym``.
"""

from __future__ import annotations

from .aircraft import Aircraft, AircraftError, load_aircraft, pack_params
from .linearize import LinearModel, linearize, linearize_full
from .trim import TrimError, TrimResult, trim, trim_sweep

__version__ = "0.1.0"


def _register() -> None:
    import gymnasium

    for name, cls in (("Hover-v0", "HoverEnv"), ("ForwardFlight-v0", "ForwardFlightEnv"),
                      ("GustRejection-v0", "GustRejectionEnv")):
        env_id = f"heligym/{name}"
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point=f"heligym.envs:{cls}",
                vector_entry_point=f"heligym.vector:{cls.replace('Env', 'VectorEnv')}",
                disable_env_checker=False,
            )


_register()

__all__ = [
    "Aircraft",
    "AircraftError",
    "LinearModel",
    "TrimError",
    "TrimResult",
    "load_aircraft",
    "linearize",
    "linearize_full",
    "pack_params",
    "trim",
    "trim_sweep",
]
