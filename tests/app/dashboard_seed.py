"""Runs for the dashboard tests, computed by the workbench itself (no hard-coded results).

Every run is a real job (``workbench.jobs.run_job``) on a shipped case file or a small case
dict: simulations, Hager's solve, the FE web on a coarse mesh for two seconds, a curve fit of
the spool law to a simulated spool run, a small Monte-Carlo robustness study, and a design of
the modified MK-law to web case 1 on a cheap reference (a known MK power-law's closed loop).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from tests.small_studies import SMALL_ROBUSTNESS, SMALL_SAMPLES
from workbench.jobs import run_job
from workbench.store import RunRecord, open_store

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
CASES, BENCHMARKS = PROBLEMS / "cases", PROBLEMS / "benchmarks"


def case_data(name: str) -> dict:
    return tomllib.loads((CASES / f"{name}.toml").read_text())


def simulate_record(name: str) -> RunRecord:
    """The simulate job's record of a shipped physics case."""
    return run_job("simulate", case_data(name), {}, source=str(CASES / f"{name}.toml"))


def solve_record() -> RunRecord:
    """The solve job's record of Hager's problem (convergence table, costate, Hamiltonian)."""
    return run_job("solve", BENCHMARKS / "hager.toml", {})


#: The spool law that generates the fit's reference run; the curve fit recovers it (the export
#: test checks the exported table against it).
SPOOL_LAW = {"torque_max": 500.0, "release_time": 60.0, "ramp_time": 5.0}
SPOOL_CASE = {
    "case": {"name": "spool-demo"},
    "model": {"kind": "spool-coiled"},
    "law": {"name": "spool-hedgepeth", **SPOOL_LAW, "slow_rate": 0.3, "fast_rate": 1.5},
    "simulation": {"t_end": 400.0},
}
#: A small robustness study of web-mk's own MK-law (seconds instead of minutes).
ROBUST_OPTIONS = {"law": "mk", "samples": SMALL_SAMPLES, "robustness": SMALL_ROBUSTNESS}


def fit_record() -> RunRecord:
    """The fit job's record: the spool law fitted (curve mode) to a simulated spool run."""
    return run_job("fit", SPOOL_CASE, {"law": "spool", "mode": "curve"})


def robust_record() -> RunRecord:
    """The robust job's record of web-mk's MK-law: success rate, interval, margin curves."""
    return run_job("robust", case_data("web-mk"), ROBUST_OPTIONS, source=str(CASES / "web-mk.toml"))


def fe_record() -> RunRecord:
    """The fe job's record of fe-yoyo on a 10 m mesh for 2 s (a few seconds of FE)."""
    data = case_data("fe-yoyo")
    data["fe"].update(mesh_width=10.0, t_end=2.0, snapshots=8)
    return run_job("fe", data, {}, source=str(CASES / "fe-yoyo.toml"))


#: The known MK power-law whose closed loop on web case 1 is the design's reference (as in
#: tests/design/conftest.py): no OCP solve is needed.
REFERENCE_LAW = {"torque_max": 3000.0, "exponent": 1.5}
#: The case name of the stored stand-in solve that the "design to this case" action finds.
DESIGN_DEMO = "web-design-demo"


def nominal_reference(case_name: str):
    """REFERENCE_LAW's closed loop on web case 1 (0 to t_f) as a design reference."""
    from workbench.spinweb.cases import case_parameters
    from workbench.spinweb.design.families import family
    from workbench.spinweb.design.pipeline import nominal_reference as closed_loop

    parameters = case_parameters(case_data("web-case1"))
    law = family("mk-power").law_for(list(REFERENCE_LAW.values()), parameters)
    return closed_loop(law, parameters, case_name)


def design_record() -> RunRecord:
    """The design job's record of the modified MK-law on web case 1 (nominal reference)."""
    from workbench.jobs.design import execute

    source = str(CASES / "web-case1.toml")
    reference = nominal_reference("web-case1")
    return execute(case_data("web-case1"), source, {"law": "mk-modified"}, reference=reference)[0]


def stand_in_solve_record() -> RunRecord:
    """Web case 1 renamed DESIGN_DEMO, stored as an optimal solve whose phases are the nominal
    reference split at half time: what the design action reads as its reference (the phase
    frames "coil-off" and "straight"), so that launching a design needs no OCP solve."""
    data = case_data("web-case1")
    data["case"]["name"] = DESIGN_DEMO
    reference = nominal_reference(DESIGN_DEMO)
    frame = reference.dataframe()
    half = frame["t"] <= 0.5 * frame["t"].iloc[-1]
    return RunRecord(
        kind="solve",
        case_name=DESIGN_DEMO,
        case=data,
        options={},
        status="optimal",
        message="stand-in: the nominal MK power-law closed loop, not an OCP solution",
        metrics={"objective": float(reference.torque_squared_integral)},
        trajectories={"coil-off": frame[half], "straight": frame[~half]},
    )


def filler_record(index: int) -> RunRecord:
    """A small stored run (no trajectories) that fills the store to the size the issue asks."""
    kind = ("simulate", "solve", "fe")[index % 3]
    return RunRecord(
        kind=kind,
        case_name=f"filler-{index % 10}",
        case={"case": {"name": f"filler-{index % 10}"}},
        options={"index": index},
        status=("ok", "diverged")[index % 2],
        message=f"filler run {index}",
        metrics={"omega_min": 0.001 * index},
    )


def seed_store(url: str, filler_runs: int = 1000) -> dict[str, str]:
    """Fill the store at ``url`` with ``filler_runs`` small runs and the real runs above;
    {name: run id} of the real ones."""
    from workbench.store import open_store

    store = open_store(url)
    store.save_many([filler_record(index) for index in range(filler_runs)])
    ids = {
        "yoyo": store.save(simulate_record("yoyo")),
        "web-mk": store.save(simulate_record("web-mk")),
        "fe": store.save(fe_record()),
        "solve": store.save(solve_record()),
    }
    ids["fit"] = store.save(fit_record())
    ids["robust"] = store.save(robust_record())
    ids["design"] = store.save(design_record())
    ids["demo-solve"] = store.save(stand_in_solve_record())
    store.close()
    return ids


def load_run(url: str, run_id: str) -> RunRecord:
    """The run ``run_id`` as stored in the store at ``url`` (opened and closed here)."""
    store = open_store(url)
    try:
        return store.load(run_id)
    finally:
        store.close()
