"""The thesis's FE claims checked (issue 15, item 5): the three MK-type laws on ``fe-arms`` and
``fe-one-step``, FE and analytical model side by side (hub reversal, ω_min, ω(t_f)).

The laws carry the parameters the requirement-driven design finds for web case 1
(docs/requirements-design.md, "Measured"; tests/design checks them against a fresh design).
Both FE cases have case 1's ``[parameters]``, hence its requirements, so these are the designs
for their web.  The MK-law, for which no M̂ meets the requirements, keeps the case files'
M̂ = 3 kN m.  Run: ``.venv/bin/python -m workbench.spinweb.fe.claims``.
"""

from __future__ import annotations

import pandas as pd

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.decomposition import CASES

#: Law name -> ``--set`` edits: ``workbench design problems/cases/web-case1.toml --law NAME``.
LAWS = {
    "mk": {"law.torque_max": 3000.0},
    "mk-power": {"law.torque_max": 3905.88, "law.exponent": 3.31313},
    "mk-modified": {"law.torque_max": 3456.54, "law.omega_f": 0.933256},
}
CASE_FILES = ("fe-arms.toml", "fe-one-step.toml")


def load(case_file: str, law: str):
    """The FE case with ``law`` and its parameters from :data:`LAWS`."""
    return load_case(CASES / case_file, law_name=law, settings=LAWS[law])


def claim_row(case_file: str, law: str) -> dict:
    """FE and analytical figures of one case under one law."""
    case = load(case_file, law)
    fe = case.run()
    analytical = case.physics.run().to_dataframe()
    h = fe.history
    return {
        "case": case_file,
        "law": law,
        "fe_status": fe.status,
        "fe_reversal": bool(h.omega.min() < 0),
        "fe_omega_min": float(h.omega.min()),
        "fe_omega_final": float(h.omega.iloc[-1]),
        "fe_tip_radius_final": float(h.tip_radius.iloc[-1]),
        "analytical_reversal": bool(analytical.omega.min() < 0),
        "analytical_omega_min": float(analytical.omega.min()),
        "analytical_omega_final": float(analytical.omega.iloc[-1]),
    }


def main() -> None:
    rows = [claim_row(case_file, law) for case_file in CASE_FILES for law in LAWS]
    print(pd.DataFrame(rows).to_string(index=False, float_format="{:.3f}".format))


if __name__ == "__main__":
    main()
