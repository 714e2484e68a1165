"""The web OCP is built from the physics model's own regime functions (issue 4, item 1)."""

import math

import casadi as ca
import numpy as np
import pytest

from workbench.mathns import NUMPY
from workbench.ps.numeric import PhaseFunctions
from workbench.spinweb import hub_coiled as hc
from workbench.spinweb.models import hub_coiled_initial_state
from workbench.spinweb.ocp import (
    COIL_OFF,
    STRAIGHT,
    OCPSection,
    apply_simulation_guess,
    guess_simulation,
    web_ocp,
)
from workbench.spinweb.parameters import WebParameters

PARAMS = WebParameters()


@pytest.mark.parametrize(
    ("phase", "rhs"), [(COIL_OFF, hc.coiled_clockwise_rhs), (STRAIGHT, hc.straight_rhs)]
)
def test_phase_dynamics_are_the_physics_regimes(phase, rhs):
    problem = web_ocp(PARAMS, OCPSection())
    functions = PhaseFunctions(problem, problem.phase(phase))
    rng = np.random.default_rng(3)
    constants = PARAMS.constants()
    for _ in range(5):
        x = np.array(
            [
                rng.uniform(0.2, 1.5),
                rng.uniform(-8.0, -1.6) if phase == COIL_OFF else rng.uniform(-1.5, 1.5),
                rng.uniform(-1, 1),
            ]
        )
        u = np.array([rng.uniform(0, 5e3)])
        expected = np.array(rhs(list(x), list(u), constants, NUMPY), dtype=float)
        np.testing.assert_allclose(functions.rhs(0.0, x, u, np.zeros(0)), expected, rtol=1e-12)
    assert isinstance(functions.dynamics, ca.Function)


def test_boundary_conditions_and_linkage():
    ocp = OCPSection(cost="torque-and-rate", rate_weight=1e7)
    problem = web_ocp(PARAMS, ocp)
    coil, straight = problem.phases
    x0, _ = hub_coiled_initial_state(PARAMS)
    assert [coil.states[n].initial.lower for n in ("omega", "alpha", "alpha_dot")] == pytest.approx(
        x0
    )
    assert coil.states["alpha"].final.lower == pytest.approx(-math.pi / 2)
    assert straight.states["omega"].final.lower == pytest.approx(3 * math.pi / 10)
    assert straight.states["omega"].bound.lower == pytest.approx(math.pi / 20)
    assert coil.controls["torque"].bound.upper == pytest.approx(50e3)
    assert straight.final_time.fixed and straight.final_time.lower == 200.0
    labels = [c.label for c in problem.boundary]
    assert labels == [
        f"link {COIL_OFF}->{STRAIGHT}: {n}" for n in ("omega", "alpha", "alpha_dot", "t")
    ]


def test_first_guess_switch_time_is_the_simulated_event():
    problem = web_ocp(PARAMS, OCPSection())
    simulation = guess_simulation(PARAMS, OCPSection())
    switch = apply_simulation_guess(problem, simulation)
    event = simulation.event_times("regime")[0]
    assert switch == pytest.approx(event)
    assert problem.phase(COIL_OFF).final_time.guess == pytest.approx(event)
    guess = problem.phase(STRAIGHT).guess_function(np.array([switch, 200.0]))
    assert guess["alpha"][0] == pytest.approx(-math.pi / 2, abs=1e-6)
    assert min(simulation.omega) > PARAMS.omega_min  # the guess law keeps ω above ω_min
