"""The one NLP walk (workbench/ps/nlp_walk.py): its labelled blocks are the transcription's g, f.

The CasADi NLP and the Pyomo model (solvers/pyomo_model.py) are the same blocks, row for row.
"""

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from workbench.ocp.model import Problem
from workbench.ps.casadi_algebra import CasadiAlgebra
from workbench.ps.transcription import Transcription
from workbench.spinweb.case import load_case
from workbench.tomlfile import read_toml

BENCHMARKS = Path(__file__).resolve().parents[2] / "problems" / "benchmarks"


def two_phase_lander() -> Problem:
    problem = load_case(BENCHMARKS / "moon_lander_two_phase.toml").problem
    return problem.validate()


def hager_with_a_path_constraint() -> Problem:
    """Hager's problem (a Lagrange cost) with the path constraint x + u <= 2 (Eq. 3.60)."""
    data = read_toml(BENCHMARKS / "hager.toml")
    data["phase"][0]["path"] = [{"expr": "x + u", "upper": 2.0, "name": "x plus u"}]
    problem = load_case(data, "hager with a path constraint").problem
    return problem.validate()


def blocks_of(tr: Transcription) -> list:
    return list(tr.walk(CasadiAlgebra(ca.MX.sym("z", tr.nz))))


def test_two_phases_and_linkages_give_blocks_in_the_order_of_g():
    tr = Transcription(two_phase_lander())
    blocks = blocks_of(tr)
    links = [("boundary", f"link coast->burn: {name}") for name in ("h", "v", "m", "t")]
    assert [(block.kind, block.label) for block in blocks] == [
        ("defects", "coast: defects"),
        ("duration", "coast: duration"),
        ("defects", "burn: defects"),
        ("duration", "burn: duration"),
        ("cost", "Mayer term"),
        *links,
    ]
    rows = [block for block in blocks if block.kind != "cost"]
    assert [label for label, _ in tr.g_blocks] == [block.label for block in rows]
    sizes = [block.expr.numel() for block in rows]
    assert sizes == [3 * 7, 1, 3 * 15, 1, 1, 1, 1, 1]  # 3 states x N rows per segment
    assert [s.stop - s.start for _, s in tr.g_blocks] == sizes
    assert [layout.defect_rows for layout in tr.layouts] == [slice(0, 21), slice(22, 67)]
    np.testing.assert_array_equal(tr.lbg, np.repeat([b.lower for b in rows], sizes))
    np.testing.assert_array_equal(tr.ubg, np.repeat([b.upper for b in rows], sizes))


def test_path_rows_at_every_node_and_the_lagrange_quadrature():
    tr = Transcription(hager_with_a_path_constraint())
    blocks = blocks_of(tr)
    assert [(block.kind, block.label) for block in blocks] == [
        ("defects", "main: defects"),
        ("path", "main: x plus u"),
        ("cost", "main: Lagrange term"),
    ]
    path = blocks[1]
    layout = tr.layouts[0]
    assert path.expr.numel() == layout.mesh.total_nodes
    assert (path.lower, path.upper) == (-np.inf, 2.0)
    z = 0.3 * np.sin(np.arange(tr.nz) + 1.0)
    values = tr.to_values(z)
    x, u = values[layout.x_index[0]], values[layout.u_index[0]]
    rows = np.asarray(ca.Function("g", [tr.z_symbol], [tr.g])(z)).ravel()
    np.testing.assert_allclose(rows[tr.g_blocks[1][1]], x + u, rtol=1e-14)
    quadrature = layout.geometry.node_weight @ (0.5 * (u**2 + 2 * x**2))  # Eq. 3.59, t in [0, 1]
    objective = float(ca.Function("f", [tr.z_symbol], [tr.f])(z))
    assert objective == pytest.approx(quadrature, rel=1e-14)


@pytest.mark.backends
@pytest.mark.parametrize("problem", [two_phase_lander, hager_with_a_path_constraint])
def test_pyomo_algebra_gives_the_same_blocks_and_rows(problem):
    import pyomo.environ as pyo

    from solvers.pyomo_model import PyomoAlgebra

    tr = Transcription(problem())
    z = 0.3 * np.sin(np.arange(tr.nz) + 1.0)
    model = pyo.ConcreteModel()
    model.z = pyo.Var(range(tr.nz), initialize=dict(enumerate(z)))
    g = ca.Function("g", [tr.z_symbol], [tr.g])
    expected = np.asarray(g(z)).ravel()
    rows = iter(range(len(expected)))
    for ours, theirs in zip(blocks_of(tr), tr.walk(PyomoAlgebra(model)), strict=True):
        assert (theirs.kind, theirs.label, theirs.phase) == (ours.kind, ours.label, ours.phase)
        assert (theirs.lower, theirs.upper) == (ours.lower, ours.upper)
        if ours.kind == "cost":
            continue
        assert len(theirs.expr) == ours.expr.numel()
        block = [expected[next(rows)] for _ in theirs.expr]
        np.testing.assert_allclose(
            [pyo.value(e) for e in theirs.expr], block, rtol=1e-13, atol=1e-15
        )
