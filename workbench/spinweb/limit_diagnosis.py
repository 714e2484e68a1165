"""Which of a web case's own limits makes it infeasible (issue 19).

The elastic solve of :mod:`.diagnosis` softens ω ≥ ω_min and the final conditions and keeps the
case's path constraints and torque-rate bound hard, so an infeasible power limit shows up there as
"omega >= omega_min misses by …".  :func:`limit_blame` solves the elastic problem again with those
limits taken out (the path constraints dropped, the rate bound raised to M_max per millisecond,
so that a cost naming ``torque_rate`` stays valid): if everything can then be met, the limits are
to blame; otherwise they are not the (only) cause.
"""

from __future__ import annotations

from .diagnosis import elastic_solve
from .ocp import OCPSection
from .parameters import WebParameters

#: The torque-rate bound of the relaxed problem, per unit of M_max [1/s]: M_max in a millisecond.
FREE_RATE = 1e3


def stated_limits(ocp: OCPSection) -> list[str]:
    """The case's own limits by name: each ``[[ocp.path]]`` entry and ``torque_rate_bound``."""
    names = [item.name or f"[ocp].path[{index}] {item.expr}" for index, item in enumerate(ocp.path)]
    if ocp.torque_rate_bound is not None:
        names.append(f"torque_rate_bound = {ocp.torque_rate_bound:g}")
    return names


def limit_blame(params: WebParameters, ocp: OCPSection) -> str | None:
    """One diagnosis line on the case's limits (None when it states none, or when its elastic
    solve with them needs no slack: then nothing stated is violated and nothing is to blame)."""
    limits = stated_limits(ocp)
    if not limits or not elastic_solve(params, ocp).violated:
        return None
    rate = None if ocp.torque_rate_bound is None else FREE_RATE * params.torque_bound
    relaxed = ocp.model_copy(update={"path": [], "torque_rate_bound": rate})
    report = elastic_solve(params, relaxed)
    listed = ", ".join(limits)
    if report.success and not report.violated:
        return f"without {listed} every stated constraint can be met: {listed} makes it infeasible"
    return f"without {listed} still: {report.message()}"
