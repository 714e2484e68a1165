"""The spool case end to end (issue 20, item 2: < 20 s, J as before within 1e-8 relative).

Solves ``problems/cases/spool-case.toml`` with refinement as shipped (first mesh of 40 segments
growing 6% a segment) and, as the baseline in the same run, with the first mesh it had before
(40 equal segments), on which one pass took 1364 IPOPT iterations moving the arms' pay-out from
46 s to the start.  Prints per pass: segments, nodes, IPOPT iterations, NLP seconds, objective;
then each run's seconds, passes, nodes and J, the ratio baseline / shipped and J's relative
difference.

    .venv/bin/python benchmarks/bench_spool.py
"""

from __future__ import annotations

import copy
import time
from pathlib import Path

from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solution import MeshIteration, Solution
from workbench.ps.solve import solve
from workbench.spinweb.case import load_case
from workbench.tomlfile import read_toml

CASE = Path(__file__).resolve().parents[1] / "problems" / "cases" / "spool-case.toml"
TARGET_SECONDS = 20.0


def timed_solve(data: dict, label: str) -> tuple[float, Solution]:
    """Seconds from case data to the mesh-converged optimum (guess simulation included)."""
    start = time.perf_counter()
    case = load_case(data, "spool-case", CASE.parent)
    passes: list[MeshIteration] = []
    solution = solve(case.problem, SolveOptions(**case.solver.options()), progress=passes.append)
    seconds = time.perf_counter() - start
    print(f"{label}: {solution.status}, {seconds:.2f} s")
    print("  pass  segments  nodes  iterations  NLP [s]   objective")
    for item in passes:
        print(
            f"  {item.iteration:4d}  {item.segments:8d}  {item.nodes:5d}  {item.iterations:10d}"
            f"  {item.solve_seconds:7.2f}  {item.objective:.12g}"
        )
    return seconds, solution


def summary(label: str, seconds: float, solution: Solution) -> str:
    nodes = sum(phase.mesh.total_nodes for phase in solution.phases)
    return (
        f"{label:9s} {seconds:7.2f} s, {len(solution.mesh_history)} passes, {nodes} nodes, "
        f"J = {solution.objective:.12g}"
    )


def main() -> None:
    shipped = read_toml(CASE)
    uniform = copy.deepcopy(shipped)
    uniform["ocp"]["mesh"] = {**shipped["ocp"]["mesh"], "grading": 1.0}
    seconds, solution = timed_solve(shipped, "shipped (graded first mesh)")
    base_seconds, base = timed_solve(uniform, "baseline (40 equal segments)")
    difference = abs(solution.objective - base.objective) / abs(base.objective)
    print(summary("shipped", seconds, solution))
    print(summary("baseline", base_seconds, base))
    print(
        f"baseline / shipped = {base_seconds / seconds:.2f}; target {TARGET_SECONDS:.0f} s: "
        f"{seconds / TARGET_SECONDS:.2f}x of it; J relative difference {difference:.1e}"
    )


if __name__ == "__main__":
    main()
