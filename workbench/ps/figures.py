"""Plotly figures of a solution: states, controls, costates, ∂H/∂u, H and mesh convergence."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from workbench.ps.solution import Solution

#: Points per node on the dense curves (each segment's LGL polynomial, not a linear join).
DENSE_PER_NODE = 8


def _rows(solution: Solution) -> list[tuple[str, str]]:
    """(kind, name) of each trajectory row: states, controls, costates, switching, H."""
    first = solution.phases[0]
    rows = [("state", name) for name in first.state_names]
    rows += [("control", name) for name in first.control_names]
    if first.costates is not None:
        rows += [("costate", name) for name in first.state_names]
        rows += [("switching", name) for name in first.control_names]
        rows.append(("hamiltonian", "H"))
    return rows


def _title(kind: str, name: str) -> str:
    return {
        "state": name,
        "control": name,
        "costate": f"costate λ_{name}",
        "switching": f"∂H/∂{name} (switching function)",
        "hamiltonian": "Hamiltonian H",
    }[kind]


def _curve(phase, kind: str, name: str) -> tuple[np.ndarray, np.ndarray, str]:
    """x, y and trace mode of one phase's row (dense LGL polynomial for states, controls and
    costates; the others at the nodes)."""
    if kind in ("state", "control", "costate"):
        t = np.linspace(phase.t0, phase.tf, DENSE_PER_NODE * phase.mesh.total_nodes)
        return t, phase.interpolate(t)[f"costate_{name}" if kind == "costate" else name], "lines"
    t = phase.node_time
    if kind == "switching":
        return t, phase.switching[phase.control_names.index(name)], "lines+markers"
    return t, phase.hamiltonian, "lines+markers"


def solution_figure(solution: Solution, units: dict[str, str] | None = None) -> go.Figure:
    """One column of trajectories over time (phase switches marked) and the convergence table.

    ``units`` maps a state or control name to its unit for the axis titles (SI).
    """
    units = units or {}
    rows = _rows(solution)
    titles = [_title(kind, name) for kind, name in rows] + ["mesh convergence"]
    figure = make_subplots(rows=len(rows) + 1, cols=1, subplot_titles=titles, vertical_spacing=0.02)
    colours = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e")
    for index, (kind, name) in enumerate(rows, start=1):
        for number, phase in enumerate(solution.phases):
            x, y, mode = _curve(phase, kind, name)
            figure.add_trace(
                go.Scatter(
                    x=x,
                    y=y,
                    mode=mode,
                    marker={"size": 3},
                    line={"color": colours[number % len(colours)]},
                    name=phase.name,
                    legendgroup=phase.name,
                    showlegend=index == 1,
                ),
                row=index,
                col=1,
            )
        unit = units.get(name, "") if kind in ("state", "control") else ""
        figure.update_yaxes(title_text=f"{name} [{unit}]" if unit else name, row=index, col=1)
    figure.update_xaxes(title_text="t [s]", row=len(rows), col=1)
    for phase in solution.phases[:-1]:
        for index in range(1, len(rows) + 1):
            figure.add_vline(x=phase.tf, line_dash="dot", line_color="grey", row=index, col=1)
    _add_convergence(figure, solution, len(rows) + 1)
    figure.update_layout(
        height=230 * (len(rows) + 1),
        title=f"{solution.problem}: {solution.status}, objective {solution.objective:.10g}",
        template="plotly_white",
    )
    return figure


def _add_convergence(figure: go.Figure, solution: Solution, row: int) -> None:
    history = solution.mesh_history
    figure.add_trace(
        go.Scatter(
            x=[item.nodes for item in history],
            y=[item.objective for item in history],
            mode="lines+markers",
            name="objective",
            text=[f"pass {item.iteration}: error {item.max_error:.2e}" for item in history],
        ),
        row=row,
        col=1,
    )
    figure.update_xaxes(title_text="total nodes", row=row, col=1)
    figure.update_yaxes(title_text="objective", row=row, col=1)
