"""The analytical–FE gap taken apart (issue 15, item 2): the consistency case
(problems/cases/fe-consistency.toml) with one real-web effect switched on at a time, then the
real web (fe-arms.toml), each beside the analytical model under the same law.

Each step is one ``workbench fe CASE --set ... --compare`` run, stored like any FE run (the
dashboard's Web page shows it beside the analytical model); the table adds the run's energy
balance (:mod:`.energy`) read back from the stored history.

Run: ``.venv/bin/python -m workbench.spinweb.fe.decomposition [FIGURE.html] [--db URL]
[--t-end T]`` prints the table (docs/fe-validation.md) and writes one plotly figure of ω(t),
the analytical curve included.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import plotly.graph_objects as go

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.energy import EnergyBalance, energy_balance
from workbench.spinweb.fe.material import DENSITY, YOUNGS_MODULUS
from workbench.store import open_store

CASES = Path(__file__).resolve().parents[3] / "problems" / "cases"
#: The default web's cable EA [N]: the 122 kg web on 8200 m of 2.5 m Zylon bars (fe-arms.toml).
WEB_CABLE_STIFFNESS = YOUNGS_MODULUS * 122.0 / (DENSITY * 8200.0)
#: The analytical model calibrated from the real web's mesh (:mod:`.calibration`).
CALIBRATED = {"model.calibrate_from_fe": "fe-arms.toml"}
#: The ``workbench fe`` command line, run with this interpreter.
WORKBENCH = [sys.executable, "-c", "from workbench.cli import main; main()"]


def consistency_arm_area(case) -> float:
    """A = m_w/(ρ n L_max) of the consistency arms (:mod:`.arms`) [m²]."""
    p = case.physics.parameters
    return p.web_mass / (case.fe.density * p.arms * p.max_length_value)


def flexible_arms_modulus(case) -> float:
    """E that gives the consistency arms the web's cable EA."""
    return WEB_CABLE_STIFFNESS / consistency_arm_area(case)


def stiff_web_modulus(case) -> float:
    """E that gives the real web's cables the consistency arms' EA (45× the web cable's), so
    that the star opens as a linkage of nearly inextensible bars."""
    arm_stiffness = case.fe.youngs_modulus * consistency_arm_area(case)
    return YOUNGS_MODULUS * arm_stiffness / WEB_CABLE_STIFFNESS


@dataclass(frozen=True)
class Step:
    """One row: a case file and the ``--set`` edits that switch an effect on."""

    label: str
    case: str
    settings: dict


def steps() -> list[Step]:
    """The rows, consistency case first, the real web last."""
    consistency = load_case(CASES / "fe-consistency.toml")
    flexible = {"fe.youngs_modulus": flexible_arms_modulus(consistency), "fe.mesh_width": 2.5}
    folded = {"fe.folding": "folded-arms", "fe.mesh_width": 2.5}
    stiff = {"fe.youngs_modulus": stiff_web_modulus(consistency)}
    opening = {**stiff, "fe.contact": False}
    return [
        Step("consistency case", "fe-consistency.toml", {}),
        Step("(a) real folding geometry and inertia", "fe-consistency.toml", folded),
        Step("(b) flexible arms (web cable EA, 2.5 m bars)", "fe-consistency.toml", flexible),
        Step("(c) star free to open (a + the star, stiff cables)", "fe-arms.toml", opening),
        Step("(d) hub contact with sticking", "fe-consistency.toml", {"fe.contact": True}),
        Step("a + b + c: the real web without sticking", "fe-arms.toml", {"fe.contact": False}),
        Step("a + c + d: the real web with stiff cables", "fe-arms.toml", stiff),
        Step("all: the real web (fe-arms)", "fe-arms.toml", {}),
        Step("all, analytical J₀, a(L), b(L) from the FE mesh", "fe-arms.toml", CALIBRATED),
    ]


@dataclass(frozen=True)
class Row:
    """The stored run of one step: its summary figures, histories and energy balance."""

    step: Step
    run_id: str
    summary: dict
    history: pd.DataFrame
    analytical: pd.DataFrame
    energy: EnergyBalance


