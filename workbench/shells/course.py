"""The shell obstacle course of paper 4: convergence (Fig. 4.8) and perturbed-mesh statistics
(Fig. 4.9) for every benchmark, element and mesh density.

For each density the structured mesh gives ``normalised``; ``meshes`` seeded perturbations of its
interior nodes give the mean and the interval holding the central 95 % of the normalised
displacements (2.5 and 97.5 percentiles, ``ci95_low`` / ``ci95_high``); optionally one gmsh mesh
of the same size gives ``unstructured``.  Perturbed meshes of one density share the topology and
are solved as one block-diagonal system per element, in chunks of about ``CHUNK_ELEMENTS``.
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.results import CourseStatus, StatusResult, summary_of
from workbench.shells.assembly import ShellBatch
from workbench.shells.benchmarks import BENCHMARKS
from workbench.shells.elements import ELEMENTS, shell_element
from workbench.shells.mesh import perturbed_parameters

CHUNK_ELEMENTS = 60_000
DEFAULT_DENSITIES = (4, 8, 16)


@dataclass(frozen=True)
class CourseRecord:
    """One benchmark, element and density."""

    benchmark: str
    element: str
    density: int
    elements: int
    normalised: float
    mean: float
    ci95_low: float
    ci95_high: float
    unstructured: float
    status: str


@dataclass
class CourseResult(StatusResult):
    """All records plus the work done: ``status`` "ok" unless some solve failed."""

    status: CourseStatus
    message: str
    records: list[CourseRecord] = field(default_factory=list)
    elements_assembled: int = 0
    assembly_seconds: float = 0.0
    solve_seconds: float = 0.0
    wall_seconds: float = 0.0

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame([asdict(r) for r in self.records])

    def summary(self) -> dict:
        return {
            **summary_of(self),
            "records": len(self.records),
            "elements_assembled": self.elements_assembled,
            "assembly_rate": self.assembly_rate,
            "solve_rate": self.solve_rate,
            "wall_seconds": self.wall_seconds,
        }

    @property
    def assembly_rate(self) -> float:
        """Elements assembled per second of assembly (operators and sparse scatter)."""
        return self.elements_assembled / max(self.assembly_seconds, 1e-12)

    @property
    def solve_rate(self) -> float:
        """Elements per second of sparse factorisation and solve."""
        return self.elements_assembled / max(self.solve_seconds, 1e-12)


def _check(benchmarks, elements, densities, meshes):
    for name in benchmarks:
        if name not in BENCHMARKS:
            raise InputError(
                "--benchmarks", f"unknown benchmark {name!r}", f"use {', '.join(BENCHMARKS)}"
            )
    for name in elements:
        shell_element(name)
    if not densities or any(int(n) < 2 or int(n) % 2 for n in densities):
        raise InputError("--densities", f"{densities} must be even integers >= 2", "use 4,8,16")
    if meshes < 0:
        raise InputError("--meshes", f"{meshes} < 0", "use 0 (structured only) or e.g. 100")


@dataclass
class _Work:
    """Records and counters of one benchmark density (what a worker process returns)."""

    records: list[CourseRecord] = field(default_factory=list)
    elements_assembled: int = 0
    assembly_seconds: float = 0.0
    solve_seconds: float = 0.0
    status: CourseStatus = "ok"
    message: str = "all solves succeeded"


def _course_density(name, density, elements, meshes, fraction, seed, unstructured) -> _Work:
    """Structured, perturbed and (optionally) gmsh solves of one benchmark density."""
    work = _Work()

    def run(batch: ShellBatch, element: str) -> np.ndarray:
        solution = batch.solve(element)
        work.elements_assembled += len(batch.stacked.triangles)
        work.assembly_seconds += solution.assembly_seconds
        work.solve_seconds += solution.solve_seconds
        if not solution.success:
            work.status, work.message = solution.status, f"{name}: {solution.message}"
        return np.where(solution.success, solution.normalised, np.nan)

    problem = BENCHMARKS[name](density)
    mesh = problem.mesh
    structured = ShellBatch(problem)
    work.assembly_seconds += structured.setup_seconds
    values = {e: run(structured, e)[0] for e in elements}
    perturbed = {e: [] for e in elements}
    if meshes:
        params = perturbed_parameters(mesh, meshes, fraction, seed + density)
        chunk = max(1, CHUNK_ELEMENTS // mesh.n_elements)
        for first in range(0, meshes, chunk):
            batch = ShellBatch(problem, mesh.surface(params[first : first + chunk]))
            work.assembly_seconds += batch.setup_seconds
            for e in elements:
                perturbed[e].append(run(batch, e))
    gmsh_values = {e: np.nan for e in elements}
    if unstructured:
        from workbench.shells.unstructured import gmsh_problem

        free_mesh = ShellBatch(gmsh_problem(problem, density, seed))
        gmsh_values = {e: run(free_mesh, e)[0] for e in elements}
    for e in elements:
        sample = np.concatenate(perturbed[e]) if meshes else np.array([np.nan])
        low, high = np.percentile(sample, [2.5, 97.5]) if meshes else (np.nan, np.nan)
        status = "ok" if np.isfinite(values[e]) else "failed"
        work.records.append(
            CourseRecord(
                name,
                e,
                density,
                mesh.n_elements,
                float(values[e]),
                float(np.mean(sample)),
                float(low),
                float(high),
                float(gmsh_values[e]),
                status,
            )
        )
    return work


def run_obstacle_course(
    benchmarks=tuple(BENCHMARKS),
    elements=ELEMENTS,
    densities=DEFAULT_DENSITIES,
    meshes: int = 100,
    fraction: float = 0.2,
    seed: int = 0,
    unstructured: bool = False,
    workers: int = 1,
    progress=None,
) -> CourseResult:
    """Run the course; ``workers > 1`` spreads benchmark densities over processes, and
    ``progress(text)`` is called as each benchmark density finishes."""
    _check(benchmarks, elements, densities, meshes)
    start = time.perf_counter()
    tasks = [
        (name, int(n), tuple(elements), meshes, fraction, seed, unstructured)
        for name in benchmarks
        for n in densities
    ]
    works: dict[int, _Work] = {}
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(_course_density, *task): k for k, task in enumerate(tasks)}
            for future in as_completed(futures):
                k = futures[future]
                works[k] = future.result()
                if progress is not None:
                    progress(f"{tasks[k][0]} N={tasks[k][1]}")
    else:
        for k, task in enumerate(tasks):
            works[k] = _course_density(*task)
            if progress is not None:
                progress(f"{task[0]} N={task[1]}")
    result = CourseResult("ok", "all solves succeeded")
    for k in range(len(tasks)):
        work = works[k]
        result.records += work.records
        result.elements_assembled += work.elements_assembled
        result.assembly_seconds += work.assembly_seconds
        result.solve_seconds += work.solve_seconds
        if work.status != "ok":
            result.status, result.message = work.status, work.message
    result.wall_seconds = time.perf_counter() - start
    return result
