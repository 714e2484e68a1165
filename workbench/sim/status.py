"""Run statuses of the simulators, least to most severe; a run keeps its most severe one.

"recoiled": the web wound back onto the hub (a switch from a straight regime into a coiled
one, or a guard with that status); "hub_reversed": the hub rate crossed zero; "diverged": a
blow-up or a tripped cap.  Shared by :mod:`workbench.sim.simulate` and
:mod:`workbench.sim.lanes`.
"""

from __future__ import annotations

#: The values of ``workbench.results.SimulationStatus``, in rank order.
STATUSES = ("ok", "recoiled", "hub_reversed", "diverged")
STATUS_RANK = {status: rank for rank, status in enumerate(STATUSES)}
