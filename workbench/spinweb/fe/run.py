"""Run an FE case end to end: build the folded web, compile the law, integrate, summarise."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from workbench.spinweb.fe.energy import energy_balance
from workbench.spinweb.fe.simulate import FEResult, simulate, time_step
from workbench.spinweb.fe.torque_codes import compile_law

if TYPE_CHECKING:  # FECase.run calls run_case
    from workbench.spinweb.fe.case import FECase


def summarise(result: FEResult) -> dict:
    """The figures ``workbench fe --json`` prints, the energy balance's among them
    (:mod:`.energy`: ``energy_error``, ``dissipated``, ``largest_debt``)."""
    h = result.history
    h0 = float(h.angular_momentum.iloc[0])
    balance = h.angular_momentum - h0 - h.torque_impulse
    balance_figures = energy_balance(h).figures()
    return {
        "status": result.status,
        "message": result.message,
        "steps": int(result.steps),
        "dt": float(result.dt),
        "wall_seconds": float(result.wall_seconds),
        "element_updates_per_second": float(result.element_updates_per_second),
        "omega_min": float(h.omega.min()),
        "omega_final": float(h.omega.iloc[-1]),
        "torque_peak": float(h.torque.abs().max()),
        "angular_momentum_error": float(np.abs(balance).max() / abs(h0)) if h0 else float("nan"),
        "max_tension": float(h.max_tension.max()),
        "tip_radius_final": float(h.tip_radius.iloc[-1]),
        **{k: balance_figures[k] for k in ("energy_error", "dissipated", "largest_debt")},
    }


def run_case(
    case: FECase,
    t_end: float | None = None,
    progress: bool = False,
    report: Callable[[int, int], None] | None = None,
) -> FEResult:
    """Simulate an FE case; the result's ``figures`` are :func:`summarise` (and law notes);
    ``progress`` and ``report`` as for :func:`~workbench.spinweb.fe.simulate.simulate`."""
    model = case.model()
    dt = time_step(model)
    law = compile_law(case.physics.law, dt)
    result = simulate(
        model,
        law,
        t_end if t_end is not None else case.fe.t_end,
        history_every=case.fe.history_every,
        max_snapshots=case.fe.snapshots,
        dt=dt,
        progress=progress,
        threads=case.fe.threads,
        report=report,
    )
    result.figures = summarise(result)
    if law.note:
        result.message += f" ({law.note})"
        result.figures["message"] = result.message
    if model.damping_beta > 0:
        result.figures["damping_beta"] = model.damping_beta
    return result
