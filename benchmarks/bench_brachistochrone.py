"""Brachistochrone at 16, 64 and 256 nodes: our pipeline against a hand-written CasADi Opti LGL.

Both sides solve the same transcription: segments of LGL nodes sharing their end nodes, the
dynamics collocated in integral form (workbench/ps/transcription.py), IPOPT at tol 1e-8.  The
hand-written one is written directly with ``casadi.Opti`` (MX, sparse operators), as a user
would code the method by hand.
A single-segment row (one polynomial, as in the thesis) is printed too.  We print setup and solve
seconds (median of repeats) and our total over the hand-written total.  Target (issue 2):
64 nodes under 0.15 s and within 2x of the hand-written transcription.

    .venv/bin/python benchmarks/bench_brachistochrone.py
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import casadi as ca
import numpy as np
import scipy.sparse as sp

from workbench.ocp.model import Mesh
from workbench.ps.lgl import lgl_rule
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.spinweb.case import load_case

CASE = Path(__file__).resolve().parents[1] / "problems" / "benchmarks" / "brachistochrone.toml"
REFERENCE = 1.8016031225
REPEATS = 5


def ours(segments: int, degree: int) -> tuple[float, float, float]:
    problem = load_case(CASE).problem
    mesh = {"descent": Mesh.uniform(segments, degree + 1)}
    solution = solve_on_mesh(problem, SolveOptions(refine=False, nlp_tol=1e-8), mesh)
    return solution.setup_seconds, solution.solve_seconds, solution.objective


def hand_written(segments: int, degree: int) -> tuple[float, float, float]:
    """The same integral-form LGL transcription written directly with casadi.Opti."""
    start = time.perf_counter()
    rule = lgl_rule(degree)
    n = segments * degree + 1
    opti = ca.Opti()
    x, y, v, theta = (opti.variable(1, n) for _ in range(4))
    tf = opti.variable()
    difference = np.zeros((segments * degree, n))
    integral = np.zeros((segments * degree, n))
    for k in range(segments):
        rows = slice(k * degree, (k + 1) * degree)
        nodes = slice(k * degree, k * degree + degree + 1)
        difference[rows, nodes][:, 1:] += np.eye(degree)
        difference[rows, k * degree] -= 1.0
        integral[rows, nodes] = rule.integration[1:] / (2 * segments)
    dt, it = ca.DM(sp.csc_matrix(difference.T)), ca.DM(sp.csc_matrix(integral.T))
    opti.subject_to(ca.mtimes(x, dt) == tf * ca.mtimes(v * ca.sin(theta), it))
    opti.subject_to(ca.mtimes(y, dt) == -tf * ca.mtimes(v * ca.cos(theta), it))
    opti.subject_to(ca.mtimes(v, dt) == tf * ca.mtimes(9.80665 * ca.cos(theta), it))
    opti.subject_to([x[0] == 0, y[0] == 10, v[0] == 0, x[-1] == 10, y[-1] == 5])
    opti.subject_to(opti.bounded(1e-4, theta, 3.14))
    opti.subject_to(opti.bounded(0.1, tf, 10.0))
    opti.subject_to(v >= 0)
    s = np.linspace(0, 1, n)
    opti.set_initial(x, 10 * s)
    opti.set_initial(y, 10 - 5 * s)
    opti.set_initial(theta, 1.5)
    opti.set_initial(tf, 2.0)
    opti.minimize(tf)
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "tol": 1e-8})
    setup = time.perf_counter() - start
    start = time.perf_counter()
    solution = opti.solve()
    return setup, time.perf_counter() - start, float(solution.value(tf))


def median_run(function, segments: int, degree: int) -> tuple[float, float, float]:
    runs = [function(segments, degree) for _ in range(REPEATS)]
    setup = statistics.median(r[0] for r in runs)
    return setup, statistics.median(r[1] for r in runs), runs[-1][2]


def main() -> None:
    header = ("nodes", "segments", "setup s", "solve s", "total s", "Opti s", "ratio", "t_f error")
    print(" ".join(f"{h:>10}" for h in header))
    for nodes, segments, degree in ((16, 3, 5), (64, 9, 7), (256, 15, 17), (64, 1, 63)):
        setup, solve_s, objective = median_run(ours, segments, degree)
        o_setup, o_solve, o_objective = median_run(hand_written, segments, degree)
        total, baseline = setup + solve_s, o_setup + o_solve
        row = (nodes, segments, f"{setup:.4f}", f"{solve_s:.4f}", f"{total:.4f}", f"{baseline:.4f}")
        error = abs(objective - REFERENCE)
        print(" ".join(f"{c:>10}" for c in row), f"{total / baseline:10.2f} {error:10.1e}")
        assert np.isclose(objective, o_objective, rtol=1e-7), (objective, o_objective)


if __name__ == "__main__":
    main()
