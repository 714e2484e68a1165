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
from workbench.ps.figures import solution_figure
from workbench.ps.solution import MeshIteration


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
        quiet: bool = typer.Option(False, help="no progress on stderr"),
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

        with stdout_to_stderr():
            launched = launch(
                "solve",
                case,
                {"solver": solver, "mesh_tol": mesh_tol, "refine": refine},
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
