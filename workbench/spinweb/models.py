"""The two spin-web models as hybrid models for the simulator, with their initial states."""

from __future__ import annotations

import math
from typing import Any

from workbench.errors import InputError
from workbench.laws import FeedbackLaw, innermost
from workbench.mathns import MathNamespace
from workbench.sim.hybrid import Guard, HybridModel, Regime
from workbench.sim.scalar_math import SCALAR
from workbench.spinweb.laws import SpoolHedgepethLaw

from . import hub_coiled as hc
from . import spool_coiled as sc
from .parameters import ModelConstants, WebParameters


def _torque_only(x, torque, t, law, p, m):
    return [torque]


def _any_law(law: FeedbackLaw) -> None:
    """Every torque law runs on the hub-coiled model."""


def _snap(value: float):
    def snap(x: Any, p: ModelConstants, m: MathNamespace) -> list:
        return [x[0], value, x[2]]

    return snap


def _arm_angle(name: str, angle: float, direction: int, target: str) -> Guard:
    """The switch where α crosses ``angle`` (∓π/2: the arm leaves or meets the hub) in
    ``direction``; α is snapped onto ``angle``."""
    return Guard(name, lambda x, p, m: x[1] - angle, direction, target=target, snap=_snap(angle))


def _coiled_outputs(direction: int):
    tension = hc.coiled_clockwise_tension if direction < 0 else hc.coiled_counterclockwise_tension

    def outputs(x, u, p, m):
        momentum, energy = hc.coiled_invariants(x, p, direction, m)
        return {
            "length": hc.coiled_length(x[1], p, direction, m),
            "tension": tension(x, u, p, m),
            "H": momentum,
            "E": energy,
        }

    return outputs


def _straight_outputs(x, u, p, m):
    momentum, energy = hc.straight_invariants(x, p, m)
    return {
        "length": hc.straight_length(x[1], p, m),
        "tension": hc.straight_tension(x, u, p, m),
        "H": momentum,
        "E": energy,
    }


_HALF_PI = math.pi / 2

#: Uncoiled length (share of L_max) at which a re-coiling web counts as fully wound back; the
#: model is singular at L = 0 (b = 0), so the run ends there with status "recoiled".
FULLY_RECOILED_SHARE = 1e-6


def _fully_recoiled(direction: int) -> Guard:
    def function(x, p, m):
        return hc.coiled_length(x[1], p, direction, m) - FULLY_RECOILED_SHARE * p.max_length

    return Guard("fully re-coiled (L -> 0)", function, -1, status="recoiled")


HUB_COILED = HybridModel(
    name="hub-coiled",
    state_names=("omega", "alpha", "alpha_dot"),
    regimes={
        "coiled_clockwise": Regime(
            name="coiled_clockwise",
            rhs=hc.coiled_clockwise_rhs,
            guards=(
                _arm_angle("coiled off clockwise", -_HALF_PI, +1, "straight"),
                _fully_recoiled(hc.CLOCKWISE),
            ),
            outputs=_coiled_outputs(hc.CLOCKWISE),
            coiled=True,
        ),
        "straight": Regime(
            name="straight",
            rhs=hc.straight_rhs,
            guards=(
                _arm_angle("re-coiling clockwise", -_HALF_PI, -1, "coiled_clockwise"),
                _arm_angle("coiling counter-clockwise", _HALF_PI, +1, "coiled_counterclockwise"),
            ),
            outputs=_straight_outputs,
            coiled=False,
        ),
        "coiled_counterclockwise": Regime(
            name="coiled_counterclockwise",
            rhs=hc.coiled_counterclockwise_rhs,
            guards=(
                _arm_angle("coiled off counter-clockwise", _HALF_PI, -1, "straight"),
                _fully_recoiled(hc.COUNTERCLOCKWISE),
            ),
            outputs=_coiled_outputs(hc.COUNTERCLOCKWISE),
            coiled=True,
        ),
    },
    controls=_torque_only,
    check_law=_any_law,
)


def _spool_controls(x, torque, t, law, p, m):
    """(M, nN): nN from the law's length-rate schedule, L̈ = k (L̇_ref − L̇), clipped at 0."""
    length_ddot = law.rate_gain * (law.length_rate(t) - x[4])
    tension = sc.tension_for_length_acceleration(x, torque, length_ddot, p, m)
    return [torque, m.fmax(tension, 0.0 * tension)]


def _spool_law(law: FeedbackLaw) -> None:
    if not isinstance(innermost(law), SpoolHedgepethLaw):
        raise InputError(
            "law.name",
            f"the spool-coiled model needs a length-rate schedule; law {law.name!r} has none",
            'use name = "spool-hedgepeth"',
        )


def _spool_outputs(x, u, p, m):
    momentum, energy = sc.spool_invariants(x, p, m)
    return {"length": x[3], "tension": u[1], "H": momentum, "E": energy}


#: The spool run's stop when L reaches L_max (its event detail; :mod:`.spool_locked` reads it).
FULLY_DEPLOYED = "fully deployed"

SPOOL_COILED = HybridModel(
    name="spool-coiled",
    state_names=("omega", "phi", "phi_dot", "L", "L_dot"),
    regimes={
        "spool": Regime(
            name="spool",
            rhs=sc.spool_rhs,
            guards=(
                Guard(FULLY_DEPLOYED, lambda x, p, m: x[3] - p.max_length, +1, status="ok"),
                Guard(
                    "reeled in",
                    lambda x, p, m: x[3] - 1e-3 * p.max_length,
                    -1,
                    status="recoiled",
                ),
            ),
            outputs=_spool_outputs,
            coiled=True,
        ),
    },
    controls=_spool_controls,
    check_law=_spool_law,
    angle_index=1,
    angle_rate_index=2,
)

MODELS = {model.name: model for model in (HUB_COILED, SPOOL_COILED)}

COILINGS = {"clockwise": hc.CLOCKWISE, "counterclockwise": hc.COUNTERCLOCKWISE}


def hub_coiled_initial_state(
    params: WebParameters, coiling: str = "clockwise", alpha_dot: float | None = None
) -> tuple[list[float], str]:
    """(x0, regime) at uncoiled length L₀ with the hub spinning at ω₀.

    Clockwise: ω = ω₀, α = −(π/2 + (L_max − L₀)/r), and α̇₀ defaults to the start-up limit ω₀
    (as L → 0, a/b → ∞ in Eq. 3.41 forces α̇² → ω², the exact yo-yo start, docs/references.md §2).
    Counter-clockwise is the mirror image: every state (and ``alpha_dot``) has the opposite
    sign, so the hub spins at −ω₀ and a law must be mirrored too (M → −M).
    """
    direction = COILINGS[coiling]
    p = params.constants()
    alpha = float(hc.initial_alpha(p, hc.CLOCKWISE, params.initial_length, SCALAR))
    rate = params.omega_0 if alpha_dot is None else -direction * alpha_dot
    regime = "coiled_clockwise" if direction < 0 else "coiled_counterclockwise"
    mirror = -direction
    return [mirror * params.omega_0, mirror * alpha, mirror * rate], regime


def spool_initial_state(params: WebParameters) -> tuple[list[float], str]:
    """(x0, regime): ω₀, radial arms at rest relative to the hub, L = L₀, L̇ = 0."""
    return [params.omega_0, 0.0, 0.0, params.initial_length, 0.0], "spool"
