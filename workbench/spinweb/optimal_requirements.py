"""Thesis Fig. 4.4 by optimal control: the least peak torque and peak power of a deployment
against its time t_f, next to the MK-law requirement curves.

The points are the runs of ``problems/sweeps/requirements.toml`` (``workbench batch``; read from
the store by ``benchmarks/fig_requirements.py``): each solves ``web-peak.toml``, a min-max
problem whose static parameters bound the torque and the power P = M ω at every node, with
``mayer`` picking which peak is minimised.  :func:`optimal_requirements` turns them into one row
per t_f; :func:`comparison_figure`
draws them with the MK-law curves of :func:`~.torque_requirements.requirement_curve` (whose
deployment time, coil-off until straight arms, is set by ω₀ instead).
"""

from __future__ import annotations

import pandas as pd

from .torque_requirements import RequirementCurve

#: The sweep axes: the objective (``ocp.mayer``) and the deployment time.
OBJECTIVE, FINAL_TIME = "ocp.mayer", "parameters.final_time"
#: The figure each objective minimises (by the name its expression starts with): the optimum of
#: its static parameter, which bounds the torque or M ω at every node.
PEAKS = {"peak_torque": "torque_peak", "peak_power": "power_peak"}


def optimal_requirements(points: pd.DataFrame) -> pd.DataFrame:
    """One row per t_f from the sweep's points (columns OBJECTIVE, FINAL_TIME, ``status`` and
    the stored metrics, ``parameter_peak_torque`` and ``parameter_peak_power`` among them): the
    least peak torque and peak power (NaN where a run is not optimal) and each run's status."""
    rows: dict[float, dict] = {}
    for _, point in points.iterrows():
        final_time = float(point[FINAL_TIME])
        row = rows.setdefault(final_time, {"final_time": final_time})
        peak = next(name for name in PEAKS if str(point[OBJECTIVE]).startswith(name))
        optimal = point["status"] == "optimal"
        value = point[f"parameter_{peak}"]
        row[PEAKS[peak]] = float(value) if optimal else float("nan")
        row[f"{peak}_status"] = point["status"]
    return pd.DataFrame(sorted(rows.values(), key=lambda row: row["final_time"]))


def comparison_figure(optimal: pd.DataFrame, mk: RequirementCurve):
    """Peak torque and peak power against time: the optimal-control least peaks (against t_f)
    and the MK-law requirement (against its arm deployment time)."""
    figure = mk.figure()
    x = optimal["final_time"]
    figure.add_scatter(x=x, y=optimal["torque_peak"], name="least peak torque (OCP)", row=1, col=1)
    figure.add_scatter(x=x, y=optimal["power_peak"], name="least peak power (OCP)", row=2, col=1)
    figure.update_xaxes(title_text="deployment time: MK-law arm deployment, OCP t_f [s]", row=2)
    figure.update_layout(title="Torque and power requirements: MK-law and optimal control")
    return figure
