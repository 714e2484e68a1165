"""Parameter sweeps on Dask distributed: sweep files, worker tasks, the client that stores."""

from .runner import SweepReport, run_sweep, sweep_runs
from .sweep import Sweep, load_sweep

__all__ = ["Sweep", "SweepReport", "load_sweep", "run_sweep", "sweep_runs"]
