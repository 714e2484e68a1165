"""Forward-simulation benchmark (issue 3 targets), each against a baseline run in this process.

1. A 300 s uncontrolled run of the default web (problems/cases/web-free.toml) with all its
   regime switches: target under 0.5 s.  Baseline: the same event simulation with solve_ivp's
   default integrator RK45 at rtol 1e-10 (at 1e-9 it winds the web fully back at 31.9 s and
   stops).  Both are compared with an rtol 1e-13 run at the last regime switch (near 298 s).
   Naive alternatives fail at the first full re-coil (L → 0, where a/b ~ 1/L): one adaptive
   solve_ivp with an ``if`` on α instead of events, or fixed-step RK4 with dt = 2 ms.
2. A 1,000-run Monte-Carlo batch of MK-law runs (problems/cases/web-mk.toml, 200 s each, web
   mass, hub inertia, ω₀ and M̂ dispersed): target under 60 s.  Baseline: the event simulator run
   sequentially over a sample of the same runs, extrapolated to 1,000.

Run: .venv/bin/python benchmarks/bench_simulation.py [--runs 1000] [--sequential-sample 40]
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time
from pathlib import Path

from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb.case import load_case
from workbench.spinweb.models import HUB_COILED
from workbench.spinweb.monte_carlo import monte_carlo, sample_cases

CASES = Path(__file__).resolve().parents[1] / "problems" / "cases"
SPREAD = {"web_mass": 0.05, "hub_inertia": 0.05, "omega_0": 0.03, "law.torque_max": 0.2}


def _best_of(repeats: int, function) -> tuple[float, object]:
    times, value = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        value = function()
        times.append(time.perf_counter() - start)
    return min(times), value


def single_run(repeats: int) -> None:
    case = load_case(CASES / "web-free.toml")
    x0, regime = case.initial_state()
    p = case.parameters.constants()

    def run(**changes):
        options = case.simulation.model_copy(update=changes)
        return simulate(HUB_COILED, p, case.law, x0, regime, options)

    ours, result = _best_of(repeats, run)
    tight, dop853 = _best_of(repeats, lambda: run(rtol=1e-10, atol=1e-10))
    baseline, rk45 = _best_of(repeats, lambda: run(method="RK45", rtol=1e-10, atol=1e-10))
    reference = run(rtol=1e-13, atol=1e-13)

    def last_switch_error(other) -> float:
        def last(r):
            return [e.t for e in r.events if e.kind == "regime"][-1]

        return abs(last(other) - last(reference))

    switches = sum(e.kind == "regime" for e in result.events)
    print(f"1. uncontrolled default web, 300 s (best of {repeats})")
    print(f"   status {result.status}, {switches} regime switches, {result.t.size} samples")
    print(
        f"   ours (DOP853, rtol {case.simulation.rtol:g}): {ours:7.3f} s   target < 0.5 s"
        f"   last switch off by {last_switch_error(result):.1e} s"
    )
    print(
        f"   ours (DOP853, rtol 1e-10):   {tight:7.3f} s"
        f"                  last switch off by {last_switch_error(dop853):.1e} s"
    )
    print(
        f"   baseline (RK45, rtol 1e-10): {baseline:7.3f} s"
        f"                  last switch off by {last_switch_error(rk45):.1e} s"
    )
    print(f"   ratio baseline/ours at rtol 1e-10: {baseline / tight:7.2f}x")


def monte_carlo_batch(runs: int, sample: int) -> None:
    case = load_case(CASES / "web-mk.toml")
    start = time.perf_counter()
    batch = monte_carlo(case, runs, SPREAD, seed=2026, progress=True)
    ours = time.perf_counter() - start
    params, samples = sample_cases(case, runs, SPREAD, seed=2026)
    options = SimulationOptions(t_end=case.simulation.t_end, rtol=1e-8, atol=1e-8)
    timings = []
    for i in range(sample):
        law = dataclasses.replace(case.law, torque_max=float(samples["law.torque_max"][i]))
        x0, regime = case.initial_state(params[i])
        t0 = time.perf_counter()
        simulate(HUB_COILED, params[i].constants(), law, x0, regime, options)
        timings.append(time.perf_counter() - t0)
    sequential = statistics.fmean(timings) * runs
    print(f"2. Monte-Carlo batch, {runs} MK-law runs of {case.simulation.t_end:g} s")
    print(f"   {batch.message}")
    print(f"   ours (vectorised batch):       {ours:8.3f} s   target < 60 s")
    print(f"   baseline (sequential solve_ivp): {sequential:6.3f} s   ({sample} runs timed)")
    print(f"   ratio baseline/ours:           {sequential / ours:8.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--sequential-sample", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    single_run(args.repeats)
    monte_carlo_batch(args.runs, args.sequential_sample)


if __name__ == "__main__":
    main()
