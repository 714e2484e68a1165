"""The shells job: the rotation-free shell obstacle course (paper 4); no case file, only options.

Options: benchmarks, elements, densities, meshes, fraction, seed, unstructured, workers (as the
``workbench shells obstacle-course`` flags).  The records table is the "records" trajectory.
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from workbench.shells.course import CourseResult
from workbench.store import RunRecord, record_builder, to_record
from workbench.store.keys import json_safe

from .common import checked_options

NAME = "obstacle-course"
JSON_FIELDS = ("benchmark", "element", "density", "normalised", "mean", "ci95_low", "ci95_high")


def defaults() -> dict[str, Any]:
    from workbench.shells.benchmarks import BENCHMARKS
    from workbench.shells.course import DEFAULT_DENSITIES
    from workbench.shells.elements import ELEMENTS

    return {
        "benchmarks": list(BENCHMARKS),
        "elements": list(ELEMENTS),
        "densities": list(DEFAULT_DENSITIES),
        "meshes": 100,
        "fraction": 0.2,
        "seed": 0,
        "unstructured": False,
        "workers": 1,
    }


@record_builder(CourseResult)
def course_fields(result: CourseResult) -> dict[str, Any]:
    """Metrics: elements and rates; payload: the records' JSON fields; the records table."""
    records = [{k: v for k, v in asdict(r).items() if k in JSON_FIELDS} for r in result.records]
    return {
        "metrics": {
            "elements_assembled": float(result.elements_assembled),
            "assembly_rate": float(result.assembly_rate),
            "solve_rate": float(result.solve_rate),
            "wall_seconds": float(result.wall_seconds),
        },
        "payload": {"records": json_safe(records)},
        "trajectories": {"records": result.to_dataframe()},
        "timings": {
            "assembly": result.assembly_seconds,
            "solve": result.solve_seconds,
            "wall": result.wall_seconds,
        },
    }


def execute(
    case: dict, source: str, options: dict, progress=None
) -> tuple[RunRecord, dict[str, Any]]:
    from workbench.shells.course import run_obstacle_course

    settings = checked_options(options, defaults(), "shells")
    steps = max(len(settings["benchmarks"]) * len(settings["densities"]), 1)
    done = []

    def advance(text: str) -> None:
        done.append(text)
        if progress is not None:
            progress(len(done) / steps, text)

    result = run_obstacle_course(
        benchmarks=tuple(settings["benchmarks"]),
        elements=tuple(settings["elements"]),
        densities=tuple(int(n) for n in settings["densities"]),
        meshes=settings["meshes"],
        fraction=settings["fraction"],
        seed=settings["seed"],
        unstructured=settings["unstructured"],
        workers=settings["workers"],
        progress=advance,
    )
    return to_record(result, "shells", NAME, case, options), {"result": result}


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]


def course_result(record: RunRecord):
    """The :class:`~workbench.shells.course.CourseResult` of a (stored) shells record."""
    from workbench.shells.course import CourseRecord

    frame = record.trajectories["records"]
    rows = [CourseRecord(**row) for row in frame.to_dict(orient="records")] if len(frame) else []
    return CourseResult(
        status=record.status,
        message=record.message,
        records=rows,
        elements_assembled=int(record.metrics["elements_assembled"]),
        assembly_seconds=record.timings["assembly"],
        solve_seconds=record.timings["solve"],
        wall_seconds=record.timings["wall"],
    )
