"""Dense values of a phase: LGL polynomials for states, controls and costates, inside the phase."""

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.ocp.model import Mesh
from workbench.ps.lgl import lgl_rule
from workbench.ps.solution import PhaseSolution, Solution

T0, TF = 1.0, 3.0
MESH = Mesh((0.0, 0.4, 1.0), (4, 5))


def _node_times() -> np.ndarray:
    times = [0.0]
    for k, degree in enumerate(MESH.degrees):
        a, b = MESH.fractions[k], MESH.fractions[k + 1]
        times.extend(a + (b - a) * (lgl_rule(degree).nodes[1:] + 1.0) / 2.0)
    return T0 + (TF - T0) * np.asarray(times)


def _phase() -> PhaseSolution:
    """x = t³ (state), u = t² (control), λ = t⁴ − 2t (costate): degree ≤ 4 in each segment."""
    t = _node_times()
    starts = np.cumsum([0, *MESH.degrees[:-1]])
    return PhaseSolution(
        name="arc",
        state_names=["x"],
        control_names=["u"],
        mesh=MESH,
        t0=T0,
        tf=TF,
        states=np.array([t**3]),
        controls=np.array([t**2]),
        segment_nodes=[np.arange(s, s + n + 1) for s, n in zip(starts, MESH.degrees, strict=True)],
        costates=np.array([t**4 - 2 * t]),
    )


def test_interpolate_gives_costates_from_the_lgl_polynomials():
    t = np.linspace(T0, TF, 37)
    dense = _phase().interpolate(t)
    assert set(dense) == {"x", "u", "costate_x"}
    np.testing.assert_allclose(dense["x"], t**3, rtol=1e-13)
    np.testing.assert_allclose(dense["u"], t**2, rtol=1e-13)
    np.testing.assert_allclose(dense["costate_x"], t**4 - 2 * t, rtol=1e-12, atol=1e-12)


def test_interpolate_refuses_times_outside_the_phase():
    phase = _phase()
    for t in (T0 - 1e-3, TF + 1e-3, np.nan):
        with pytest.raises(InputError, match=r"phase arc: time .* is outside \[1\.0, 3\.0\]"):
            phase.interpolate([T0, t])
    assert phase.interpolate(T0 + (TF - T0) * 1.0)["x"] == pytest.approx(TF**3, rel=1e-13)


def test_unknown_phase_names_the_known_ones():
    solution = Solution("p", "optimal", "", 0.0, 0, 0.0, 0.0, "ipopt", [_phase()])
    assert solution.phase("arc").name == "arc"
    with pytest.raises(KeyError, match="no phase 'coast' in the solution of p; known: arc"):
        solution.phase("coast")


def test_control_interpolant_is_clipped_to_its_bounds_between_nodes():
    """u = (t − 2)² − 0.1 dips to −0.1 at t = 2; with bounds [0, 0.5] the interpolant is the
    polynomial clipped there (issue 20: the torque polynomial dipped to −1.2 N m between nodes),
    and the states are left alone."""
    phase = _phase()
    t_nodes = _node_times()
    phase.controls = np.array([(t_nodes - 2.0) ** 2 - 0.1])
    phase.control_bounds = np.array([[0.0, 0.5]])
    t = np.linspace(T0, TF, 201)
    dense = phase.interpolate(t)
    np.testing.assert_allclose(dense["u"], np.clip((t - 2.0) ** 2 - 0.1, 0.0, 0.5), atol=1e-13)
    np.testing.assert_allclose(dense["x"], t**3, rtol=1e-13)
