"""``workbench solve CASE.toml``: solve an optimal control case file and report the result."""

from __future__ import annotations

import json
import math
import os
import sys
from contextlib import contextmanager
from pathlib import Path

import typer
from rich.console import Console

from problems.spinweb.ocp_case import is_web_ocp, load_web_ocp
from solvers import BACKENDS
from workbench.errors import InputError
from workbench.ocp.casefile import load_case_data, read_toml
from workbench.ps.figures import solution_figure
from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solution import MeshIteration
from workbench.ps.solve import solve

EXIT_CODES = {"optimal": 0, "infeasible": 1, "not_converged": 1, "error": 1}


@contextmanager
def stdout_to_stderr():
    """Send file descriptor 1 (where IPOPT's C++ log goes) to stderr for the duration."""
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def _clean(value):
    """JSON-safe: NaN/inf become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def register(app: typer.Typer) -> None:
    @app.command("solve")
    def solve_command(
        case: Path = typer.Argument(..., help="TOML case file"),
        solver: str = typer.Option("ipopt", help=f"NLP backend: {', '.join(BACKENDS)}"),
        tol: float | None = typer.Option(
            None, help="mesh refinement tolerance (scaled state error)"
        ),
        refine: bool = typer.Option(
            True, help="refine the mesh (--no-refine: solve the declared mesh)"
        ),
        as_json: bool = typer.Option(False, "--json", help="print one JSON object on stdout"),
        quiet: bool = typer.Option(False, help="no progress on stderr"),
        plot: Path | None = typer.Option(
            None, help="write plotly figures (trajectories, costates, convergence) to FILE.html"
        ),
    ) -> None:
        """Solve an optimal control case file (LGL pseudospectral, IPOPT by default)."""
        try:
            if solver not in BACKENDS:
                raise InputError(
                    "--solver", f"unknown solver '{solver}'", f"choose one of {', '.join(BACKENDS)}"
                )
            data = read_toml(case)
            if is_web_ocp(data):
                web_case = load_web_ocp(data, str(case))
                problem, solver_spec, extra = web_case.problem, web_case.solver, web_case.summary
                units = web_case.units
            else:
                problem, spec = load_case_data(data, str(case))
                solver_spec, extra, units = spec.solver, None, None
            settings = solver_spec.options()
            settings.update(solver=solver, refine=refine, verbose=not quiet)
            if tol is not None:
                settings["mesh_tol"] = tol
            options = SolveOptions(**settings)
            console = Console(stderr=True, quiet=quiet)

            def report(item: MeshIteration) -> None:
                console.print(
                    f"mesh pass {item.iteration}: {item.segments} segments, {item.nodes} nodes, "
                    f"objective {item.objective:.10g}, error {item.max_error:.2e}"
                )

            with stdout_to_stderr():
                solution = solve(problem, options, progress=report)
        except InputError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(2) from None
        summary = solution.summary()
        if extra is not None and solution.phases:
            summary.update(extra(solution))
        if plot is not None and solution.phases:
            solution_figure(solution, units).write_html(plot, include_plotlyjs=True)
            typer.echo(f"figures written to {plot}", err=True)
        if as_json:
            typer.echo(json.dumps(_clean(summary)))
        else:
            typer.echo(f"{solution.problem}: {solution.status} ({solution.message})")
            typer.echo(
                f"objective {solution.objective:.12g}, max defect {solution.max_defect:.2e}, "
                f"{solution.iterations} iterations, setup {solution.setup_seconds:.3f} s, "
                f"solve {solution.solve_seconds:.3f} s"
            )
            for phase in summary["phases"]:
                typer.echo(
                    f"  phase {phase['name']}: t in [{phase['t0']:.8g}, {phase['tf']:.8g}], "
                    f"{phase['segments']} segments, {phase['nodes']} nodes"
                )
        raise typer.Exit(EXIT_CODES.get(solution.status, 1))
