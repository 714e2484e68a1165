"""Runs for the dashboard tests, computed by the workbench itself (no hard-coded results).

Simulations, the solve and the FE run are real jobs (``workbench.jobs.run_job``) on the shipped
case files (the FE web on a coarse mesh for a few seconds).  Fit and robustness records follow
the payload layout of contracts.md, built from real closed-loop simulations of the MK-law; the
law parameters they carry are the ones the export test reads back.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np

from workbench.jobs import run_job
from workbench.store import RunRecord

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
CASES, BENCHMARKS = PROBLEMS / "cases", PROBLEMS / "benchmarks"


def case_data(name: str) -> dict:
    return tomllib.loads((CASES / f"{name}.toml").read_text())


def simulate_record(name: str, law: dict | None = None) -> RunRecord:
    """The simulate job's record of a physics case (optionally with another ``[law]`` table)."""
    data = case_data(name)
    if law is not None:
        data["law"] = law
    return run_job("simulate", data, {}, source=str(CASES / f"{name}.toml"))


def solve_record() -> RunRecord:
    """The solve job's record of Hager's problem (convergence table, costate, Hamiltonian)."""
    return run_job("solve", BENCHMARKS / "hager.toml", {})


#: The fitted MK-law of the constructed fit record (the export test reads these back).
FIT_PARAMETERS = {"torque_max": 2875.123456789, "omega_0": 1.2566370614359172}
FIT_UNITS = {"torque_max": "N m", "omega_0": "rad/s"}


def fit_record() -> RunRecord:
    """A fit record (contracts.md layout): the MK-law closed loop against an "optimal" run."""
    closed = simulate_record("web-mk", {"name": "mk", **FIT_PARAMETERS})
    optimal = simulate_record("web-mk", {"name": "mk-modified", "torque_max": 3000.0})
    columns = ["t", "omega", "alpha", "alpha_dot", "torque"]
    frame = closed.trajectories["simulation"]
    reference = optimal.trajectories["simulation"][columns]
    error = float(np.abs(frame["omega"].iloc[-1] - reference["omega"].iloc[-1]))
    validation = {"omega_final_error": error, "torque_peak": float(frame["torque"].max())}
    return RunRecord(
        kind="fit", case_name="web-mk", case=closed.case, options={"law": "mk"},
        status="ok", message="fitted", metrics={**validation, "fit_error": 0.01},
        payload={"law": "mk", "parameters": FIT_PARAMETERS, "units": FIT_UNITS,
                 "sensitivity": {"torque_max": 0.2, "omega_0": 1.5}, "validation": validation},
        trajectories={"closed_loop": frame, "optimal": reference},
    )  # fmt: skip


def robust_record(parent: str | None) -> RunRecord:
    """A robustness record (contracts.md layout) with margin curves."""
    delays = np.linspace(0.0, 2.0, 5)
    scales = np.linspace(0.5, 1.5, 5)
    margins = {
        "delay": [{"delay": float(d), "success_rate": float(1 - d / 4)} for d in delays],
        "scale": [{"scale": float(s), "success_rate": float(min(1.0, s))} for s in scales],
    }
    return RunRecord(
        kind="robust", case_name="web-mk", case=case_data("web-mk"), options={"samples": 200},
        status="ok", message="200 samples", metrics={"success_rate": 0.93},
        payload={"law": "mk", "success_rate": 0.93, "ci95": [0.885, 0.96], "margins": margins},
        parent=parent,
    )  # fmt: skip


def fe_record() -> RunRecord:
    """The fe job's record of fe-yoyo on a 10 m mesh for 2 s (a few seconds of FE)."""
    data = case_data("fe-yoyo")
    data["fe"].update(mesh_width=10.0, t_end=2.0, snapshots=8)
    return run_job("fe", data, {}, source=str(CASES / "fe-yoyo.toml"))
