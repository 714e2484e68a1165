"""Every result type follows workbench/results.py; records and exit statuses follow ``success``."""

import dataclasses
from typing import get_args

import numpy as np
import pandas as pd
import pytest

from solvers.base import NLPResult
from workbench.batch.runner import SweepReport
from workbench.commands.exits import exit_status
from workbench.errors import ExitStatus
from workbench.ps.elastic import ElasticReport
from workbench.ps.solution import Solution
from workbench.results import (
    Result,
    SimulationStatus,
    SolveStatus,
    Verdict,
)
from workbench.shells.assembly import ShellSolution
from workbench.shells.course import CourseResult
from workbench.sim.batch import BatchResult
from workbench.sim.result import SimulationResult
from workbench.spinweb.design.design_aid import DesignAdvice
from workbench.spinweb.design.designer import DesignResult
from workbench.spinweb.design.fe_correction import FECorrection
from workbench.spinweb.design.pipeline import FitOutcome
from workbench.spinweb.design.result import FitResult
from workbench.spinweb.design.robust_design import RobustDesign
from workbench.spinweb.design.robustness import RobustnessReport
from workbench.spinweb.design.validation import ValidationReport
from workbench.spinweb.fe.compare import Comparison
from workbench.spinweb.fe.simulate import FEResult
from workbench.spinweb.requirements import Verdicts
from workbench.spinweb.torque_requirements import RequirementCurve
from workbench.store.record import SUCCESS_STATUSES, RunRecord, record_builder, to_record

RESULT_TYPES = (
    NLPResult, Solution, ElasticReport, SimulationResult, BatchResult, FEResult, Comparison,
    FitResult, FitOutcome, ValidationReport, Verdicts, RobustnessReport, DesignAdvice,
    DesignResult, FECorrection, RobustDesign, RequirementCurve, SweepReport, CourseResult,
    ShellSolution,
)  # fmt: skip
METHODS = ("to_dataframe", "summary")


@pytest.mark.parametrize("result_type", RESULT_TYPES, ids=lambda t: t.__name__)
def test_every_result_type_has_the_protocol_members(result_type):
    fields = {f.name for f in dataclasses.fields(result_type)}
    for name in ("status", "success", "message"):
        assert name in fields or hasattr(result_type, name), name
    assert isinstance(result_type.success, property)
    for name in METHODS:
        assert name not in fields and callable(getattr(result_type, name)), name


def _simulation(status: str) -> SimulationResult:
    empty = np.array([])
    return SimulationResult(
        status, "m", "hub-coiled", "mk", empty, {"omega": empty, "alpha": empty},
        *[empty] * 8,
    )  # fmt: skip


def _solution(status: str) -> Solution:
    return Solution("p", status, "m", 1.0, 3, 0.0, 0.0, "ipopt", [])


def test_instances_satisfy_the_protocol_and_their_kind_success_rule():
    nan = float("nan")
    frame = pd.DataFrame({"status": ["ok"]})
    results = [
        (NLPResult("b", "optimal", "m", 0.0, 1, 0.0, 0.0, *[np.zeros(2)] * 3), True),
        (_solution("infeasible"), False),
        (ElasticReport("optimal", {"x": 0.1}), True),
        (_simulation("hub_reversed"), True),
        (_simulation("diverged"), False),
        (BatchResult("ok", "m", frame, 10), True),
        (Comparison("agree", "m", frame, None, 0.0, 0.0, 1.0, None), True),
        (Comparison("differ", "m", frame, None, 0.3, 0.0, 1.0, None), False),
        (RequirementCurve("incomplete", "m", frame), False),
        (DesignAdvice("no_robust_scale", "m", 1.0, None, None, 0.25, 0.95, frame), False),
        (SweepReport("s", "ok", "m", statuses={0: "optimal"}), True),
        (CourseResult("failed", "m"), False),
        (FitResult("ok", "m", "mk", "curve", {}, {}, {}, nan, nan, {}, 0), True),
    ]
    for result, success in results:
        assert isinstance(result, Result), type(result).__name__
        assert result.success is success, type(result).__name__
        assert isinstance(result.to_dataframe(), pd.DataFrame)
        assert isinstance(result.summary(), dict)


def test_record_success_matches_the_result_types_rules():
    for status in get_args(SolveStatus):
        record = RunRecord("solve", "c", {}, {}, status, "")
        assert record.success == _solution(status).success
    for status in get_args(SimulationStatus):
        record = RunRecord("simulate", "c", {}, {}, status, "")
        assert record.success == _simulation(status).success
    for kind in ("fit", "design", "robust", "fe"):
        for verdict in get_args(Verdict):
            assert RunRecord(kind, "c", {}, {}, verdict, "").success == (verdict == "pass")
    for kind in SUCCESS_STATUSES:
        assert not RunRecord(kind, "c", {}, {}, "error", "").success


def test_to_record_takes_status_and_message_then_the_builder_then_the_fields():
    class Probe(CourseResult):
        pass

    @record_builder(Probe)
    def probe_fields(result):
        return {"metrics": {"records": float(len(result.records))}, "payload": {"a": 1}}

    record = to_record(Probe("failed", "one solve failed"), "shells", "c", {}, {}, payload={})
    assert (record.status, record.message) == ("failed", "one solve failed")
    assert record.metrics == {"records": 0.0} and record.payload == {}
    assert not record.success


def test_exit_status_follows_success():
    assert exit_status(True) is ExitStatus.OK
    assert exit_status(False) is ExitStatus.FAILED
