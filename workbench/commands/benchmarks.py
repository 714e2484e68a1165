"""``workbench benchmarks``: the benchmark optimal control problems against their references.

Solves every problem of ``problems/benchmarks`` with mesh refinement and prints each computed
optimum beside its published reference value (docs/references.md §4).
"""

from __future__ import annotations

import time
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

import problems
from workbench.commands.exits import exit_with
from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solve import solve
from workbench.spinweb.case import load_case

BENCHMARK_DIR = Path(problems.__file__).resolve().parent / "benchmarks"


def benchmark_table() -> tuple[Table, bool]:
    """Solve each benchmark; the table and whether every one met its reference tolerance."""
    table = Table(title="Benchmark optimal control problems (REFERENCES §4)")
    for column in (
        "problem",
        "status",
        "objective",
        "reference",
        "error",
        "reference_tol",
        "segments",
        "nodes",
        "seconds",
    ):
        table.add_column(column, justify="left" if column in {"problem", "status"} else "right")
    all_ok = True
    for path in sorted(BENCHMARK_DIR.glob("*.toml")):
        case = load_case(path)
        problem, spec = case.problem, case.spec
        start = time.perf_counter()
        solution = solve(problem, SolveOptions(**spec.solver.options()))
        seconds = time.perf_counter() - start
        reference = spec.reference
        error = reference.error(solution.objective)
        ok = solution.success and error <= reference.reference_tol
        all_ok &= ok
        table.add_row(
            problem.name,
            solution.status if ok else f"[red]{solution.status}[/red]",
            f"{solution.objective:.10g}",
            f"{reference.objective:.10g}",
            f"{error:.1e}",
            f"{reference.reference_tol:.0e}" + (" abs" if reference.absolute else " rel"),
            str(sum(p.mesh.segments for p in solution.phases)),
            str(sum(p.mesh.total_nodes for p in solution.phases)),
            f"{seconds:.2f}",
        )
    return table, all_ok


def register(app: typer.Typer) -> None:
    @app.command("benchmarks")
    def benchmarks_command() -> None:
        """Solve the benchmark problems and compare them with their published optima."""
        console = Console(width=150)
        with console.status("solving the benchmark problems with mesh refinement ..."):
            table, all_ok = benchmark_table()
        console.print(table)
        exit_with(all_ok)
