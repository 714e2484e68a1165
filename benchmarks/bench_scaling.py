"""Scaling of one NLP solve with mesh size (issue 20, item 5): web case 1 on forced uniform
meshes of 1k to 20k nodes, set-up (transcription and CasADi's derivatives) and IPOPT's solve
from the simulated guess, with the log-log slope of each against the number of nodes.

Writes ``benchmarks/scaling.html`` (plotly, log-log).

    .venv/bin/python benchmarks/bench_scaling.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import plotly.graph_objects as go

from workbench.ocp.model import Mesh
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.spinweb.case import load_case
from workbench.spinweb.ocp import COIL_OFF, STRAIGHT

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "problems" / "cases" / "web-case1.toml"
TOTAL_NODES = (1000, 2000, 5000, 10000, 20000)
DEGREE = 7
#: Share of the nodes on the coil-off phase (about its share in the refined case-1 mesh).
COIL_OFF_SHARE = 0.1


def uniform(nodes: int) -> Mesh:
    segments = max(1, round((nodes - 1) / DEGREE))
    return Mesh(tuple(np.linspace(0.0, 1.0, segments + 1)), (DEGREE,) * segments)


def slope(x: list[float], y: list[float]) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def main() -> None:
    case = load_case(CASE)
    rows = []
    print("nodes  IPOPT iterations  set-up [s]  solve [s]  objective")
    for total in TOTAL_NODES:
        coil = max(DEGREE + 1, int(COIL_OFF_SHARE * total))
        meshes = {COIL_OFF: uniform(coil), STRAIGHT: uniform(total - coil)}
        solution = solve_on_mesh(case.problem, SolveOptions(refine=False), meshes, check=False)
        nodes = sum(m.total_nodes for m in meshes.values())
        rows.append((nodes, solution.setup_seconds, solution.solve_seconds))
        print(
            f"{nodes:5d}  {solution.iterations:16d}  {solution.setup_seconds:10.2f}"
            f"  {solution.solve_seconds:9.2f}  {solution.objective:.10g} ({solution.status})"
        )
    nodes, setup, solve = (list(column) for column in zip(*rows, strict=True))
    print(
        f"log-log slope against nodes: set-up {slope(nodes, setup):.2f}, "
        f"solve {slope(nodes, solve):.2f} (1 = linear)"
    )
    figure = go.Figure(
        [
            go.Scatter(x=nodes, y=setup, name="set-up (transcription, derivatives)"),
            go.Scatter(x=nodes, y=solve, name="IPOPT solve"),
        ]
    )
    figure.update_layout(
        title="Web case 1, uniform meshes: seconds against nodes",
        xaxis={"type": "log", "title": "nodes"},
        yaxis={"type": "log", "title": "seconds"},
    )
    out = ROOT / "benchmarks" / "scaling.html"
    figure.write_html(out, include_plotlyjs="cdn")
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
