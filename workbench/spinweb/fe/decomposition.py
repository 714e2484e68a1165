"""The analytical–FE gap taken apart (issue 15, item 2): the consistency case
(problems/cases/fe-consistency.toml) with one real-web effect switched on at a time, then the
real web (fe-arms.toml), each beside the analytical model under the same law.

Run: ``.venv/bin/python -m workbench.spinweb.fe.decomposition [FIGURE.html]`` prints the table
(docs/fe-validation.md) and writes one plotly figure of ω(t), the analytical curve included.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import plotly.graph_objects as go

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.compare import Comparison, compare
from workbench.spinweb.fe.material import DENSITY, YOUNGS_MODULUS

CASES = Path(__file__).resolve().parents[3] / "problems" / "cases"
#: The default web's cable EA [N]: the 122 kg web on 8200 m of 2.5 m Zylon bars (fe-arms.toml).
WEB_CABLE_STIFFNESS = YOUNGS_MODULUS * 122.0 / (DENSITY * 8200.0)


def flexible_arms_modulus(case) -> float:
    """E that gives the consistency arms (:mod:`.arms`, A = m_w/(ρ n L_max)) the web's cable EA."""
    p = case.physics.parameters
    area = p.web_mass / (case.fe.density * p.arms * p.max_length_value)
    return WEB_CABLE_STIFFNESS / area


@dataclass(frozen=True)
class Step:
    """One row: a case file and the ``--set`` edits that switch an effect on."""

    label: str
    case: str
    settings: dict


def steps() -> list[Step]:
    """The rows, consistency case first, the real web last."""
    consistency = load_case(CASES / "fe-consistency.toml")
    flexible = {"fe.youngs_modulus": flexible_arms_modulus(consistency), "fe.mesh_width": 2.5}
    return [
        Step("consistency case", "fe-consistency.toml", {}),
        Step("+ flexible arms (web cable EA, 2.5 m bars)", "fe-consistency.toml", flexible),
        Step("+ hub contact with sticking", "fe-consistency.toml", {"fe.contact": True}),
        Step("all: the real web (fe-arms)", "fe-arms.toml", {}),
    ]


@dataclass(frozen=True)
class Row:
    """The figures of one step and its comparison."""

    step: Step
    omega_min: float
    omega_final: float
    angular_momentum_error: float
    comparison: Comparison


def run_step(step: Step) -> Row:
    """The FE run of a step beside the analytical model."""
    case = load_case(CASES / step.case, settings=step.settings)
    result = case.run()
    p = case.physics.parameters
    comparison = compare(case.physics.run(), result, p.hub_radius, p.omega_0)
    h = result.history
    return Row(
        step,
        float(h.omega.min()),
        float(h.omega.iloc[-1]),
        float(result.figures["angular_momentum_error"]),
        comparison,
    )


def table(rows: list[Row]) -> pd.DataFrame:
    """One line per step: ω_min, ω(t_f), largest |Δω|/ω₀, FE and analytical switch times, H."""
    return pd.DataFrame(
        {
            "step": [r.step.label for r in rows],
            "omega_min": [r.omega_min for r in rows],
            "omega_final": [r.omega_final for r in rows],
            "max_omega_difference": [r.comparison.max_omega_difference for r in rows],
            "fe_switch_time": [r.comparison.fe_switch_time for r in rows],
            "analytical_switch_time": [r.comparison.arm_deployment_time for r in rows],
            "angular_momentum_error": [r.angular_momentum_error for r in rows],
        }
    )


def figure(rows: list[Row]) -> go.Figure:
    """ω(t) of every step's FE run and of the analytical model (the first step's)."""
    fig = go.Figure()
    first = rows[0].comparison.frame
    fig.add_trace(
        go.Scatter(x=first.t, y=first.omega_analytical, name="analytical", line={"dash": "dash"})
    )
    for r in rows:
        f = r.comparison.frame
        fig.add_trace(go.Scatter(x=f.t, y=f.omega_fe, name=r.step.label))
    fig.update_layout(
        title="Analytical model vs FE web, one effect at a time",
        xaxis_title="t [s]",
        yaxis_title="ω [rad/s]",
    )
    return fig


def main() -> None:
    rows = [run_step(step) for step in steps()]
    print(table(rows).to_string(index=False, float_format="{:.3g}".format))
    if len(sys.argv) > 1:
        figure(rows).write_html(sys.argv[1])


if __name__ == "__main__":
    main()
