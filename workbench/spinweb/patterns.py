"""Folding patterns: the mass a(L) and first mass moment b(L) of the uncoiled part (thesis §3.2.1).

A pattern is data plus two functions.  ``deployed_mass(L, c, m)`` is a(L), the mass of the
uncoiled part of all ``n`` arms together with the masses at their tips; ``first_moment(L, c, m)``
is b(L) = ∫ l dm of that part about the point where it leaves the hub (docs/references.md §1
corrects the printed Eq. 3.22).  ``c`` is a :class:`~workbench.spinweb.parameters.ModelConstants`
record and ``m`` a :class:`~workbench.mathns.MathNamespace`, so the same functions evaluate numbers,
NumPy arrays or CasADi expressions.  ``line_density(l, L, c)`` gives the mass per length of the
uncoiled part (all arms), ``tip_mass(c)`` the point mass at the tip; they state the density the
thesis assumes and let the tests check a and b by quadrature.  ``max_length(params)`` is the
deployed arm length L_max.

Add a pattern with :func:`register_pattern`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from workbench.errors import InputError

if TYPE_CHECKING:
    from workbench.mathns import MathNamespace

    from .parameters import ModelConstants, WebParameters

Expr = Any


@dataclass(frozen=True)
class FoldingPattern:
    """How the web is folded: a(L), b(L), L_max and the density they come from."""

    name: str
    equations: str
    deployed_mass: Callable[[Expr, ModelConstants, MathNamespace], Expr]
    first_moment: Callable[[Expr, ModelConstants, MathNamespace], Expr]
    max_length: Callable[[WebParameters], float]
    line_density: Callable[[Expr, Expr, ModelConstants], Expr]
    tip_mass: Callable[[ModelConstants], Expr]


def _star_max_length(p: WebParameters) -> float:
    """L_max = S/2 − π r / n for star arms coiled around the hub (after Eq. 3.22)."""
    import math

    return p.side_length / 2 - math.pi * p.hub_radius / p.arms


def _radial_max_length(p: WebParameters) -> float:
    """L_max = R − r for a circular membrane or the LOFT (after Eqs. 3.24 and 3.26)."""
    return p.outer_radius_value - p.hub_radius


STAR = FoldingPattern(
    name="star",
    equations="3.16, 3.21, 3.22",
    deployed_mass=lambda L, c, m: c.corner_mass + c.web_mass * L**2 / c.max_length**2,
    first_moment=lambda L, c, m: L * (c.corner_mass + c.web_mass * L**2 / (3 * c.max_length**2)),
    max_length=_star_max_length,
    line_density=lambda l, L, c: 2 * c.web_mass * (L - l) / c.max_length**2,
    tip_mass=lambda c: c.corner_mass,
)

CIRCULAR_MEMBRANE = FoldingPattern(
    name="circular-membrane",
    equations="3.23, 3.24",
    deployed_mass=lambda L, c, m: c.web_mass * L * (2 * c.max_length - L) / c.max_length**2,
    first_moment=lambda L, c, m: c.web_mass * L**2 * (c.max_length - L / 3) / c.max_length**2,
    max_length=_radial_max_length,
    line_density=lambda l, L, c: 2 * c.web_mass * (c.max_length - L + l) / c.max_length**2,
    tip_mass=lambda c: 0.0 * c.web_mass,
)

LOFT = FoldingPattern(
    name="loft",
    equations="3.25, 3.26",
    deployed_mass=lambda L, c, m: (
        c.corner_mass
        + c.tether_mass
        + 2 * c.web_mass * L * (c.max_length - L / 2) / c.max_length**2
    ),
    first_moment=lambda L, c, m: (
        L
        * (
            c.corner_mass
            + c.tether_mass / 2
            + c.web_mass * L * (c.max_length - L / 3) / c.max_length**2
        )
    ),
    max_length=_radial_max_length,
    line_density=lambda l, L, c: (
        2 * c.web_mass * (c.max_length - L + l) / c.max_length**2 + c.tether_mass / L
    ),
    tip_mass=lambda c: c.corner_mass,
)

POINT_MASSES = FoldingPattern(
    name="point-masses",
    equations="3.12, 3.13 (m_w = m_t = 0)",
    deployed_mass=lambda L, c, m: c.corner_mass + 0 * L,
    first_moment=lambda L, c, m: c.corner_mass * L,
    max_length=_star_max_length,
    line_density=lambda l, L, c: 0.0 * l,
    tip_mass=lambda c: c.corner_mass,
)

PATTERNS: dict[str, FoldingPattern] = {}


def register_pattern(pattern: FoldingPattern) -> FoldingPattern:
    """Make ``pattern`` available by name (case files: ``[model] pattern = "<name>"``)."""
    PATTERNS[pattern.name] = pattern
    return pattern


for _pattern in (STAR, CIRCULAR_MEMBRANE, LOFT, POINT_MASSES):
    register_pattern(_pattern)


def get_pattern(name: str, where: str = "[model] pattern") -> FoldingPattern:
    """The registered pattern called ``name``; InputError naming the known ones otherwise."""
    try:
        return PATTERNS[name]
    except KeyError:
        known = ", ".join(sorted(PATTERNS))
        raise InputError(
            where, f"unknown folding pattern {name!r}", f"use one of {known}"
        ) from None
