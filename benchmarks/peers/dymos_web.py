"""Web case 1 with dymos (OpenMDAO): Radau or Gauss–Lobatto, two phases linked at the switch.

The ODE component evaluates the problem's own vector field (``phase.rhs``, i.e. the physics
functions ``coiled_clockwise_rhs`` / ``straight_rhs``) with :data:`workbench.mathns.NUMPY` on all
nodes at once; its partials are complex-step with OpenMDAO's partial coloring (the Jacobian is
diagonal per input, so a handful of complex evaluations per call).  The cost ∫ M² dt is a
quadrature state.  The driver is OpenMDAO's ScipyOptimizeDriver (SLSQP) with total-derivative
coloring: pyOptSparse (dymos's usual route to IPOPT) is not on PyPI, see README.md.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
import warnings

import dymos as dm
import numpy as np
import openmdao.api as om
from ipopt_driver import IpoptDriver
from web_case1 import (
    COIL_OFF_GRADING,
    PEER_TOL,
    TORQUE_REFERENCE,
    RunResult,
    case1_problem,
    final_time,
    finite,
    graded_fractions,
    guess_at,
    phases,
    switch_bounds,
)

from workbench.mathns import NUMPY
from workbench.ocp.model import Phase
from workbench.spinweb.ocp import STATES

TRANSCRIPTIONS = {"radau": dm.Radau, "gauss-lobatto": dm.GaussLobatto}
#: Samples of the simulated first guess handed to dymos's interpolation.
GUESS_SAMPLES = 400


class WebODE(om.ExplicitComponent):
    """ẋ = f(x, M) of one workbench phase, and the cost rate (M / M_ref)², at all nodes."""

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("phase", types=Phase, recordable=False)
        self.options.declare("constants", types=dict, recordable=False)

    def setup(self):
        n = self.options["num_nodes"]
        for name in (*STATES, "torque"):
            self.add_input(name, shape=(n,))
        for name in (*STATES, "cost"):
            self.add_output(f"{name}_rate", shape=(n,))
        self.declare_partials("*", "*", method="cs")
        self.declare_coloring(wrt="*", method="cs", show_summary=False, show_sparsity=False)

    def compute(self, inputs, outputs):
        phase: Phase = self.options["phase"]
        env = {**self.options["constants"], **{name: inputs[name] for name in STATES}}
        env["torque"] = TORQUE_REFERENCE * inputs["torque"]
        for name, rate in phase.rhs(env, NUMPY).items():
            outputs[f"{name}_rate"] = rate
        outputs["cost_rate"] = phase.lagrange.evaluate(env, NUMPY) / TORQUE_REFERENCE**2


def _dymos_phase(phase: Phase, transcription, constants, linked_start: bool) -> dm.Phase:
    """A dymos phase with the workbench phase's bounds and fixed end values."""
    result = dm.Phase(
        ode_class=WebODE,
        ode_init_kwargs={"phase": phase, "constants": constants},
        transcription=transcription,
    )
    for name, variable in phase.states.items():
        initial, final = variable.initial, variable.final
        result.add_state(
            name,
            rate_source=f"{name}_rate",
            targets=[name],
            lower=finite(variable.bound.lower),
            upper=finite(variable.bound.upper),
            fix_initial=initial is not None and initial.fixed,
            fix_final=final is not None and final.fixed,
        )
    result.add_state("cost", rate_source="cost_rate", fix_initial=not linked_start)
    torque = phase.controls["torque"].bound
    result.add_control(
        "torque",
        targets=["torque"],
        lower=torque.lower / TORQUE_REFERENCE,
        upper=torque.upper / TORQUE_REFERENCE,
        continuity=True,
        rate_continuity=False,
    )
    return result


