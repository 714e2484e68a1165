"""The main job (``workbench demo``, ``make demo``): from web case 1 to the control-law table.

1. Solve web case 1 (``problems/cases/web-case1.toml``: two-phase LGL, hp refinement).
2. Design the three MK-type laws (MK-law 4.1, MK power-law 4.2, modified MK-law 4.3) to the
   case's requirements on the analytical model (the design job: least ∫M² dt by default,
   confirmed by an event simulation); a family that cannot meet them is stored as failing, with
   its binding requirements.
3. Run each designed law on the finite-element web at its default mesh (``fe-arms.toml``),
   judged by the same requirements up to the FE run's end (the fe job).
4. Everything goes into the store (``workbench.db`` by default); the parameter table of the laws,
   with their verdicts and margins, is written to ``out/control_laws.csv`` and the FE validation
   to ``out/fe_validation.csv``.

Every step is a stored run with a key, so running the job again reuses what is stored (``force``
recomputes).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

import problems
from workbench.errors import InputError, StoreError
from workbench.jobs.launch import launch
from workbench.store import RunRecord

CASES = Path(problems.__file__).resolve().parent / "cases"
SOLVE_CASE = CASES / "web-case1.toml"
FE_CASE = CASES / "fe-arms.toml"
LAWS = ("mk", "mk-power", "mk-modified")
#: FE summary figures copied into the FE validation table.
FE_METRICS = ("omega_min", "omega_final")


@dataclass
class MainJobResult:
    """The runs of one main job and the files it wrote."""

    solve: RunRecord
    laws: list[RunRecord]
    fe_runs: list[RunRecord] = field(default_factory=list)
    reused: int = 0
    files: list[Path] = field(default_factory=list)

    @property
    def judged(self) -> list[RunRecord]:
        """The designs that produced a law (pass or fail), the ones the FE web runs."""
        return [law for law in self.laws if law.status in ("pass", "fail")]


def law_table(run: RunRecord) -> dict:
    """The ``[law]`` table of a designed or fitted law (fixed and free parameters)."""
    from workbench.spinweb.design.families import family

    payload = run.payload
    law_name = family(payload["law"]).law_name
    return {"name": law_name, **payload.get("fixed", {}), **payload["parameters"]}


def fe_case_with_law(run: RunRecord) -> dict:
    """``fe-arms.toml`` with its law replaced by the designed (or fitted) one."""
    from workbench.tomlfile import read_toml

    data = read_toml(FE_CASE)
    data["law"] = law_table(run)
    data["case"] = {**data.get("case", {}), "name": f"fe-arms/{run.payload['law']}"}
    return data


def run_main_job(
    db: str | None = None,
    out_dir: Path = Path("out"),
    objective: str = "effort",
    fe: bool = True,
    force: bool = False,
    tell: Callable[[str], None] = lambda text: None,
) -> MainJobResult:
    """Steps 1–4 of the module docstring; ``tell`` gets one line per step."""
    from workbench.spinweb.design.table import table_from_records, write_table

    reused = 0

    def step(text: str, kind: str, case, options: dict, **extra) -> RunRecord:
        """Tell, launch (or reuse) one stored run, and count the reuses."""
        nonlocal reused
        tell(text)
        launched = launch(kind, case, options, db=db, force=force, **extra)
        if launched.store_error:
            raise StoreError("--db", f"cannot store the {kind} run: {launched.store_error}")
        reused += int(launched.reused)
        return launched.record

    solve = step(f"solving {SOLVE_CASE.name} (LGL, hp refinement)", "solve", SOLVE_CASE, {})
    if solve.status != "optimal":
        raise InputError("web-case1", f"the optimum was not found ({solve.message})")
    laws = [
        step(
            f"designing the {law} law to the requirements ({objective})",
            "design",
            SOLVE_CASE,
            {"law": law, "objective": objective, "solve_run_id": solve.run_id},
        )
        for law in LAWS
    ]
    result = MainJobResult(solve, laws)
    if fe:
        result.fe_runs = [
            step(
                f"running the {law.payload['law']} law on the FE web ({FE_CASE.name})",
                "fe",
                fe_case_with_law(law),
                {},
                source=str(FE_CASE),
            )
            for law in result.judged
        ]
    result.reused = reused
    out_dir.mkdir(parents=True, exist_ok=True)
    laws_file = write_table(table_from_records(laws), out_dir / "control_laws.csv", "csv")
    result.files.append(laws_file)
    if result.fe_runs:
        fe_file = out_dir / "fe_validation.csv"
        fe_table(result).to_csv(fe_file, index=False)
        result.files.append(fe_file)
    return result


def failing_requirements(record: RunRecord) -> str:
    """The failing measured requirements of a judged run, ";"-joined."""
    verdicts = record.payload.get("verdicts", {})
    return ";".join(n for n, v in verdicts.items() if v.get("measured", True) and not v["pass"])


def fe_table(result: MainJobResult) -> pd.DataFrame:
    """One row per designed law: its FE run's status, verdict (failing requirements) and
    figures, and the run ids."""
    rows = []
    for law, run in zip(result.judged, result.fe_runs, strict=True):
        row = {"law": law.payload["law"], "status": run.status}
        row.update(verdict=run.payload.get("verdict", ""), failing=failing_requirements(run))
        row.update({name: run.metrics.get(name, float("nan")) for name in FE_METRICS})
        row.update({"fe_run_id": run.run_id, "law_run_id": law.run_id})
        rows.append(row)
    return pd.DataFrame(rows)
