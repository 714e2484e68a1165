"""Web case 1 with pyomo.dae collocation, solved by IPOPT through Pyomo's ``cyipopt`` interface.

Each phase is a block on a normalised time τ ∈ [0, 1] (a ``ContinuousSet``) with
dx/dτ = T f(x, M), T the phase duration (the free switch time t_s for coil-off, t_f − t_s for
straight), and a quadrature state for ∫ M² dt.  f is the problem's own vector field evaluated with
the Pyomo math namespace below, so the expressions come from the same physics functions.
``dae.collocation`` (Lagrange–Radau, ``ncp`` points per element) discretises both blocks; the
coil-off elements are graded like ours.  Pyomo has no ``ipopt`` executable here (Debian 12 ships
only the Ipopt library), so the NLP goes to Pyomo's ``cyipopt`` solver (PyNumero, AMPL ASL).
"""

from __future__ import annotations

import time

import pyomo.dae as dae
import pyomo.environ as pe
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

from solvers.pyomo_model import pyomo_namespace
from workbench.ocp.model import Phase
from workbench.spinweb.ocp import STATES

PYOMO = pyomo_namespace()  # the same namespace as the workbench's own Pyomo backend


def _phase_block(model, phase: Phase, duration, points, constants) -> pe.Block:
    """A block with the phase's states, scaled torque, cost state and collocated dynamics."""
    block = pe.Block()
    model.add_component(phase.name.replace("-", "_"), block)
    block.tau = dae.ContinuousSet(initialize=[float(p) for p in points])
    for name, variable in phase.states.items():
        bounds = (finite(variable.bound.lower), finite(variable.bound.upper))
        block.add_component(name, pe.Var(block.tau, bounds=bounds))
        block.add_component(f"d_{name}", dae.DerivativeVar(getattr(block, name), wrt=block.tau))
    torque = phase.controls["torque"].bound
    block.u = pe.Var(
        block.tau, bounds=(torque.lower / TORQUE_REFERENCE, torque.upper / TORQUE_REFERENCE)
    )
    block.cost = pe.Var(block.tau, initialize=0.0)
    block.d_cost = dae.DerivativeVar(block.cost, wrt=block.tau)

    def env(t):
        values = {name: getattr(block, name)[t] for name in STATES}
        return {**constants, **values, "torque": TORQUE_REFERENCE * block.u[t]}

    def dynamics(b, name, t):
        if t == b.tau.first():
            return pe.Constraint.Skip
        rate = phase.rhs(env(t), PYOMO)[name]
        return getattr(b, f"d_{name}")[t] == duration * rate

    def cost_rate(b, t):
        if t == b.tau.first():
            return pe.Constraint.Skip
        integrand = phase.lagrange.evaluate(env(t), PYOMO) / TORQUE_REFERENCE**2
        return b.d_cost[t] == duration * integrand

    block.states = pe.Set(initialize=list(STATES))
    block.ode = pe.Constraint(block.states, block.tau, rule=dynamics)
    block.cost_ode = pe.Constraint(block.tau, rule=cost_rate)
    block.cost[block.tau.first()].fix(0.0)
    for name, variable in phase.states.items():
        for bound, t in ((variable.initial, block.tau.first()), (variable.final, block.tau.last())):
            if bound is not None and bound.fixed:
                getattr(block, name)[t].fix(bound.lower)
    return block


def build(elements: tuple[int, int], ncp: int):
    """The discretised Pyomo model: (coil-off, straight) element counts, ``ncp`` Radau points."""
    problem, switch_guess = case1_problem()
    coil, straight = phases(problem)
    t_final = final_time(problem)
    model = pe.ConcreteModel()
    model.switch = pe.Var(bounds=switch_bounds(problem), initialize=switch_guess)
    grids = (graded_fractions(elements[0], COIL_OFF_GRADING), [0.0, 1.0])
    durations = (model.switch, t_final - model.switch)
    blocks = [
        _phase_block(model, phase, duration, grid, problem.constants)
        for phase, duration, grid in zip((coil, straight), durations, grids, strict=True)
    ]
    collocation = pe.TransformationFactory("dae.collocation")
    for block, nfe in zip(blocks, elements, strict=True):
        collocation.apply_to(model, wrt=block.tau, nfe=nfe, ncp=ncp, scheme="LAGRANGE-RADAU")
    coil_block, straight_block = blocks
    model.link = pe.ConstraintList()
    for name in STATES:
        end = getattr(coil_block, name)[coil_block.tau.last()]
        model.link.add(getattr(straight_block, name)[straight_block.tau.first()] == end)
    model.objective = pe.Objective(expr=sum(b.cost[b.tau.last()] for b in blocks))
    spans = ((0.0, switch_guess), (switch_guess, t_final))
    for block, phase, (start, end) in zip(blocks, (coil, straight), spans, strict=True):
        taus = list(block.tau)
        guess = guess_at(phase, [start + (end - start) * t for t in taus])
        for i, t in enumerate(taus):
            for name in STATES:
                variable = getattr(block, name)[t]
                if not variable.fixed:
                    variable.set_value(float(guess[name][i]), skip_validation=True)
            block.u[t].set_value(float(guess["torque"][i]) / TORQUE_REFERENCE)
    nodes = sum(len(b.tau) for b in blocks) - 1
    return model, nodes


def run(elements: tuple[int, int], ncp: int, max_iterations: int = 3000) -> RunResult:
    """Build and solve on one mesh; the wall time covers guess, build, discretise and solve."""
    start = time.perf_counter()
    model, nodes = build(elements, ncp)
    solver = pe.SolverFactory("cyipopt")
    solver.config.options.update(
        {"tol": PEER_TOL, "max_iter": max_iterations, "print_level": 0, "linear_solver": "mumps"}
    )
    results = solver.solve(model, tee=False, load_solutions=False)
    condition = str(results.solver.termination_condition)
    status = "optimal" if condition == "optimal" else condition
    if len(results.solution) > 0 or status == "optimal":
        model.solutions.load_from(results)
    objective = pe.value(model.objective) * TORQUE_REFERENCE**2
    seconds = time.perf_counter() - start
    iterations = getattr(results.solver, "iterations", 0) or 0
    return RunResult(
        tool="pyomo.dae",
        mesh=f"Radau nfe={elements[0]}+{elements[1]} ncp={ncp}",
        nodes=nodes,
        status=status,
        message=str(results.solver.message or condition),
        objective=objective,
        switch_time=pe.value(model.switch),
        seconds=seconds,
        iterations=int(iterations),
    )
