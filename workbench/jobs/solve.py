"""The solve job: an optimal-control case (a web OCP case or a generic/benchmark case file).

Options: ``solver`` (NLP backend), ``mesh_tol`` (mesh tolerance, None = the case's), ``refine``,
``max_seconds`` (wall-clock budget, None = the case's or
:data:`~workbench.limits.DEFAULT_SOLVE_SECONDS`; a solve past it ends ``not_converged``).
A warm start passes ``previous=`` a neighbouring :class:`~workbench.ps.solution.Solution`.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

from workbench.errors import InputError, input_error_from
from workbench.store import RunRecord, to_record
from workbench.store.keys import json_safe

from .common import checked_options, scalar_metrics

OPTIONS = {"solver": "ipopt", "mesh_tol": None, "refine": True, "max_seconds": None}
#: One line of help per option (units in brackets), as the dashboard's Run page shows it.
OPTION_HELP = {
    "solver": "NLP backend (the solver registry)",
    "mesh_tol": "mesh tolerance [relative error]; blank: the case's [solver] value",
    "refine": "refine the mesh until the tolerance holds",
    "max_seconds": "wall-clock budget [s]; blank: the case's, else the default",
}
#: The value type of an option whose default is None (a blank form field leaves the default).
BLANK_TYPES = {"mesh_tol": float, "max_seconds": float}
#: The options that override the case's [solver] table, validated by its model (SolverSpec).
SOLVER_OVERRIDES = ("mesh_tol", "max_seconds")
METRICS = ("objective", "iterations", "solve_seconds", "setup_seconds", "max_defect")


def load(case: dict, source: str):
    """The case as an :class:`~workbench.spinweb.case.OCPCase` (InputError for other kinds)."""
    from workbench.spinweb.case import OCP_KINDS, load_case

    return load_case(case, source, kinds=OCP_KINDS)


def option_choices() -> dict[str, tuple[str, ...]]:
    """The options with a closed set of values: the solver registry's backends."""
    from solvers import BACKENDS

    return {"solver": tuple(BACKENDS)}


def check_solver(name: str) -> None:
    from solvers import BACKENDS

    if name not in BACKENDS:
        raise InputError(
            "--solver", f"unknown solver '{name}'", f"choose one of {', '.join(BACKENDS)}"
        )


def solve_options(loaded, settings: dict, verbose: bool):
    from pydantic import ValidationError

    from workbench.ocp.casefile import SolverSpec
    from workbench.ps.mesh_solve import SolveOptions

    overrides = {k: settings[k] for k in SOLVER_OVERRIDES if settings[k] is not None}
    try:
        overrides = SolverSpec(**overrides).options()
    except ValidationError as error:
        raise input_error_from(error, "solve options", "give a finite number > 0") from None
    values = {**loaded.solver.options(), **overrides}
    values.update(solver=settings["solver"], refine=bool(settings["refine"]), verbose=verbose)
    return SolveOptions(**values)


def execute(
    case: dict,
    source: str,
    options: dict,
    progress=None,
    previous=None,
    verbose: bool = False,
    mesh_report=None,
) -> tuple[RunRecord, dict[str, Any]]:
    """Solve with mesh refinement; ``mesh_report(MeshIteration)`` sees each mesh pass, and so
    does ``progress`` (:func:`~workbench.ps.refine.mesh_progress`).

    Metrics: objective, iterations, solve/setup seconds, max_defect, hamiltonian_variation and,
    for web cases, switch_time, torque_peak, omega_min; one trajectory per phase.
    """
    from workbench.ps.refine import mesh_progress

    settings = checked_options(options, OPTIONS, "solve")
    check_solver(settings["solver"])
    start = time.perf_counter()
    loaded = load(case, source)
    solver_options = solve_options(loaded, settings, verbose)
    if previous is not None:  # a sweep neighbour: start on its final mesh from its solution
        solver_options = replace(solver_options, mesh_from_previous=True)
    load_seconds = time.perf_counter() - start

    tell = mesh_progress(progress, solver_options.max_mesh_iterations) if progress else None

    def report(item) -> None:
        if mesh_report is not None:
            mesh_report(item)
        if tell is not None:
            tell(item)

    solution = loaded.solve(solver_options, report, previous=previous)
    if progress is not None:
        progress(1.0, f"solved: {solution.status}")
    summary = solution.summary()
    if solution.phases:
        summary.update(loaded.summary(solution))
    summary = json_safe(summary)
    metrics = scalar_metrics({k: summary[k] for k in METRICS})
    metrics["hamiltonian_variation"] = float(solution.hamiltonian_variation())
    metrics.update(scalar_metrics(summary, skip=set(metrics) | {"omega_min_bound"}))
    record = to_record(
        solution,
        "solve",
        loaded.name,
        case,
        options,
        metrics=metrics,
        payload={"summary": summary, "convergence": summary["convergence"]},
        trajectories={phase.name: phase.dataframe() for phase in solution.phases},
        timings={
            "load": load_seconds,
            "setup": solution.setup_seconds,
            "solve": solution.solve_seconds,
        },
    )
    return record, {"solution": solution, "case": loaded}


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]
