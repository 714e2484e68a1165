"""Thesis Fig. 4.4 by optimal control against the MK-law (issue 19, item 6): reads the stored
runs of ``problems/sweeps/requirements.toml``, prints the least peak torque and peak power per
t_f and the MK-law table, and writes both curves in one figure.

    .venv/bin/workbench batch problems/sweeps/requirements.toml --db sqlite:///req.db
    .venv/bin/python benchmarks/fig_requirements.py sqlite:///req.db requirements.html
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

from workbench.batch.runner import sweep_runs
from workbench.batch.sweep import load_sweep
from workbench.spinweb.optimal_requirements import comparison_figure, optimal_requirements
from workbench.spinweb.parameters import WebParameters
from workbench.spinweb.torque_requirements import requirement_curve
from workbench.store.store import open_store

SWEEP = Path(__file__).resolve().parents[1] / "problems" / "sweeps" / "requirements.toml"
#: ω₀ of the MK-law curve (each sets one arm deployment time), as in docs/physics.md.
RATES = (0.4, 0.8, 1.2, 1.6, 2.0)


def stored_points(url: str) -> pd.DataFrame:
    """The sweep's points with each stored run's status and metrics."""
    store = open_store(url)
    rows = []
    for _, point in sweep_runs(load_sweep(SWEEP), store).iterrows():
        record = store.load(point["run_id"]) if point["run_id"] else None
        status = record.status if record is not None else "missing"
        rows.append({**point.to_dict(), "status": status, **(record.metrics if record else {})})
    return pd.DataFrame(rows)


def main(url: str, out: str) -> None:
    optimal = optimal_requirements(stored_points(url))
    print(optimal.to_string(index=False))
    mk = requirement_curve(WebParameters(), RATES)
    print(mk.table.to_string(index=False))
    comparison_figure(optimal, mk).write_html(out)
    print(f"figure written to {out}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
