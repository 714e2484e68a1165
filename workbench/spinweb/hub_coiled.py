"""Arms coiled around the hub (thesis §3.2.2 and §3.2.4, Eqs. 3.27–3.31 and 3.36–3.43).

State x = (omega, alpha, alpha_dot) (Eq. 3.36), control u = (torque,) (Eq. 3.38), where
α = ϕ + φ (Eq. 3.37) is the coiling angle plus the arm angle.  Three regimes, each its own pure
function of ``(x, u, p, m)`` (``p`` a :class:`ModelConstants`, ``m`` a math namespace), selected by
the events α = ±π/2:

* coiled clockwise, α < −π/2: :func:`coiled_clockwise_rhs` (Eqs. 3.41–3.43, s_ϕ = −1);
* straight, |α| ≤ π/2: :func:`straight_rhs` (Eqs. 3.39–3.40, L = L_max);
* coiled counter-clockwise, α > π/2: :func:`coiled_counterclockwise_rhs` (Eqs. 3.29–3.31 with
  s_ϕ = +1, docs/references.md §1), L = L_max − r(α − π/2).

While coiled the still-coiled web turns with the hub: J(L) = J_hub + (a(L_max) − a(L)) r², so
J(L) + a r² is constant and matches the straight regime at α = −π/2 (docs/references.md §1).
Positive torque spins the hub up: dH/dt = M for the model's angular momentum H
(docs/references.md §2).
"""

from __future__ import annotations

from typing import Any

from workbench.mathns import MathNamespace

from .parameters import ModelConstants

CLOCKWISE = -1
COUNTERCLOCKWISE = 1


def coiled_length(alpha: Any, p: ModelConstants, direction: int, m: MathNamespace) -> Any:
    """Uncoiled length L = L_max − r|ϕ| with ϕ = α ∓ π/2 (Eqs. 3.27, 3.43); direction ∓1."""
    return p.max_length - direction * p.hub_radius * (alpha - direction * m.pi / 2)


def coiled_inertia(length: Any, p: ModelConstants, m: MathNamespace) -> Any:
    """J(L) = J_hub + (a(L_max) − a(L)) r²: the hub with the web still coiled on it."""
    return p.hub_inertia + (p.deployable_mass(m) - p.a(length, m)) * p.hub_radius**2


def _coiled_rates(x: Any, u: Any, p: ModelConstants, direction: int, m: MathNamespace):
    """(ω̇, α̈, L) of a coiled regime from Eqs. 3.29–3.31 with s_ϕ = ``direction``."""
    omega, alpha, alpha_dot = x[0], x[1], x[2]
    r = p.hub_radius
    length = coiled_length(alpha, p, direction, m)
    a, b = p.a(length, m), p.b(length, m)
    inertia = p.fully_coiled_inertia(m)  # J(L) + a(L) r², constant while coiled
    omega_dot = (u[0] + direction * b * r * (omega + alpha_dot) ** 2) / inertia
    alpha_ddot = -omega_dot - direction * (a / b) * r * (omega**2 - alpha_dot**2)
    return omega_dot, alpha_ddot, length


