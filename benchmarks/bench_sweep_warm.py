"""Sweep warm starts (issue 20, item 3): a point started on its finished neighbour's final mesh
and solution against the same point solved cold, in the same run.

The points are ``problems/sweeps/case1-omega.toml``'s ω_f axis at ω_min = π/20 (0.28π, 0.30π,
0.32π rad/s), chained as the Dask runner chains them (each point waits for the one a step back
on the last axis; chains along the other axes run in parallel).  Prints the seconds and mesh
passes per point, the mean warm / cold ratio (target ≤ 0.4) and the largest relative difference
of the optima (target ≤ 1e-8).

    .venv/bin/python benchmarks/bench_sweep_warm.py
"""

from __future__ import annotations

import time
from pathlib import Path

from workbench.batch.sweep import load_sweep
from workbench.jobs.solve import execute

SWEEP = Path(__file__).resolve().parents[1] / "problems" / "sweeps" / "case1-omega.toml"
TARGET_RATIO = 0.4


def timed_solve(point, sweep, previous=None):
    start = time.perf_counter()
    _, state = execute(point.case, sweep.source, dict(sweep.options), previous=previous)
    return time.perf_counter() - start, state["solution"]


def main() -> None:
    sweep = load_sweep(SWEEP)
    chain = [p for p in sweep.points if p.coordinates[0] == 1]  # ω_min = π/20, ω_f varies
    cold = [timed_solve(point, sweep) for point in chain]
    warm = [cold[0]]
    for point in chain[1:]:
        warm.append(timed_solve(point, sweep, previous=warm[-1][1]))
    print("omega_f [rad/s]  cold [s] passes  warm [s] passes  J cold            rel. diff")
    ratios, differences = [], []
    for point, (tc, sc), (tw, sw) in zip(chain, cold, warm, strict=True):
        difference = abs(sw.objective - sc.objective) / abs(sc.objective)
        print(
            f"{point.values['parameters.omega_f']:15.6f}  {tc:8.2f} {len(sc.mesh_history):6d}"
            f"  {tw:8.2f} {len(sw.mesh_history):6d}  {sc.objective:.10g}  {difference:.1e}"
        )
        if sw is not sc:
            ratios.append(tw / tc)
            differences.append(difference)
    mean = sum(ratios) / len(ratios)
    print(
        f"warm-started points: mean warm / cold = {mean:.2f} (target {TARGET_RATIO}), "
        f"largest optimum difference {max(differences):.1e} (target 1e-8)"
    )


if __name__ == "__main__":
    main()
