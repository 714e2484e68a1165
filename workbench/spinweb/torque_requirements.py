"""Torque and power requirements of the MK-law for arm deployment (thesis Fig. 4.4, paper 2).

The arm deployment time (coil-off until straight arms) is set by the initial spin rate ω₀.
For each ω₀ the least M̂ of the MK-law (Eq. 4.1, with that ω₀) that brings the arms straight
without hub reversal is found by bisection; the run at that M̂ gives the deployment time, the
peak torque and the peak power Mω up to straight arms.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.results import TableResult, TableStatus, summary_of
from workbench.sim.options import SimulationOptions
from workbench.sim.progress import progress_bar
from workbench.sim.result import SimulationResult
from workbench.sim.simulate import simulate
from workbench.spinweb.laws import MKLaw

from .models import HUB_COILED, hub_coiled_initial_state
from .parameters import WebParameters


@dataclass
class RequirementCurve(TableResult):
    """Rows: omega_0, deployment_time, torque_max (least M̂), torque_peak, power_peak, status."""

    status: TableStatus
    message: str
    table: pd.DataFrame

    def summary(self) -> dict:
        return {**summary_of(self), "rows": self.table.to_dict(orient="records")}

    def figure(self):
        """Plotly figure: least M̂ and peak torque, and peak power, against deployment time."""
        from plotly.subplots import make_subplots

        ok = self.table[self.table["status"] == "ok"].sort_values("deployment_time")
        fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08)
        x = ok["deployment_time"]
        fig.add_scatter(x=x, y=ok["torque_max"], name="least M̂ (MK-law)", row=1, col=1)
        fig.add_scatter(x=x, y=ok["torque_peak"], name="peak torque", row=1, col=1)
        fig.add_scatter(x=x, y=ok["power_peak"], name="peak power Mω", row=2, col=1)
        fig.update_yaxes(title_text="torque [N m]", row=1, col=1)
        fig.update_yaxes(title_text="power [W]", row=2, col=1)
        fig.update_xaxes(title_text="arm deployment time [s]", row=2, col=1)
        fig.update_layout(title="MK-law torque and power requirements (cf. thesis Fig. 4.4)")
        return fig


def _deploy(params: WebParameters, torque_max: float, options: SimulationOptions):
    law = MKLaw(torque_max=torque_max, omega_0=params.omega_0)
    x0, regime = hub_coiled_initial_state(params)
    result = simulate(HUB_COILED, params.constants(), law, x0, regime, options)
    deployed = result.status == "ok" and result.straight_time is not None
    return deployed, result


def least_deploying_torque(
    params: WebParameters,
    t_end: float = 600.0,
    relative_tolerance: float = 1e-3,
    torque_ceiling: float = 1e7,
    rtol: float = 1e-9,
) -> tuple[float, SimulationResult | None]:
    """(least M̂, run at that M̂) that reaches straight arms with ω > 0 throughout.

    Returns (nan, None) when even ``torque_ceiling`` does not deploy within ``t_end``.
    """
    options = SimulationOptions(
        t_end=t_end,
        rtol=rtol,
        atol=rtol,
        stop_on_hub_reversal=True,
        stop_when_straight=True,
    )
    deployed, result = _deploy(params, 0.0, options)
    if deployed:
        return 0.0, result
    low, high = 0.0, params.hub_inertia_value * params.omega_0 / 10
    while True:
        deployed, result = _deploy(params, high, options)
        if deployed:
            break
        low, high = high, 2 * high
        if high > torque_ceiling:
            return float("nan"), None
    best = result
    while high - low > relative_tolerance * high:
        middle = 0.5 * (low + high)
        deployed, result = _deploy(params, middle, options)
        if deployed:
            high, best = middle, result
        else:
            low = middle
    return high, best


def _requirement_row(
    params: WebParameters, rate: float, t_end: float, relative_tolerance: float
) -> dict:
    case = params.model_copy(update={"omega_0": float(rate)})
    torque_max, run = least_deploying_torque(case, t_end, relative_tolerance)
    if run is None:
        return {"omega_0": rate, "status": "no_deployment"}
    return {
        "omega_0": rate,
        "deployment_time": run.straight_time,
        "torque_max": torque_max,
        "torque_peak": float(np.max(np.abs(run.torque))),
        "power_peak": float(np.max(np.abs(run.power))),
        "status": "ok",
    }


def requirement_curve(
    params: WebParameters,
    initial_rates: Sequence[float],
    t_end: float = 600.0,
    relative_tolerance: float = 1e-3,
    progress: bool = False,
) -> RequirementCurve:
    """The Fig. 4.4 table over initial spin rates ω₀ (each sets one arm deployment time).

    ``progress`` shows a bar over the spin rates on stderr.
    """
    if len(initial_rates) == 0 or min(initial_rates) <= 0:
        raise InputError("initial_rates", "give one or more positive ω₀ values [rad/s]")
    rows = []
    with progress_bar("requirement curve", len(initial_rates), progress) as bar:
        for index, rate in enumerate(initial_rates):
            rows.append(_requirement_row(params, rate, t_end, relative_tolerance))
            bar.update(index + 1)
    table = pd.DataFrame(
        rows,
        columns=[
            "omega_0",
            "deployment_time",
            "torque_max",
            "torque_peak",
            "power_peak",
            "status",
        ],
    )
    failed = int((table["status"] != "ok").sum())
    status = "ok" if failed == 0 else "incomplete"
    message = f"{len(table) - failed} of {len(table)} spin rates deploy below the torque ceiling"
    return RequirementCurve(status=status, message=message, table=table)
