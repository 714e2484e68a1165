"""The consistency case (issue 15, item 1): the FE arms built to the analytical model's
assumptions (problems/cases/fe-consistency.toml, workbench/spinweb/fe/arms.py)."""

from pathlib import Path

import numpy as np
import pytest

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.arms import arm_chain_masses
from workbench.spinweb.fe.compare import compare
from workbench.spinweb.fe.kernel import ATTACHED, CONTACT, FREE

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"
CASE = CASES / "fe-consistency.toml"
POINT_MASS = CASES / "fe-consistency-point-mass.toml"


@pytest.fixture(scope="module")
def case():
    return load_case(CASE)


def test_arms_have_the_analytical_inertia_and_geometry(case):
    """J₀ = J_hub + a(L_max) r² (docs/references.md §2) for the coiled web; the coiled nodes on
    the hub circle, roots attached, the uncoiled start free along the tangent out to L₀; bars
    of L_max / count each, none stretched; H(0) of the two models equal."""
    model, p = case.model(), case.physics.parameters
    constants = p.constants()
    assert model.coiled_inertia() == pytest.approx(constants.fully_coiled_inertia(np), rel=1e-12)
    radius = np.hypot(model.positions[:, 0], model.positions[:, 1])
    on_hub = model.kind != FREE
    assert np.allclose(radius[on_hub], p.hub_radius, rtol=1e-12)
    offset = np.sqrt(radius[~on_hub] ** 2 - p.hub_radius**2)  # distance along the tangent
    assert offset[model.kind[~on_hub] == FREE].max() == pytest.approx(p.initial_length, abs=1e-3)
    assert model.uncoiled_start_inertia == pytest.approx(
        float(np.sum(model.mass[~on_hub] * offset**2)), rel=1e-9
    )
    assert np.count_nonzero(model.kind == ATTACHED) == p.arms
    assert np.all(np.isin(model.tip_nodes, np.flatnonzero(model.kind == FREE)))
    assert np.count_nonzero(model.kind == CONTACT) == model.n_nodes - p.arms - np.sum(~on_hub)
    assert model.rest_length.sum() == pytest.approx(p.arms * p.max_length_value, rel=1e-12)
    chord = np.linalg.norm(np.diff(model.positions[model.bars], axis=1)[:, 0], axis=1)
    assert np.allclose(chord, model.rest_length, rtol=1e-12)  # unstretched at the start
    analytical_h0 = case.physics.run().to_dataframe().angular_momentum.iloc[0]
    assert model.initial_angular_momentum() == pytest.approx(analytical_h0, rel=1e-5)


def test_arm_masses_give_a_and_b_of_the_star_pattern(case):
    """The uncoiled part of length L (the last k elements of each arm, the tip first) has
    a(L) = m_c + m_w L²/L_max² and b(L) = L (m_c + m_w L²/(3 L_max²)) (Eqs. 3.21–3.22)."""
    p = case.physics.parameters
    constants, length, count = p.constants(), p.max_length_value, 45
    element = arm_chain_masses(length, p.web_mass, p.arms, count)[::-1]  # tip first
    edges = np.linspace(0.0, length, count + 1)  # distance σ from the tip
    lo, hi = edges[:-1], edges[1:]
    centroid = 2.0 / 3.0 * (hi**3 - lo**3) / (hi**2 - lo**2)  # of μ ∝ σ on [lo, hi]
    for k in (1, 10, 30, count):
        deployed = edges[k]
        a = p.corner_mass + p.arms * element[:k].sum()
        b = deployed * p.corner_mass + p.arms * np.sum(element[:k] * (deployed - centroid[:k]))
        assert a == pytest.approx(constants.a(deployed, np), rel=1e-12)
        assert b == pytest.approx(constants.b(deployed, np), rel=1e-12)


def run_both(loaded):
    """The FE run of a consistency case, its analytical run and their comparison; checks that
    the FE run finished and kept H to 1e-6."""
    result = loaded.run()
    analytical = loaded.physics.run()
    p = loaded.physics.parameters
    assert result.status == "ok"
    assert result.figures["angular_momentum_error"] < 1e-6
    return result, analytical, compare(analytical, result, p.hub_radius, p.omega_0)


def test_consistency_case_against_the_analytical_model(case):
    """The whole 100 s run (measured: 31-38 s wall).  H is kept to 1e-6 and ω(t_f) agrees with
    the analytical model within 2% (measured 0.9272 against 0.9343 rad/s, 0.8%).

    Over the arm deployment itself they do not agree within the issue's 2%: the largest
    |Δω|/ω₀ is 0.24 (measured, docs/fe-validation.md gives the runs that locate the cause).
    """
    result, analytical, comparison = run_both(case)
    final_fe, final_analytical = (
        result.history.omega.iloc[-1],
        analytical.to_dataframe().omega.iloc[-1],
    )
    assert final_fe == pytest.approx(final_analytical, rel=0.02)
    assert 0.2 < comparison.max_omega_difference < 0.3  # the measured gap, see the docstring
    assert comparison.status == "differ"


def test_point_mass_limit_agrees_with_the_analytical_model():
    """Near the point-mass limit (1 kg of arm against 4 kg of tips, L₀ = 4 m, mesh 1 m;
    problems/cases/fe-consistency-point-mass.toml), where the analytical arm equations hold, the
    FE agrees within the issue's 2 % over the whole arm deployment: measured |Δω|/ω₀ ≤ 0.0091 and
    arms straight at 6.747 s (FE) against 6.781 s; 8 s simulated, about 30 s of wall time."""
    _, _, comparison = run_both(load_case(POINT_MASS))
    assert comparison.max_omega_difference < 0.02
    assert comparison.fe_switch_time == pytest.approx(comparison.arm_deployment_time, rel=0.02)
    assert comparison.status == "agree" and comparison.success
