"""``workbench solve CASE.toml``: solve an optimal control case file and report the result."""

from __future__ import annotations

import json
import os
import sys
from contextlib import contextmanager
from pathlib import Path

import typer
from rich.console import Console

from solvers import BACKENDS
from workbench.commands.exits import exit_with, exits_on_error
from workbench.jobs.launch import DbOption, ForceOption, NoStoreOption, launch
from workbench.limits import DEFAULT_SOLVE_SECONDS
from workbench.ps.figures import solution_figure
from workbench.ps.solution import MeshIteration


@contextmanager
def native_output(quiet: bool = False):
    """Send file descriptor 1 (where IPOPT's and CasADi's C++ logs go) to stderr for the
    duration; ``quiet`` sends descriptors 1 and 2 (CVODES warnings too) to /dev/null instead."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in ((1, 2) if quiet else (1,))}
    target = os.open(os.devnull, os.O_WRONLY) if quiet else 2
    for fd in saved:
        os.dup2(target, fd)
    try:
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)
        if quiet:
            os.close(target)


def register(app: typer.Typer) -> None:
    @app.command("solve")
    @exits_on_error
    def solve_command(
        case: Path = typer.Argument(..., help="TOML case file"),
        solver: str = typer.Option("ipopt", help=f"NLP backend: {', '.join(BACKENDS)}"),
        mesh_tol: float | None = typer.Option(
            None, "--mesh-tol", help="mesh refinement tolerance (scaled re-integration error)"
        ),
        refine: bool = typer.Option(
            True, help="refine the mesh (--no-refine: solve the declared mesh)"
        ),
        as_json: bool = typer.Option(False, "--json", help="print one JSON object on stdout"),
        quiet: bool = typer.Option(False, help="no progress and no solver output on stderr"),
        max_seconds: float | None = typer.Option(
            None,
            "--max-seconds",
            help="wall-clock budget [s]; past it the solve ends not_converged "
            f"(default: the case's, else {DEFAULT_SOLVE_SECONDS:g})",
        ),
        plot: Path | None = typer.Option(
            None, help="write plotly figures (trajectories, costates, convergence) to FILE.html"
        ),
        db: DbOption = None,
        no_store: NoStoreOption = False,
        force: ForceOption = False,
    ) -> None:
        """Solve an optimal control case file (LGL pseudospectral, IPOPT by default)."""
        console = Console(stderr=True, quiet=quiet)

        def report(item: MeshIteration) -> None:
            console.print(
                f"mesh pass {item.iteration}: {item.segments} segments, {item.nodes} nodes, "
                f"objective {item.objective:.10g}, error {item.max_error:.2e}"
            )

        options = {"solver": solver, "mesh_tol": mesh_tol, "refine": refine}
        if max_seconds is not None:
            options["max_seconds"] = max_seconds
        with native_output(quiet):
            launched = launch(
                "solve",
                case,
                options,
                db=db,
                store=not no_store,
                force=force,
                need_objects=plot is not None,
                verbose=not quiet,
                mesh_report=report,
            )
        record = launched.record
        summary = record.payload["summary"]
        metrics = {"objective": float("nan"), "max_defect": float("nan"), **record.metrics}
        solution = launched.objects.get("solution")
        if plot is not None and solution is not None and solution.phases:
            units = launched.objects["case"].units
            solution_figure(solution, units).write_html(plot, include_plotlyjs=True)
            typer.echo(f"figures written to {plot}", err=True)
        if as_json:
            typer.echo(json.dumps({**summary, "run_id": record.run_id}))
        else:
            typer.echo(f"{summary['problem']}: {record.status} ({record.message})")
            for line in summary.get("diagnosis", []):
                typer.echo(f"  diagnosis: {line}")
            typer.echo(
                f"objective {metrics['objective']:.12g}, max defect {metrics['max_defect']:.2e}, "
                f"{metrics['iterations']:.0f} iterations, setup {metrics['setup_seconds']:.3f} s, "
                f"solve {metrics['solve_seconds']:.3f} s"
            )
            for phase in summary["phases"]:
                typer.echo(
                    f"  phase {phase['name']}: t in [{phase['t0']:.8g}, {phase['tf']:.8g}], "
                    f"{phase['segments']} segments, {phase['nodes']} nodes"
                )
        launched.finish()
        exit_with(record.success)
