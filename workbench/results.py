"""The one result convention: every result type has ``status``, ``success``, ``message``,
``to_dataframe()`` and ``summary()`` (as ``scipy.optimize.OptimizeResult`` has), and each kind's
status vocabulary is a ``Literal`` here.

Success rules, each kind's own:

- a solve (:class:`~solvers.base.NLPResult`, :class:`~workbench.ps.solution.Solution`, the
  elastic report): ``"optimal"``;
- a simulation (:class:`~workbench.sim.result.SimulationResult`, a lane batch): the run
  finished, i.e. it did not diverge; whether a recoil or a hub reversal is acceptable is the
  requirements' verdict;
- an FE run: ``"ok"``; a fit, a requirement curve, a sweep, a shell solve or course: ``"ok"``;
- a judged law (verdicts, validation, design, robustness, FE correction): ``"pass"``.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal, Protocol, runtime_checkable

import pandas as pd

#: An NLP or OCP solve (``solvers.base.STATUSES``).
SolveStatus = Literal["optimal", "infeasible", "not_converged", "error"]
#: A forward simulation, least to most severe (``workbench.sim.status.STATUSES``).
SimulationStatus = Literal["ok", "recoiled", "hub_reversed", "diverged"]
#: A finite-element run of the web (the kernel's STATUS_OK, STATUS_DIVERGED).
FEStatus = Literal["ok", "diverged"]
#: A law judged against requirements.
Verdict = Literal["pass", "fail"]
#: A fitted law: "failed" when the fit returned no finite parameters.
FitStatus = Literal["ok", "failed"]
#: A fit validated in closed loop: the verdict, or "failed" when the fit failed.
FitOutcomeStatus = Literal["pass", "fail", "failed"]
#: The design aid's torque recommendation.
AdviceStatus = Literal["ok", "no_robust_scale"]
#: A table of runs (a requirement curve, a sweep) where some points did not finish.
TableStatus = Literal["ok", "incomplete"]
#: One shell element solved on a batch of meshes.
ShellStatus = Literal["ok", "singular", "failed"]
#: The shell obstacle course: "ok" unless some solve failed.
CourseStatus = Literal["ok", "singular", "failed"]


@runtime_checkable
class Result(Protocol):
    """What every result offers its callers (the stored record, the CLI, the dashboard)."""

    @property
    def status(self) -> str: ...

    @property
    def success(self) -> bool: ...

    @property
    def message(self) -> str: ...

    def to_dataframe(self) -> pd.DataFrame: ...

    def summary(self) -> dict[str, Any]: ...


class StatusResult:
    """A result whose ``success`` is ``status == success_status`` (the kind's rule above)."""

    success_status: ClassVar[str] = "ok"

    @property
    def success(self) -> bool:
        return self.status == self.success_status


class TableResult(StatusResult):
    """A :class:`StatusResult` whose DataFrame is its ``table`` field."""

    def to_dataframe(self) -> pd.DataFrame:
        return self.table


def summary_of(result: Result, *names: str) -> dict[str, Any]:
    """``status``, ``message``, then the attributes ``names``: the start of a summary."""
    head = {"status": result.status, "message": result.message}
    return head | {name: getattr(result, name) for name in names}
