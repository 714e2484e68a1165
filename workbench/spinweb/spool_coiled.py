"""Arms coiled onto spools (thesis §3.2.3, Eqs. 3.32–3.35).

State x = (omega, phi, phi_dot, L, L_dot) (Eq. 3.32), controls u = (torque, nN) (Eq. 3.33):
the hub torque and the total spool tension of the n arms.  The part still on the spools sits at
the hub radius and turns with the hub, so J(L) = J_hub + (a(L_max) − a(L)) r² (the same rule as
the hub-coiled model).  The length is bounded 0 < L ≤ L_max: the simulator stops at the bounds.
"""

from __future__ import annotations

from typing import Any

from workbench.mathns import MathNamespace

from .hub_coiled import coiled_inertia, invariants
from .parameters import ModelConstants


def spool_rhs(x: Any, u: Any, p: ModelConstants, m: MathNamespace) -> list:
    """ẋ of Eq. 3.34 with ω̇ = (M + r nN sin φ) / J(L) (Eq. 3.35)."""
    omega, phi, phi_dot, length, length_dot = x[0], x[1], x[2], x[3], x[4]
    torque, tension = u[0], u[1]
    r = p.hub_radius
    a, b = p.a(length, m), p.b(length, m)
    sin_phi, cos_phi = m.sin(phi), m.cos(phi)
    omega_dot = (torque + r * tension * sin_phi) / coiled_inertia(length, p, m)
    arm_rate = omega + phi_dot
    phi_ddot = -omega_dot - (a / b) * (
        r * (omega_dot * cos_phi + omega**2 * sin_phi) + 2 * length_dot * arm_rate
    )
    length_ddot = r * (omega**2 * cos_phi - omega_dot * sin_phi) + (b / a) * arm_rate**2
    length_ddot = length_ddot - tension / a
    return [omega_dot, phi_dot, phi_ddot, length_dot, length_ddot]


def tension_for_length_acceleration(
    x: Any, torque: Any, length_ddot: Any, p: ModelConstants, m: MathNamespace
) -> Any:
    """The spool tension nN that gives the length acceleration L̈ (Eqs. 3.34–3.35 solved for nN).

    L̈ is linear in nN: L̈ = r ω² cos φ − r sin φ (M + r nN sin φ)/J + (b/a)(ω + φ̇)² − nN/a.
    """
    omega, phi, phi_dot, length = x[0], x[1], x[2], x[3]
    r = p.hub_radius
    a, b = p.a(length, m), p.b(length, m)
    inertia = coiled_inertia(length, p, m)
    sin_phi = m.sin(phi)
    free = r * omega**2 * m.cos(phi) - r * sin_phi * torque / inertia
    free = free + (b / a) * (omega + phi_dot) ** 2 - length_ddot
    return free / (1 / a + r**2 * sin_phi**2 / inertia)


def spool_invariants(x: Any, p: ModelConstants, m: MathNamespace) -> tuple[Any, Any]:
    """(H, E) of the spool model in the form of docs/references.md §2 with J = J(L), α → φ.

    Reported for information; with spool tension doing work they are not conserved.
    """
    length = x[3]
    a, b = p.a(length, m), p.b(length, m)
    inertia = coiled_inertia(length, p, m)
    return invariants(x[0], x[2], m.cos(x[1]), inertia, a, b, p.hub_radius)