def fe_command(step: Step, db: str, figure: Path, t_end: float | None) -> list[str]:
    """The ``workbench fe`` command of a step (stores the run in ``db``)."""
    edits = [f"--set={key}={value}" for key, value in step.settings.items()]
    end = [] if t_end is None else ["--t-end", str(t_end)]
    command = [*WORKBENCH, "fe", str(CASES / step.case), *edits, *end]
    return [*command, "--compare", str(figure), "--json", "--db", db, "--force"]


def run_step(step: Step, db: str, t_end: float | None = None) -> Row:
    """Run and store a step with ``workbench fe`` (its progress on stderr), read it back."""
    with tempfile.TemporaryDirectory() as folder:
        command = fe_command(step, db, Path(folder) / "compare.html", t_end)
        done = subprocess.run(command, stdout=subprocess.PIPE, text=True, check=False)
    if done.returncode not in (0, 1):  # 1: the run fails a requirement of the case
        raise RuntimeError(f"{' '.join(command)} exited with {done.returncode}")
    summary = json.loads(done.stdout.strip().splitlines()[-1])
    store = open_store(db)
    try:
        record = store.load(summary["run_id"])
    finally:
        store.close()
    history = record.trajectories["history"]
    return Row(
        step,
        summary["run_id"],
        summary,
        history,
        record.trajectories["analytical"],
        energy_balance(history),
    )


def table(rows: list[Row]) -> pd.DataFrame:
    """One line per step: ω_min, ω(t_f) (FE and analytical), largest |Δω|/ω₀, switch times, H
    and the energy balance."""
    names = (
        "omega_min",
        "omega_final",
        "analytical_max_omega_difference",
        "analytical_omega_final",
        "fe_switch_time",
        "analytical_switch_time",
        "angular_momentum_error",
    )
    frame = pd.DataFrame([{k: r.summary[k] for k in names} for r in rows])
    energy = pd.DataFrame([r.energy.figures() for r in rows])
    steps_ = pd.DataFrame({"step": [r.step.label for r in rows]})
    runs = pd.DataFrame({"run_id": [r.run_id[:8] for r in rows]})
    return pd.concat([steps_, frame, energy, runs], axis=1)


def figure(rows: list[Row]) -> go.Figure:
    """ω(t) of every step's FE run and of the analytical model (the first step's, and the
    calibrated one's)."""
    fig = go.Figure()
    first = rows[0].analytical
    fig.add_trace(go.Scatter(x=first.t, y=first.omega, name="analytical", line={"dash": "dash"}))
    for r in rows:
        if r.step.settings == CALIBRATED:
            a, name = r.analytical, "analytical, calibrated from the FE mesh"
            fig.add_trace(go.Scatter(x=a.t, y=a.omega, name=name, line={"dash": "dot"}))
        else:
            fig.add_trace(go.Scatter(x=r.history.t, y=r.history.omega, name=r.step.label))
    fig.update_layout(
        title="Analytical model vs FE web, one effect at a time",
        xaxis_title="t [s]",
        yaxis_title="ω [rad/s]",
    )
    return fig


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", nargs="?", help="write the ω(t) figure here (HTML)")
    default_db = os.environ.get("WORKBENCH_DB", "sqlite:///workbench.db")
    parser.add_argument("--db", default=default_db, help="store URL (as workbench fe's --db)")
    parser.add_argument("--t-end", type=float, help="simulated time (default: the cases')")
    args = parser.parse_args(argv)
    rows = []
    for number, step in enumerate(steps(), 1):
        print(f"step {number} of {len(steps())}: {step.label}", file=sys.stderr, flush=True)
        rows.append(run_step(step, args.db, args.t_end))
    with pd.option_context("display.width", 250, "display.max_columns", 30):
        print(table(rows).to_string(index=False, float_format="{:.4g}".format))
    if args.figure:
        figure(rows).write_html(args.figure)


if __name__ == "__main__":
    main()
