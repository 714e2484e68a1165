"""Forward simulation: hybrid models switched by events, results, batches.

:func:`~workbench.sim.simulate.simulate` integrates one run with ``solve_ivp`` and regime
events; :func:`~workbench.sim.lanes.run_lanes` integrates many runs at once (vectorised, with
pluggable steppers), e.g. :func:`~workbench.sim.batch.run_batch` under a feedback law.
"""

from .hybrid import Guard, HybridModel, Regime
from .options import SimulationOptions
from .result import SimulationEvent, SimulationResult
from .simulate import simulate

__all__ = [
    "Guard",
    "HybridModel",
    "Regime",
    "SimulationEvent",
    "SimulationOptions",
    "SimulationResult",
    "simulate",
]