def coiled_clockwise_rhs(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> list:
    """ẋ for arms coiled clockwise, α < −π/2 (Eqs. 3.41–3.43)."""
    omega_dot, alpha_ddot, _ = _coiled_rates(x, u, p, CLOCKWISE, m)
    return [omega_dot, x[2], alpha_ddot]


def coiled_counterclockwise_rhs(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> list:
    """ẋ for arms coiled counter-clockwise, α > π/2 (Eqs. 3.29–3.31, s_ϕ = +1)."""
    omega_dot, alpha_ddot, _ = _coiled_rates(x, u, p, COUNTERCLOCKWISE, m)
    return [omega_dot, x[2], alpha_ddot]


def _straight_omega_dot(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> Any:
    """ω̇ of Eq. 3.40 (J = J_hub, L = L_max)."""
    omega, alpha, alpha_dot = x[0], x[1], x[2]
    r = p.hub_radius
    a, b = p.a(p.max_length, m), p.b(p.max_length, m)
    sin_alpha, cos_alpha = m.sin(alpha), m.cos(alpha)
    numerator = u[0] + r * sin_alpha * (a * r * omega**2 * cos_alpha + b * (omega + alpha_dot) ** 2)
    return numerator / (p.hub_inertia + a * r**2 * sin_alpha**2)


def straight_rhs(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> list:
    """ẋ for straight arms, |α| ≤ π/2 (Eqs. 3.39–3.40)."""
    omega, alpha = x[0], x[1]
    r = p.hub_radius
    a, b = p.a(p.max_length, m), p.b(p.max_length, m)
    omega_dot = _straight_omega_dot(x, u, p, m)
    alpha_ddot = -omega_dot - (a / b) * r * (omega_dot * m.cos(alpha) + omega**2 * m.sin(alpha))
    return [omega_dot, x[2], alpha_ddot]


def straight_length(alpha: Any, p: ModelConstants, m: MathNamespace) -> Any:
    """L = L_max while straight (shaped like ``alpha`` for array inputs)."""
    return p.max_length + 0 * alpha


# --- tension nN -------------------------------------------------------------------------------


def coiled_clockwise_tension(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> Any:
    """nN = −s_ϕ a r ω̇ + b (ω + α̇)² with s_ϕ = −1 (Eq. 3.30)."""
    return _coiled_tension(x, u, p, CLOCKWISE, m)


def coiled_counterclockwise_tension(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> Any:
    """nN = −s_ϕ a r ω̇ + b (ω + α̇)² with s_ϕ = +1 (Eq. 3.30)."""
    return _coiled_tension(x, u, p, COUNTERCLOCKWISE, m)


def _coiled_tension(x: Any, u: Any, p: ModelConstants, direction: int, m: MathNamespace) -> Any:
    omega_dot, _, length = _coiled_rates(x, u, p, direction, m)
    a, b = p.a(length, m), p.b(length, m)
    return -direction * a * p.hub_radius * omega_dot + b * (x[0] + x[2]) ** 2


def straight_tension(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> Any:
    """nN = a r (ω² cos α − ω̇ sin α) + b (ω + α̇)² with L̈ = 0 (Eq. 3.19)."""
    omega, alpha, alpha_dot = x[0], x[1], x[2]
    a, b = p.a(p.max_length, m), p.b(p.max_length, m)
    omega_dot = _straight_omega_dot(x, u, p, m)
    radial = omega**2 * m.cos(alpha) - omega_dot * m.sin(alpha)
    return a * p.hub_radius * radial + b * (omega + alpha_dot) ** 2


# --- invariants (docs/references.md §2) -----------------------------------------------------------


def invariants(omega, alpha_dot, cos_arm, inertia, a, b, r):
    """H and E of docs/references.md §2 from ω, α̇, cos φ (arm angle), J, a, b and r."""
    arm_rate = omega + alpha_dot
    momentum = (inertia + a * r**2) * omega + b * r * cos_arm * (2 * omega + alpha_dot)
    momentum = momentum + (b**2 / a) * arm_rate
    energy = 0.5 * inertia * omega**2 + 0.5 * (
        a * r**2 * omega**2 + 2 * b * r * cos_arm * omega * arm_rate + (b**2 / a) * arm_rate**2
    )
    return momentum, energy


def straight_invariants(x: Any, p: ModelConstants, m: MathNamespace) -> tuple[Any, Any]:
    """(H, E) with J = J_hub, L = L_max and arm angle φ = α (docs/references.md §2).

    With M = 0 both are conserved by :func:`straight_rhs`; with a torque dH/dt = M, dE/dt = M ω.
    """
    a, b = p.a(p.max_length, m), p.b(p.max_length, m)
    return invariants(x[0], x[2], m.cos(x[1]), p.hub_inertia, a, b, p.hub_radius)


def coiled_invariants(
    x: Any, p: ModelConstants, direction: int, m: MathNamespace
) -> tuple[Any, Any]:
    """(H, E) of a coiled regime: J = J(L), arm angle φ = ±π/2 so cos φ = 0.

    Conserved (M = 0) only where d(b²/a)/dL = 2b, e.g. point masses (the yo-yo); for a
    distributed web the model balances forces, not moments, and H drifts while coiled.
    """
    length = coiled_length(x[1], p, direction, m)
    a, b = p.a(length, m), p.b(length, m)
    inertia = coiled_inertia(length, p, m)
    return invariants(x[0], x[2], 0 * x[0], inertia, a, b, p.hub_radius)


def initial_alpha(p: ModelConstants, direction: int, initial_length: Any, m: MathNamespace) -> Any:
    """α at uncoiled length L₀: −(π/2 + (L_max − L₀)/r) clockwise, mirrored counter-clockwise."""
    return direction * (m.pi / 2 + (p.max_length - initial_length) / p.hub_radius)


#: Regime name -> right-hand side, e.g. for an optimal-control phase per regime.
REGIME_RHS = {
    "coiled_clockwise": coiled_clockwise_rhs,
    "straight": straight_rhs,
    "coiled_counterclockwise": coiled_counterclockwise_rhs,
}