def build(transcription: str, segments: tuple[int, int], order: int, driver: str = "ipopt"):
    """The OpenMDAO problem: (coil-off, straight) segment counts, polynomial ``order``.

    ``driver``: "ipopt" (IPOPT through cyipopt, :mod:`ipopt_driver`) or "slsqp"
    (ScipyOptimizeDriver).
    """
    problem, switch_guess = case1_problem()
    coil, straight = phases(problem)
    t_final = final_time(problem)
    low, high = switch_bounds(problem)
    kind = TRANSCRIPTIONS[transcription]
    coil_tx = kind(
        num_segments=segments[0],
        order=order,
        segment_ends=graded_fractions(segments[0], COIL_OFF_GRADING) * 2 - 1,
    )
    straight_tx = kind(num_segments=segments[1], order=order)
    constants = dict(problem.constants)
    coil_phase = _dymos_phase(coil, coil_tx, constants, linked_start=False)
    coil_phase.set_time_options(fix_initial=True, duration_bounds=(low, high), duration_ref=10.0)
    straight_phase = _dymos_phase(straight, straight_tx, constants, linked_start=True)
    straight_phase.set_time_options(
        initial_bounds=(low, high), duration_bounds=(t_final - high, t_final - low)
    )
    straight_phase.add_boundary_constraint("time", loc="final", equals=t_final, ref=t_final)
    straight_phase.add_objective("cost", loc="final")
    trajectory = dm.Trajectory()
    trajectory.add_phase("coil_off", coil_phase)
    trajectory.add_phase("straight", straight_phase)
    trajectory.link_phases(["coil_off", "straight"], vars=["time", *STATES, "cost"])
    om_problem = om.Problem(reports=None)
    om_problem.model.add_subsystem("traj", trajectory)
    if driver == "ipopt":
        om_problem.driver = IpoptDriver(tol=PEER_TOL, max_iter=3000)
    else:
        om_problem.driver = om.ScipyOptimizeDriver(
            optimizer="SLSQP", tol=PEER_TOL, maxiter=2000, disp=False
        )
    om_problem.driver.declare_coloring(show_summary=False, show_sparsity=False)
    om_problem.setup(force_alloc_complex=True)
    spans = ((0.0, switch_guess), (switch_guess, t_final))
    cost_offset = 0.0
    for dymos_phase, phase, (start, end) in zip(
        (coil_phase, straight_phase), (coil, straight), spans, strict=True
    ):
        dymos_phase.set_time_val(initial=start, duration=end - start)
        times = np.linspace(start, end, GUESS_SAMPLES)
        guess = guess_at(phase, times)
        for name, variable in phase.states.items():
            values = guess[name]
            if variable.initial is not None and variable.initial.fixed:
                values[0] = variable.initial.lower
            if variable.final is not None and variable.final.fixed:
                values[-1] = variable.final.lower
            dymos_phase.set_state_val(name, values, time_vals=times)
        cost = cost_offset + _cumulative_cost(times, guess["torque"])
        dymos_phase.set_state_val("cost", cost, time_vals=times)
        dymos_phase.set_control_val("torque", guess["torque"] / TORQUE_REFERENCE, time_vals=times)
        cost_offset = cost[-1]
    nodes = sum(tx.grid_data.num_nodes for tx in (coil_tx, straight_tx))
    return om_problem, nodes


def _cumulative_cost(times: np.ndarray, torque: np.ndarray) -> np.ndarray:
    """∫ (M / M_ref)² dt from the first time on (trapezoidal), the guess of the cost state."""
    integrand = (torque / TORQUE_REFERENCE) ** 2
    steps = np.diff(times) * 0.5 * (integrand[1:] + integrand[:-1])
    return np.concatenate([[0.0], np.cumsum(steps)])


def run(
    transcription: str, segments: tuple[int, int], order: int, driver: str = "ipopt"
) -> RunResult:
    """Build and solve on one grid; the wall time covers guess, setup, coloring and solve."""
    start = time.perf_counter()
    with warnings.catch_warnings(), tempfile.TemporaryDirectory() as workdir:
        warnings.simplefilter("ignore")
        os.environ["OPENMDAO_WORKDIR"] = workdir  # coloring files, not in the work tree
        om_problem, nodes = build(transcription, segments, order, driver)
        success = om_problem.run_driver().success
    objective = float(om_problem.get_val("traj.straight.timeseries.cost")[-1, 0])
    switch = float(om_problem.get_val("traj.coil_off.timeseries.time")[-1, 0])
    seconds = time.perf_counter() - start
    opt = om_problem.driver
    if isinstance(opt, IpoptDriver):
        message, iterations = f"IPOPT: {opt.ipopt_message}", opt.iterations
    else:
        message, iterations = f"SLSQP: {opt.result.exit_status}", opt.result.iter_count
    return RunResult(
        tool=f"dymos {transcription} + {driver}",
        mesh=f"{transcription} segments={segments[0]}+{segments[1]} order={order}",
        nodes=nodes,
        status="optimal" if success else "not_converged",
        message=str(message),
        objective=objective * TORQUE_REFERENCE**2 if math.isfinite(objective) else objective,
        switch_time=switch,
        seconds=seconds,
        iterations=iterations,
    )
