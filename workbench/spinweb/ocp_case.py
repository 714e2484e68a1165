"""Web optimal-control case files (``problems/cases/web-case*.toml``).

Sections (unknown ones are errors)::

    [case]        kind = "web-ocp" (hub-coiled) or "spool-ocp" (spool-coiled), name, description
    [model]       kind = "hub-coiled" (coiling = "clockwise") or "spool-coiled", pattern
                  and, hub-coiled only, calibrate_from_fe (as physics cases); a spool case's
                  [ocp] is a SpoolOCPSection
    [parameters]  WebParameters entries, numbers or { value, source = "thesis"|"assumption" };
                  omega_min, omega_f, torque_bound and final_time set the OCP's bounds
    [ocp]         OCPSection: lagrange, mayer, [[ocp.path]], [[ocp.boundary]] (expressions,
                  :mod:`.ocp_terms`) or cost = "torque" | "torque-and-rate" with rate_weight;
                  torque_rate_bound, free_final_time, final_time_lower/upper,
                  coil_off_mesh / straight_mesh = { segments, nodes, grading }, guess_law, ...
    [solver]      the generic solver defaults (mesh_tol, max_mesh_iterations, ...)
    [requirements] the design requirements (:mod:`workbench.spinweb.requirements`)

:func:`web_ocp_case` (called by the front door :func:`workbench.spinweb.case.load_case`) returns
the problem with its simulated first guess applied, the solver defaults, and the web-specific
figures of a solution summary.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from workbench.errors import InputError
from workbench.ocp.casefile import OCPCase, SolverSpec
from workbench.ps.mesh_solve import SolveOptions, check_nlp_size
from workbench.ps.solution import MeshIteration, Solution

from .cases import CaseSection, _validated, case_parameters, model_section_from_table
from .models import MODELS
from .ocp import (
    COIL_OFF,
    REGIMES,
    OCPSection,
    apply_simulation_guess,
    guess_simulation,
    web_ocp,
)
from .ocp_terms import TORQUE, dense_minimum, dense_values, node_values
from .parameters import WebParameters
from .pipeline import solve_web_case
from .requirements import requirements_from_table
from .spool_ocp import SpoolOCPCase, SpoolOCPSection, build_spool_case

SECTIONS = ("case", "model", "parameters", "ocp", "solver", "requirements")


@dataclass
class WebOCPCase(OCPCase):
    """A loaded web OCP case: the problem (first guess applied) and what describes it."""

    parameters: WebParameters
    ocp: OCPSection
    solver: SolverSpec
    guess_switch_time: float

    kind: ClassVar[str] = "web-ocp"
    #: SI units of the states and the control, for axis titles.
    units: ClassVar[dict[str, str]] = {
        "omega": "rad/s",
        "alpha": "rad",
        "alpha_dot": "rad/s",
        "torque": "N m",
    }

    def solve(
        self,
        options: SolveOptions,
        progress: Callable[[MeshIteration], None] | None = None,
        previous: Solution | None = None,
    ) -> Solution:
        """The robust pipeline: budget check, continuation, diagnosis (``.pipeline``; for a case
        with limits of its own, whether they are to blame: :func:`.diagnosis.limit_blame`)."""
        return solve_web_case(self, options, progress, previous=previous)

    def summary(self, solution: Solution) -> dict[str, Any]:
        """Web figures for the JSON summary: switch time, torque peak, dense peak power Mω and
        ω_min, the least arm tension nN (the taut-arm model needs nN ≥ 0) and, for a cost of
        the torque alone without path constraints, the minimum-principle check of the torque
        against its switching function; each static parameter's optimum as ``parameter_NAME``."""
        p = self.parameters.constants()
        dense = [dense_values(phase) for phase in solution.phases]
        omega_min = min(values["omega"].min() for values in dense)
        power_peak = max((values[TORQUE] * values["omega"]).max() for values in dense)
        checkable = (
            TORQUE in self.problem.phases[0].controls
            and self.problem.mayer is None
            and not any(phase.path for phase in self.problem.phases)
        )
        return {
            "switch_time": solution.phase(COIL_OFF).tf,
            "final_time": solution.phases[-1].tf,
            "torque_peak": float(max(node_values(ph, TORQUE).max() for ph in solution.phases)),
            "power_peak": float(power_peak),
            "omega_min": float(omega_min),
            "omega_min_bound": self.parameters.omega_min,
            "tension_min": dense_minimum(
                solution, MODELS["hub-coiled"], REGIMES, (TORQUE,), p, "nN"
            ),
            "switching_violation": (
                switching_violation(solution, self.parameters.torque_bound) if checkable else None
            ),
            **{f"parameter_{name}": value for name, value in solution.parameters.items()},
        }


