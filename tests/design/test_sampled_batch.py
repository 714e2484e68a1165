"""Sampled-data lanes: the event simulator's statuses, a re-coil included."""

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.laws import make_law
from workbench.sim.batch import stack_constants
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb.design.sampled_batch import Controller, run_sampled
from workbench.spinweb.models import HUB_COILED, hub_coiled_initial_state
from workbench.spinweb.parameters import WebParameters

T_END = 30.0  # s: coil-off, a swing over to the other side and back


def _ideal_controller(law, lanes: int) -> Controller:
    """No gain error, no delay, no noise."""
    return Controller(
        law, np.ones(lanes), np.zeros(lanes), np.zeros(lanes), np.zeros((lanes, 4)), 10.0
    )


def test_a_lane_that_recoils_is_reported_like_the_event_simulator():
    """A heavy hub (J_hub = 1e5 kg m²): the arms coil off, swing over and wind back on."""
    parameters = WebParameters(hub_inertia=1e5)
    x0, regime = hub_coiled_initial_state(parameters)
    law = make_law("mk", torque_max=1000.0, omega_0=parameters.omega_0)
    constants = stack_constants([parameters.constants()])
    lanes = run_sampled(
        HUB_COILED, constants, _ideal_controller(law, 1), np.array([x0]), [regime], T_END
    )
    options = SimulationOptions(t_end=T_END, rtol=1e-10, atol=1e-10)
    run = simulate(HUB_COILED, parameters.constants(), law, x0, regime, options)
    assert lanes.status[0] == run.status == "recoiled"
    assert lanes.switches[0] == sum(e.kind == "regime" for e in run.events) == 6
    assert lanes.straight_time[0] == pytest.approx(run.straight_time, abs=0.05)
    assert lanes.omega_min[0] == pytest.approx(run.omega.min(), rel=1e-2)
    for index, name in enumerate(("omega", "alpha", "alpha_dot")):
        assert lanes.final_state[0, index] == pytest.approx(
            run.states[name][-1], rel=1e-3, abs=1e-4
        )


def test_an_unknown_initial_regime_is_an_input_error(web_parameters):
    x0, _ = hub_coiled_initial_state(web_parameters)
    law = make_law("mk", torque_max=1000.0, omega_0=web_parameters.omega_0)
    constants = stack_constants([web_parameters.constants()])
    with pytest.raises(InputError, match="initial regimes: unknown regime 'wound'"):
        run_sampled(
            HUB_COILED, constants, _ideal_controller(law, 1), np.array([x0]), ["wound"], 1.0
        )
