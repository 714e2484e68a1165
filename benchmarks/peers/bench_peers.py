"""Peer benchmark (issue 4): web case 1 by our pipeline, dymos and pyomo.dae, in one run.

Ours: ``workbench.ps.solve.solve`` with hp refinement from the first mesh and with the solver
settings of ``web-case1.toml`` (the full pipeline: guess simulation, every mesh pass).  Its final
objective is the reference.  Each peer then climbs a ladder of fixed meshes until its objective
is within its accuracy of ours (``ACCURACY``: 2e-5 for pyomo.dae, which settles 1.1e-5 above
the optimum and never reaches 1e-5; 1e-5 for dymos; ``--accuracy`` overrides both); the first
mesh that gets there is the one it needed, and its wall time (guess, model build,
discretisation, solve; imports excluded) is compared with ours.  Every solve runs in its own
process under ``--timeout`` seconds (``--dymos-timeout`` for dymos, long enough to finish).

    .venv/bin/python benchmarks/peers/bench_peers.py            # everything (an hour or more)
    .venv/bin/python benchmarks/peers/bench_peers.py --tools ours,pyomo.dae --timeout 120

Targets (issues 4, 20): ours ≥ 10x faster than dymos and ≥ 3x faster than pyomo.dae at those
accuracies.  Progress goes to stderr, the table to stdout.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from web_case1 import RunResult, relative_difference

HERE = Path(__file__).resolve()
#: Mesh ladders: (coil-off elements, straight elements, points/order) from coarse to fine.
PYOMO_LADDER = [(16, 96, 3), (32, 192, 3), (32, 192, 5), (64, 192, 5), (32, 192, 7), (64, 384, 7)]
DYMOS_LADDER = [(16, 96, 3), (32, 192, 3), (32, 192, 5), (64, 192, 5), (64, 384, 5)]
#: ScipyOptimizeDriver (SLSQP, dense) is only tried on the coarsest grid: it needs minutes there.
SLSQP_LADDER = [(4, 12, 3)]
TARGETS = {"dymos": 10.0, "pyomo.dae": 3.0}
ACCURACY = {"dymos": 1e-5, "pyomo.dae": 2e-5}
TOOLS = ("ours", "pyomo.dae", "dymos radau", "dymos gauss-lobatto", "dymos slsqp")
#: Our refinement tolerance on the scaled re-integration error when ours is asked for a peer's
#: accuracy (its ``objective_tol`` is then that accuracy); the reference run keeps the case's 1e-6.
LOOSE_MESH_TOL = 1e-4

console = Console(stderr=True)
app = typer.Typer(add_completion=False)


def _ours(accuracy: float | None = None) -> dict:
    """Our pipeline; adds the mesh passes with their cumulative wall time.  With ``accuracy``,
    asked for that accuracy instead of the case's: ``mesh_tol`` = :data:`LOOSE_MESH_TOL` and
    ``objective_tol`` = ``accuracy`` (the pipeline stops once a pass changes J by less)."""
    from dataclasses import replace

    from web_case1 import case1, our_options

    from workbench.ps.solve import solve

    start = time.perf_counter()
    passes = []

    def progress(item) -> None:
        passes.append(
            {"nodes": item.nodes, "objective": item.objective, "at": time.perf_counter() - start}
        )
        console.print(
            f"    ours pass {item.iteration}: {item.nodes} nodes, J = {item.objective:.9g}"
        )

    case = case1()  # loaded once: the guess simulation is part of the timing, as for the peers
    problem = case.problem
    options = our_options(case)
    if accuracy is not None:
        options = replace(options, mesh_tol=LOOSE_MESH_TOL, objective_tol=accuracy)
    solution = solve(problem, options, progress=progress)
    seconds = time.perf_counter() - start
    coil = solution.phases[0]
    result = RunResult(
        tool="ours",
        mesh=f"hp refinement, final {sum(p.mesh.segments for p in solution.phases)} segments",
        nodes=sum(p.mesh.total_nodes for p in solution.phases),
        status=solution.status,
        message=solution.message,
        objective=solution.objective,
        switch_time=coil.tf,
        seconds=seconds,
        iterations=solution.iterations,
    ).to_dict()
    result["passes"] = passes
    return result


def _worker(tool: str, spec: tuple[int, int, int]) -> dict:
    if tool == "ours":
        return _ours()
    if tool.startswith("ours at "):
        return _ours(float(tool.removeprefix("ours at ")))
    first, second, points = spec
    if tool == "pyomo.dae":
        import pyomo_dae_web

        return pyomo_dae_web.run((first, second), points).to_dict()
    import dymos_web

    transcription, driver = {
        "dymos radau": ("radau", "ipopt"),
        "dymos gauss-lobatto": ("gauss-lobatto", "ipopt"),
        "dymos slsqp": ("radau", "slsqp"),
    }[tool]
    return dymos_web.run(transcription, (first, second), points, driver).to_dict()


def _launch(tool: str, spec: tuple[int, int, int], timeout: float) -> dict:
    """One solve in a fresh process; a timeout or crash becomes a result with that status."""
    command = [sys.executable, str(HERE), "--worker", tool, "--spec", ",".join(map(str, spec))]
    start = time.perf_counter()
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return _failure(
            tool, spec, "timeout", f"killed after {timeout:g} s", time.perf_counter() - start
        )
    lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
    if done.returncode != 0 or not lines:
        tail = (done.stderr.strip().splitlines() or ["no output"])[-1]
        return _failure(tool, spec, "error", tail, time.perf_counter() - start)
    sys.stderr.write(done.stderr if tool == "ours" else "")
    return json.loads(lines[-1])


def _failure(tool: str, spec, status: str, message: str, seconds: float) -> dict:
    mesh = "x".join(map(str, spec))
    return RunResult(tool, mesh, 0, status, message, float("nan"), float("nan"), seconds).to_dict()


def _print_table(rows: list[dict], reference: float, ours_seconds: float) -> None:
    header = (
        f"{'tool':<28} {'mesh':<40} {'nodes':>6} {'status':<14} {'objective':>16} "
        f"{'rel diff':>9} {'wall s':>8} {'peer/ours':>9}"
    )
    print(header)
    print("-" * len(header))
    for row in rows:
        difference = relative_difference(row["objective"], reference)
        print(
            f"{row['tool']:<28} {row['mesh'][:40]:<40} {row['nodes']:>6} {row['status'][:14]:<14} "
            f"{row['objective']:>16.9g} {difference:>9.2e} {row['seconds']:>8.1f} "
            f"{row['seconds'] / ours_seconds:>9.1f}"
        )


@app.command()
def main(
    tools: Annotated[str, typer.Option(help="comma-separated subset of: " + ", ".join(TOOLS))] = (
        ",".join(TOOLS)
    ),
    timeout: Annotated[float, typer.Option(help="seconds allowed per solve")] = 240.0,
    dymos_timeout: Annotated[float, typer.Option(help="seconds per dymos solve")] = 3600.0,
    accuracy: Annotated[
        float | None, typer.Option(help="relative objective gap to ours (default ACCURACY)")
    ] = None,
    worker: Annotated[str | None, typer.Option(hidden=True)] = None,
    spec: Annotated[str, typer.Option(hidden=True)] = "0,0,0",
) -> None:
    if worker is not None:
        parsed = tuple(int(v) for v in spec.split(","))
        print(json.dumps(_worker(worker, parsed)))
        return
    chosen = [t.strip() for t in tools.split(",") if t.strip()]
    unknown = sorted(set(chosen) - set(TOOLS))
    if unknown:
        raise typer.BadParameter(
            f"unknown tool(s) {unknown}; use {', '.join(TOOLS)}", param_hint="--tools"
        )
    console.print("[bold]ours[/bold]: hp refinement (reference and baseline)")
    ours = _launch("ours", (0, 0, 0), max(timeout, 600.0))
    if ours["status"] in ("timeout", "error"):
        console.print(f"ours failed: {ours['message']}")
        raise typer.Exit(1)
    reference, ours_seconds = ours["objective"], ours["seconds"]
    rows = [ours]
    needed: dict[str, dict | None] = {}
    last_rows: dict[str, dict] = {}
    ladders = {
        "pyomo.dae": PYOMO_LADDER,
        "dymos radau": DYMOS_LADDER,
        "dymos gauss-lobatto": DYMOS_LADDER,
        "dymos slsqp": SLSQP_LADDER,
    }
    family = {tool: "dymos" if tool.startswith("dymos") else tool for tool in TOOLS}
    within = {tool: accuracy or ACCURACY.get(family[tool], 1e-5) for tool in TOOLS}
    for tool in (t for t in chosen if t != "ours"):
        needed[tool] = None
        allowed = dymos_timeout if family[tool] == "dymos" else timeout
        for step in ladders[tool]:
            console.print(f"[bold]{tool}[/bold] {step} ...")
            row = _launch(tool, step, allowed)
            rows.append(row)
            last_rows[tool] = row
            difference = relative_difference(row["objective"], reference)
            console.print(
                f"    {row['status']}: J = {row['objective']:.9g} (rel {difference:.2e}), "
                f"{row['seconds']:.1f} s"
            )
            if row["status"] == "optimal" and difference <= within[tool]:
                needed[tool] = row
                break
            if row["status"] == "timeout":
                break  # finer meshes take longer still
    ours_at = _ours_at_levels(sorted({within[tool] for tool in needed}), reference, timeout)
    rows.extend(ours_at.values())
    print(f"\nweb case 1, reference J = {reference:.9g} N^2 m^2 s (ours, {ours['status']})")
    _print_table(rows, reference, ours_seconds)
    print(f"\nours: {ours_seconds:.1f} s for the whole pipeline ({len(ours['passes'])} passes)")
    for level, row in ours_at.items():
        print(
            f"ours asked for {level:g} (mesh_tol {LOOSE_MESH_TOL:g}, objective_tol {level:g}): "
            f"{row['seconds']:.1f} s, {len(row['passes'])} passes, "
            f"rel {relative_difference(row['objective'], reference):.2e}"
        )
    print("\npeer time / ours, each at the peer's accuracy:")
    for tool, row in needed.items():
        _print_verdict(tool, row, last_rows[tool], within[tool], TARGETS[family[tool]],
                       ours_at.get(within[tool]), ours_seconds)  # fmt: skip


def _ours_at_levels(levels: list[float], reference: float, timeout: float) -> dict[float, dict]:
    """Ours asked for each peer accuracy; kept only where its J is within it of the reference."""
    found = {}
    for level in levels:
        console.print(f"[bold]ours[/bold] asked for {level:g} ...")
        row = _launch(f"ours at {level!r}", (0, 0, 0), max(timeout, 600.0))
        difference = relative_difference(row["objective"], reference)
        console.print(f"    {row['status']}: rel {difference:.2e}, {row['seconds']:.1f} s")
        if row["status"] == "optimal" and difference <= level:
            found[level] = row
    return found


def _print_verdict(tool, row, last, level, target, ours_at, ours_seconds) -> None:
    """One peer's ratio: against ours asked for the peer's accuracy when that run got there,
    else against our whole pipeline; a timeout gives a bound."""
    baseline, against = (
        (ours_at["seconds"], f"ours at {level:g}") if ours_at else (ours_seconds, "ours, 1e-6")
    )
    if row is None:
        if last["status"] == "timeout":
            bound = last["seconds"] / baseline
            verdict = "met" if bound >= target else "undecided"
            print(
                f"  {tool:<22} not within {level:g} before its timeout ({last['mesh']}): "
                f"ratio to {against} > {bound:.1f} (target {target:g}x: {verdict})"
            )
        else:
            print(f"  {tool:<22} never within {level:g} on its ladder (see table)")
        return
    ratio = row["seconds"] / baseline
    verdict = "met" if ratio >= target else "NOT met"
    print(
        f"  {tool:<22} within {level:g}: {row['mesh']} ({row['nodes']} nodes): "
        f"{row['seconds']:.1f} s; {against} {baseline:.1f} s; ratio {ratio:.1f} "
        f"(target {target:g}x: {verdict}); to our whole 1e-6 pipeline "
        f"{row['seconds'] / ours_seconds:.1f}"
    )


if __name__ == "__main__":
    app()
