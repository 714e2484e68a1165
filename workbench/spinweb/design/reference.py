"""The trajectory a law is fitted to: an optimal solution (or a simulated run) as arrays.

Built from a :class:`~workbench.ps.solution.Solution` of a web OCP case, from a stored solve
:class:`~workbench.store.RunRecord` (trajectories "coil-off" and "straight"), or
from a :class:`~workbench.sim.result.SimulationResult` (e.g. a spool run when no spool optimum
exists).  Phase boundaries appear once; times are strictly increasing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.spinweb.cases import case_parameters
from workbench.spinweb.parameters import WebParameters

#: Columns of the "optimal" trajectory of a fit record (:func:`.pipeline.fit_record`).
HUB_STATES = ("omega", "alpha", "alpha_dot")
SPOOL_STATES = ("omega", "phi", "phi_dot", "L", "L_dot")


@dataclass
class ReferenceTrajectory:
    """t [s], states by name, torque M [N m] on one time axis, plus the web it belongs to.

    ``model`` is "hub-coiled" or "spool-coiled"; ``source`` says what the trajectory is
    ("optimal" or "simulated"); ``fixed`` holds law parameters that are not fitted (spool rates).
    """

    model: str
    t: np.ndarray
    states: dict[str, np.ndarray]
    torque: np.ndarray
    parameters: WebParameters
    case_name: str = ""
    source: str = "optimal"
    objective: float | None = None
    run_id: str | None = None
    fixed: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        order = np.argsort(self.t, kind="stable")
        t = np.asarray(self.t, float)[order]
        keep = np.concatenate([[True], np.diff(t) > 0])
        self.t = t[keep]
        self.states = {k: np.asarray(v, float)[order][keep] for k, v in self.states.items()}
        self.torque = np.asarray(self.torque, float)[order][keep]
        if self.t.size < 3 or not np.all(np.isfinite(self.torque)):
            raise InputError("trajectory", "needs at least 3 finite samples of t, states, torque")
        if self.objective is None:
            self.objective = self.torque_squared_integral

    @property
    def final_time(self) -> float:
        return float(self.t[-1])

    @property
    def omega(self) -> np.ndarray:
        return self.states["omega"]

    @property
    def torque_squared_integral(self) -> float:
        """∫ M² dt by the trapezoidal rule (the cost of cases 1 and 2, Eq. 3.44)."""
        return float(np.trapezoid(self.torque**2, self.t))

    def at(self, times: np.ndarray) -> dict[str, np.ndarray]:
        """States and torque interpolated linearly at ``times`` (ends held)."""
        out = {name: np.interp(times, self.t, values) for name, values in self.states.items()}
        out["torque"] = np.interp(times, self.t, self.torque)
        return out

    def dataframe(self) -> pd.DataFrame:
        """Columns t, the states, torque (the fit record's "optimal" trajectory)."""
        return pd.DataFrame({"t": self.t, **self.states, "torque": self.torque})


def _torque_column(frame: pd.DataFrame) -> str:
    for name in ("torque", "M"):
        if name in frame:
            return name
    raise InputError("trajectory", "no torque column (expected 'torque' or 'M')")


def from_frames(
    frames: Sequence[pd.DataFrame], parameters: WebParameters, **info: Any
) -> ReferenceTrajectory:
    """Join phase frames (columns t, the states, torque or M) into one trajectory.

    Frames with L and L_dot are spool-coiled runs; their fixed spool rates, unless given in
    ``fixed``, are estimated from the pay-out (see :func:`spool_rates`).
    """
    joined = pd.concat([f.assign(torque=f[_torque_column(f)]) for f in frames], ignore_index=True)
    spool = "L_dot" in joined
    model, names = ("spool-coiled", SPOOL_STATES) if spool else ("hub-coiled", HUB_STATES)
    missing = [name for name in ("t", *names) if name not in joined]
    if missing:
        raise InputError("trajectory", f"missing column {missing[0]!r}")
    states = {name: joined[name].to_numpy() for name in names}
    t = joined["t"].to_numpy()
    if spool and not info.get("fixed"):
        info["fixed"] = spool_rates(t, states["L"], states["L_dot"])
    return ReferenceTrajectory(model, t, states, joined["torque"].to_numpy(), parameters, **info)


def spool_rates(t: np.ndarray, length: np.ndarray, length_rate: np.ndarray) -> dict[str, float]:
    """Pay-out rates of the spool law read off a pay-out L(t) (an assumption, stated):
    slow_rate = the mean rate until half the travel, fast_rate = the peak rate, rate_gain 1/s."""
    half = length[0] + 0.5 * (length[-1] - length[0])
    index = max(int(np.argmax(length >= half)), 1)
    slow = (length[index] - length[0]) / (t[index] - t[0])
    return {"slow_rate": float(slow), "fast_rate": float(np.max(length_rate)), "rate_gain": 1.0}


def from_solution(
    solution: Any, parameters: WebParameters, case_name: str = ""
) -> ReferenceTrajectory:
    """An optimal solution (web: phases "coil-off", "straight"; spool: "deploy") as reference."""
    if not solution.phases:
        raise InputError("solution", f"has no phases ({solution.status}: {solution.message})")
    frames = [phase.dataframe() for phase in solution.phases]
    return from_frames(frames, parameters, case_name=case_name, objective=solution.objective)


def from_record(record: Any) -> ReferenceTrajectory:
    """A stored solve RunRecord (trajectories "coil-off" and "straight", or "deploy" for a spool
    case; metrics "objective"); a ``calibrate_from_fe`` path in its case resolves against the
    working directory (the record keeps the case, not its folder)."""
    if record.kind != "solve":
        raise InputError(
            f"run {record.run_id}", f"is a {record.kind!r} run", "give the id of a solve run"
        )
    if not record.success:
        raise InputError(
            f"run {record.run_id}",
            f"status {record.status!r}: {record.message}",
            "fit to an optimal solution",
        )
    names = ("deploy",) if "deploy" in record.trajectories else ("coil-off", "straight")
    frames = [record.trajectories[name] for name in names]
    return from_frames(
        frames,
        case_parameters(record.case),
        case_name=record.case_name,
        objective=record.metrics.get("objective"),
        run_id=record.run_id,
    )


def from_simulation(
    result: Any, parameters: WebParameters, case_name: str = "", fixed: Mapping[str, float] = ()
) -> ReferenceTrajectory:
    """A simulated run (e.g. the spool law) as reference; ``source`` is "simulated"."""
    model = "spool-coiled" if "L_dot" in result.states else "hub-coiled"
    return ReferenceTrajectory(
        model,
        result.t,
        dict(result.states),
        result.torque,
        parameters,
        case_name=case_name,
        source="simulated",
        fixed=dict(fixed),
    )
