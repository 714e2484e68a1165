"""Control-law synthesis benchmark (issue 5 targets), each against a baseline in this run.

1. Closed-loop fit (mode b) of the MK power-law to the optimum of web case 1 (solved once
   first, not timed): target under 20 s.  Baseline: one closed-loop simulation of the fitted
   law; the ratio is the cost of the fit in simulations.
2. A 1,000-sample robustness run of that law (uncertainty set, delay and noise included, plus
   the margin curves: 15 × 50 more runs): target under 60 s, on a process pool of 2.  Baselines:
   the same run on one process (the tables must be bit-for-bit equal), and the event simulator
   with the delay wrapper (method of steps) on a few samples, extrapolated to 1,000.
3. With ``--compare N``: the three MK-family laws, each closed-loop fitted to case 1, under the
   same N-sample Monte-Carlo (same seed): the thesis claims the modified laws are more robust.

Run: .venv/bin/python benchmarks/bench_laws.py [--samples 1000] [--compare 400]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from workbench.laws import Delay
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb.design.closed_loop import closed_loop_run, fit_closed_loop
from workbench.spinweb.design.curve_fit import fit_curve
from workbench.spinweb.design.families import family
from workbench.spinweb.design.pipeline import reference_from_case
from workbench.spinweb.design.robustness import RobustnessOptions, run_robustness
from workbench.spinweb.design.uncertainty import draw_samples
from workbench.spinweb.models import HUB_COILED, hub_coiled_initial_state
from workbench.tomlfile import read_toml

CASE = Path(__file__).resolve().parents[1] / "problems" / "cases" / "web-case1.toml"


def _timed(function):
    start = time.perf_counter()
    value = function()
    return time.perf_counter() - start, value


def fit_benchmark(reference):
    power = family("mk-power")
    curve_seconds, curve = _timed(lambda: fit_curve(power, reference))
    start = list(curve.parameters.values())
    seconds, fit = _timed(lambda: fit_closed_loop(power, reference, start))
    law = power.build(list(fit.parameters.values()), reference)
    one, _ = _timed(lambda: closed_loop_run(law, reference))
    print(
        f"1. closed-loop fit of mk-power to case 1: {seconds:.2f} s (target 20 s), "
        f"{fit.evaluations} cost evaluations + sensitivity; cost {fit.start_cost:.4g} -> "
        f"{fit.cost:.4g}; parameters {fit.parameters}"
    )
    print(
        f"   baseline: one closed-loop simulation {one:.3f} s -> fit = {seconds / one:.0f} "
        f"simulations; curve fit (mode a) {curve_seconds:.3f} s"
    )
    return law


def robustness_benchmark(law, reference, samples: int):
    parameters, t_f = reference.parameters, reference.final_time
    options = RobustnessOptions(samples=samples, seed=1, workers=2)
    parallel, report = _timed(lambda: run_robustness(law, parameters, t_f, options))
    serial_options = options.model_copy(update={"workers": 1})
    serial, again = _timed(lambda: run_robustness(law, parameters, t_f, serial_options))
    lanes = samples + options.margin_samples * (len(options.delay_grid) + len(options.scale_grid))
    identical = again.table.equals(report.table)
    print(
        f"2. robustness, {samples} samples + margins ({lanes} runs of {t_f:g} s): "
        f"{parallel:.1f} s on 2 processes (target 60 s); 1 process {serial:.1f} s -> "
        f"speed-up {serial / parallel:.2f}; tables bit-for-bit equal: {identical}"
    )
    print(f"   {report.message}")
    few = 4
    draws = draw_samples(parameters, options.uncertainty, few, options.seed)
    sim_options = SimulationOptions(t_end=t_f, rtol=1e-8, atol=1e-8)
    event = 0.0
    for p, delay in zip(draws.parameters, draws.delay, strict=True):
        x0, regime = hub_coiled_initial_state(p)
        delayed = Delay(law, float(max(delay, 1e-3)))
        start = time.perf_counter()
        simulate(HUB_COILED, p.constants(), delayed, x0, regime, sim_options)
        event += time.perf_counter() - start
    estimate = event / few * lanes
    print(
        f"   baseline: event simulator with the delay wrapper, {event / few:.2f} s per run "
        f"-> {estimate:.0f} s for {lanes} runs ({estimate / parallel:.0f} x the batch)"
    )


def compare(reference, samples: int):
    print(f"3. thesis claim, {samples} samples each (seed 1), laws closed-loop fitted to case 1:")
    options = RobustnessOptions(samples=samples, seed=1, workers=2)
    for key in ("mk", "mk-power", "mk-modified"):
        chosen = family(key)
        curve = fit_curve(chosen, reference)
        fit = fit_closed_loop(chosen, reference, list(curve.parameters.values()))
        law = chosen.build(list(fit.parameters.values()), reference)
        report = run_robustness(law, reference.parameters, reference.final_time, options)
        low, high = report.ci95
        r_low, r_high = report.reversal_ci95
        delay = ", ".join(
            f"{p['delay']:g}s:{p['success_rate']:.2f}/{p['reversal_rate']:.2f}"
            for p in report.margins["delay"]
        )
        scale = ", ".join(
            f"{p['scale']:g}:{p['success_rate']:.2f}/{p['reversal_rate']:.2f}"
            for p in report.margins["scale"]
        )
        print(
            f"   {key:12s} {fit.parameters}: success {report.success_rate:.3f} "
            f"[{low:.3f}, {high:.3f}], hub reversal {report.reversal_rate:.3f} "
            f"[{r_low:.3f}, {r_high:.3f}]"
        )
        print(f"     success/reversal vs delay {delay}")
        print(f"     success/reversal vs M̂ scale {scale}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1000)
    parser.add_argument("--compare", type=int, default=0)
    args = parser.parse_args()
    print(f"load average before: {os.getloadavg()}")
    solve_seconds, reference = _timed(lambda: reference_from_case(read_toml(CASE), str(CASE)))
    print(f"solved web case 1 in {solve_seconds:.1f} s (not timed below)")
    law = fit_benchmark(reference)
    robustness_benchmark(law, reference, args.samples)
    if args.compare:
        compare(reference, args.compare)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
