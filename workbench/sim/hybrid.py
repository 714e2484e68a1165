"""A hybrid model: regimes (each a pure right-hand side) switched by guard events.

A model (e.g. :mod:`workbench.spinweb.models`) declares its regimes once; the simulator only
integrates the active regime's ``rhs(x, u, p, m)`` and switches at the guards.  Regime
functions contain no ``if`` on state values, so the optimiser can reuse them phase by phase.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

Fn = Callable[..., Any]


@dataclass(frozen=True)
class Guard:
    """Leave the regime when ``function(x, p, m)`` crosses zero in ``direction`` (±1).

    ``target`` is the next regime; ``status`` instead ends the run with that status label.
    ``snap(x, p, m)`` puts the state exactly on the boundary before switching.
    """

    name: str
    function: Fn
    direction: int
    target: str | None = None
    status: str | None = None
    snap: Fn | None = None


@dataclass(frozen=True)
class Regime:
    """One set of equations: ``rhs`` and ``outputs(x, u, p, m) -> dict`` of derived signals."""

    name: str
    rhs: Fn
    guards: tuple[Guard, ...]
    outputs: Fn
    coiled: bool


@dataclass(frozen=True)
class HybridModel:
    """Regimes plus how controls are built from the torque: ``controls(x, torque, t, law, p, m)``.

    The first state is the hub rate ω; ``angle_index`` and ``angle_rate_index`` locate the arm
    angle and its rate (deployed-condition and summary); ``check_law(law)`` rejects a law the
    model cannot run (InputError).
    """

    name: str
    state_names: tuple[str, ...]
    regimes: Mapping[str, Regime]
    controls: Fn
    check_law: Fn
    angle_index: int = 1
    angle_rate_index: int = 2

    @property
    def size(self) -> int:
        return len(self.state_names)
