"""``workbench shells obstacle-course``: the rotation-free shell study of paper 4."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.progress import Progress

from workbench.commands.exits import exit_with, exits_on_error
from workbench.errors import InputError
from workbench.jobs.launch import DbOption, ForceOption, NoStoreOption, launch
from workbench.shells.benchmarks import BENCHMARKS
from workbench.shells.elements import ELEMENTS

DEFAULT_DENSITIES = (4, 8, 16)  # as workbench.shells.course, imported lazily (numba, scipy)


def _split(values: list[str] | None, default) -> tuple[str, ...]:
    if not values:
        return tuple(default)
    return tuple(part.strip() for value in values for part in value.split(",") if part.strip())


def _densities(values: list[str] | None) -> tuple[int, ...]:
    texts = _split(values, [str(n) for n in DEFAULT_DENSITIES])
    try:
        return tuple(int(text) for text in texts)
    except ValueError:
        raise InputError(
            "--densities", f"{', '.join(texts)} are not integers", "use 4,8,16"
        ) from None


def register(app: typer.Typer) -> None:
    shells = typer.Typer(
        help="Rotation-free triangular shell elements (paper 4).", no_args_is_help=True
    )

    @shells.command("obstacle-course")
    @exits_on_error
    def obstacle_course(
        elements: list[str] = typer.Option(None, "--elements", help=f"of {', '.join(ELEMENTS)}"),
        benchmarks: list[str] = typer.Option(
            None, "--benchmarks", help=f"of {', '.join(BENCHMARKS)}"
        ),
        densities: list[str] = typer.Option(None, "--densities", help="even N, e.g. 4,8,16"),
        meshes: int = typer.Option(100, "--meshes", help="perturbed meshes per density"),
        fraction: float = typer.Option(0.2, "--fraction", help="node move / shortest edge"),
        seed: int = typer.Option(0, "--seed"),
        workers: int = typer.Option(1, "--workers", help="processes for benchmark densities"),
        unstructured: bool = typer.Option(False, "--gmsh", help="add one gmsh mesh per density"),
        as_json: bool = typer.Option(False, "--json", help="print records as JSON"),
        plot: Path = typer.Option(None, "--plot", help="write a plotly HTML figure"),
        db: DbOption = None,
        no_store: NoStoreOption = False,
        force: ForceOption = False,
    ) -> None:
        """Normalised displacements per benchmark, element and density, with perturbed-mesh
        means and 95 % intervals.  ``--json`` prints the records list; the run id goes to stderr."""
        from workbench.jobs.shells import course_result

        err = Console(stderr=True)
        chosen = dict(
            benchmarks=list(_split(benchmarks, BENCHMARKS)),
            elements=list(_split(elements, ELEMENTS)),
            densities=list(_densities(densities)),
            meshes=meshes,
            fraction=fraction,
            seed=seed,
            unstructured=unstructured,
            workers=workers,
        )
        steps = len(chosen["benchmarks"]) * len(chosen["densities"])
        with Progress(console=err, transient=True) as progress:
            task = progress.add_task("obstacle course", total=steps)
            launched = launch(
                "shells",
                {},
                chosen,
                db=db,
                store=not no_store,
                force=force,
                progress=lambda fraction, text: progress.update(
                    task, completed=fraction * steps, description=text
                ),
            )
        result = course_result(launched.record)
        if as_json:
            typer.echo(json.dumps(launched.record.payload["records"], indent=1))
        else:
            from workbench.shells.report import course_table

            Console().print(course_table(result))
            Console().print(
                f"{result.status}: {result.message}; {result.elements_assembled} elements, "
                f"assembly {result.assembly_rate:,.0f} el/s, solve {result.solve_rate:,.0f} el/s, "
                f"wall {result.wall_seconds:.1f} s"
            )
        if plot is not None:
            from workbench.shells.report import course_figure

            course_figure(result).write_html(plot)
            err.print(f"figure written to {plot}")
        launched.finish()
        exit_with(result.success)

    app.add_typer(shells, name="shells")
