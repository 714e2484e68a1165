"""Web case 1 end to end: case file to mesh-converged, verified optimum (issue 4 target: < 10 s).

Stages timed: reading the case and simulating the first guess, each mesh pass (segments, nodes,
IPOPT iterations, NLP seconds), the set-up of every pass (transcription, ``nlpsol`` and its
derivatives) and the rest (error estimates, the final re-integration).  Baseline, in the same
run: one cold solve of the final mesh from the simulated guess, without refinement, i.e. what a
user would pay knowing the right mesh up front; issue 20 asks for the pipeline within
``TARGET_RATIO`` of it.

    .venv/bin/python benchmarks/bench_web_case1.py
"""

from __future__ import annotations

import time
from pathlib import Path

from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.solution import MeshIteration
from workbench.ps.solve import solve
from workbench.spinweb.case import load_case

CASE = Path(__file__).resolve().parents[1] / "problems" / "cases" / "web-case1.toml"
TARGET_SECONDS = 10.0
#: Issue 20: the pipeline within this many cold solves of its own final mesh.
TARGET_RATIO = 1.5


def main() -> None:
    start = time.perf_counter()
    case = load_case(CASE)
    loaded = time.perf_counter()
    passes: list[MeshIteration] = []
    solution = solve(case.problem, SolveOptions(**case.solver.options()), progress=passes.append)
    total = time.perf_counter() - start
    print(
        f"web case 1: {solution.status}, J = {solution.objective:.10g}, "
        f"defect {solution.max_defect:.1e}"
    )
    print(f"  case file + guess simulation  {loaded - start:7.2f} s")
    print("  pass  segments  nodes  iterations  NLP [s]   objective        error")
    for item in passes:
        print(
            f"  {item.iteration:4d}  {item.segments:8d}  {item.nodes:5d}  {item.iterations:10d}"
            f"  {item.solve_seconds:7.2f}  {item.objective:.10g}  {item.max_error:.2e}"
        )
    nlp = sum(item.solve_seconds for item in passes)
    print(f"  NLP solves                    {nlp:7.2f} s")
    print(f"  set-up (transcription, nlpsol) {solution.setup_seconds:6.2f} s")
    rest = total - (loaded - start) - nlp - solution.setup_seconds
    print(f"  estimates, re-integration     {rest:7.2f} s")
    print(
        f"  total                         {total:7.2f} s  (target {TARGET_SECONDS:.0f} s: "
        f"{total / TARGET_SECONDS:.2f}x of it)"
    )
    meshes = {phase.name: phase.mesh for phase in solution.phases}
    cold_start = time.perf_counter()
    cold = solve_on_mesh(case.problem, SolveOptions(refine=False), meshes, check=False)
    cold_seconds = time.perf_counter() - cold_start
    print(
        f"baseline: cold solve of the final mesh ({cold.status}, {cold.iterations} iterations) "
        f"{cold_seconds:.2f} s (set-up {cold.setup_seconds:.2f} s, NLP {cold.solve_seconds:.2f} s)"
    )
    print(
        f"pipeline_seconds {total:.2f}  cold_final_mesh_seconds {cold_seconds:.2f}  "
        f"ratio {total / cold_seconds:.2f}  (target {TARGET_RATIO})"
    )


if __name__ == "__main__":
    main()
