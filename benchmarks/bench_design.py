"""Requirement-driven design benchmark, each figure against a baseline in the same run.

Web case 1 is solved once first (not timed).  Then:

1. Both MK-type families designed to the case's requirements (analytical, closed-loop OCP and
   the confirming event simulation): target under 30 s.  Baseline: the penalty fit of the same
   two families (closed-loop mode), the method the design replaces.
2. The modified MK-law designed and corrected on the FE web (``fe-arms.toml``): target under
   3 min.  Baseline: one FE run of the same case to t_f.
3. The robust design of the modified MK-law with 1,000 samples, p = 0.95: target under 2 min.
   Baseline: one 1,000-sample Monte-Carlo of the nominal design.

The machine's load average is printed at the start and the end (the machine is shared).

Run: .venv/bin/python benchmarks/bench_design.py [--samples 1000] [--skip-fe] [--skip-robust]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from workbench.spinweb.design.designer import design_law
from workbench.spinweb.design.families import family
from workbench.spinweb.design.fe_correction import correct_on_fe, fe_case_dict, fe_run
from workbench.spinweb.design.pipeline import fit_law, reference_from_case
from workbench.spinweb.design.robust_design import RobustDesignOptions, robust_design
from workbench.spinweb.design.robustness import RobustnessOptions, run_robustness
from workbench.spinweb.requirements import case_requirements
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[1] / "problems" / "cases"
FAMILIES = ("mk-power", "mk-modified")


def print_load() -> None:
    print("load average (1, 5, 15 min): " + ", ".join(f"{x:.2f}" for x in os.getloadavg()))


def _timed(function):
    start = time.perf_counter()
    value = function()
    return time.perf_counter() - start, value


def design_benchmark(reference, req):
    fit_seconds, fits = _timed(lambda: [fit_law(reference, law) for law in FAMILIES])
    seconds, designs = _timed(lambda: [design_law(reference, law, req) for law in FAMILIES])
    print(f"1. design of {', '.join(FAMILIES)} for web case 1: {seconds:.1f} s (target 30 s)")
    for design in designs:
        print(
            f"   {design.law}: {design.status}, ∫M²/J* = {design.effort_ratio:.4f}, "
            f"{design.parameters}, timings {design.timings}"
        )
    for fit in fits:
        print(
            f"   baseline fit {fit.final.law}: {fit.validation.status} ({fit.validation.message})"
        )
    print(f"   baseline: penalty fits {fit_seconds:.1f} s -> ratio {seconds / fit_seconds:.2f}")
    return designs


def fe_benchmark(reference, design):
    case = fe_case_dict(CASES / "fe-arms.toml")
    req = design.verdicts.requirements
    one, _ = _timed(lambda: fe_run(case, design, req))
    seconds, correction = _timed(lambda: correct_on_fe(design, reference, case))
    print(
        f"2. {design.law} corrected on the FE web: {seconds:.1f} s (target 180 s), "
        f"{len(correction.runs)} FE runs: {correction.message}"
    )
    for run in correction.runs:
        print(
            f"   FE run {run.parameters}: ω(t_f) = {run.omega_final:.4f} rad/s, "
            f"min ω = {run.omega_min:.4f} rad/s, {run.verdicts.status}"
        )
    summary = correction.summary()
    print(
        f"   analytical {summary['analytical_parameters']} -> FE-corrected "
        f"{summary['corrected_parameters']}"
    )
    print(f"   baseline: one FE run to t_f {one:.1f} s -> ratio {seconds / one:.2f}")


def robust_benchmark(reference, design, req, samples: int):
    law = family(design.law).build(list(design.parameters.values()), reference)
    options = RobustnessOptions(
        samples=samples, delay_grid=(0.0,), scale_grid=(1.0,), margin_samples=1
    )
    one, nominal = _timed(
        lambda: run_robustness(law, reference.parameters, req.final_time, options)
    )
    robust_options = RobustDesignOptions(samples=samples)
    seconds, outcome = _timed(lambda: robust_design(design.law, reference, req, robust_options))
    print(
        f"3. robust design of {design.law}, {samples} samples, p = 0.95: {seconds:.1f} s "
        f"(target 120 s), {len(outcome.steps)} designs: {outcome.status}, {outcome.message}"
    )
    for step in outcome.steps:
        run = "screened out" if step.report is None else f"lower bound {step.lower_bound:.3f}"
        print(
            f"   ρ = {step.share:.4g}: {step.early_failures} early failures "
            f"(bound at most {step.lower_bound_at_most:.3f}), {run}"
        )
    print(
        f"   baseline: one Monte-Carlo of the nominal design {one:.1f} s "
        f"(success {nominal.success_rate:.1%}) -> ratio {seconds / one:.2f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1000)
    parser.add_argument("--skip-fe", action="store_true")
    parser.add_argument("--skip-robust", action="store_true")
    args = parser.parse_args()
    print_load()
    case = read_toml(CASES / "web-case1.toml")
    req = case_requirements(case)
    solve_seconds, reference = _timed(lambda: reference_from_case(case, "web-case1.toml"))
    print(
        f"web case 1 solved in {solve_seconds:.1f} s (not timed below), J* = "
        f"{reference.objective:.8g}"
    )
    designs = design_benchmark(reference, req)
    modified = designs[FAMILIES.index("mk-modified")]
    if not args.skip_fe:
        fe_benchmark(reference, modified)
    if not args.skip_robust:
        robust_benchmark(reference, modified, req, args.samples)
    print_load()


if __name__ == "__main__":
    main()