def switching_violation(solution: Solution, torque_bound: float) -> float | None:
    """Largest breach of the minimum principle by the torque, relative to 2·M_peak.

    With 0 ≤ M ≤ M_max, H is minimised pointwise: ∂H/∂M ≥ 0 where M = 0, ∂H/∂M ≤ 0 where
    M = M_max and ∂H/∂M = 0 in between (∂H/∂M = 2M + λᵀ f_M for the ∫M² costs). A value near
    zero says the costates and the torque agree; None when no costates were decoded.
    """
    if any(phase.switching is None for phase in solution.phases):
        return None
    torque = np.concatenate([phase.controls[0] for phase in solution.phases])
    gradient = np.concatenate([phase.switching[0] for phase in solution.phases])
    scale = max(2.0 * float(torque.max()), 1e-300)
    at_zero = torque <= 1e-6 * torque_bound
    at_max = torque >= (1 - 1e-6) * torque_bound
    inside = ~(at_zero | at_max)
    breaches = np.concatenate(
        [
            np.maximum(-gradient[at_zero], 0),
            np.maximum(gradient[at_max], 0),
            np.abs(gradient[inside]),
        ]
    )
    return float(breaches.max() / scale) if breaches.size else 0.0


def _check_size(problem, source: str, field: str) -> None:
    """InputError naming the mesh when its NLP would be too large to build."""
    try:
        check_nlp_size(problem)
    except InputError as error:
        raise InputError(f"{source}: {field}", error.problem, error.fix) from None


def web_ocp_case(
    data: Mapping[str, Any], source: str = "case", base: Path | None = None
) -> WebOCPCase | SpoolOCPCase:
    """Validate a parsed web or spool OCP case (the ``[model]`` kind picks which) and build its
    problem with the simulated first guess; a hub-coiled case's web may be calibrated from an FE
    mesh (``calibrate_from_fe``, a path relative to ``base``: :func:`.cases.case_parameters`)."""
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise InputError(
            f"{source}: [{unknown[0]}]", "unknown section", f"use {', '.join(SECTIONS)}"
        )
    try:
        meta = _validated(CaseSection, data.get("case", {}), "[case]")
        model = model_section_from_table(data.get("model", {}))
        if model.kind == "hub-coiled" and model.coiling != "clockwise":
            raise InputError("[model].coiling", "the web OCP is built for clockwise arms")
        if model.kind == "spool-coiled" and model.calibrate_from_fe is not None:
            raise InputError(
                "[model].calibrate_from_fe",
                "the FE web is folded on the hub and has no spools to calibrate a spool case",
                "remove it (the spool OCP uses the pattern's a(L), b(L))",
            )
        parameters = case_parameters(data, base)
        section = SpoolOCPSection if model.kind == "spool-coiled" else OCPSection
        ocp = _validated(section, data.get("ocp", {}), "[ocp]")
        solver = _validated(SolverSpec, data.get("solver", {}), "[solver]")
        requirements_from_table(data.get("requirements"), parameters)
        if model.kind == "spool-coiled":
            spool = build_spool_case(meta.name or "spool", parameters, ocp, solver)
        else:
            problem = web_ocp(parameters, ocp, meta.name or "web")
    except InputError as error:
        raise InputError(f"{source}: {error.where}", error.problem, error.fix) from None
    if model.kind == "spool-coiled":
        _check_size(spool.problem, source, "[ocp].mesh")
        return spool
    _check_size(problem, source, "[ocp].coil_off_mesh")
    simulation = guess_simulation(parameters, ocp)
    if simulation.straight_time is None:
        raise InputError(
            f"{source}: [ocp].guess_torque_max",
            f"the guess law never straightened the arms ({simulation.message})",
            "raise guess_torque_max",
        )
    switch = apply_simulation_guess(problem, simulation)
    return WebOCPCase(problem, parameters, ocp, solver, switch)
