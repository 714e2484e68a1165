"""The typed result of a forward simulation (``.status``, ``.message``, ``.to_dataframe()``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from workbench.results import SimulationStatus

#: Status values (``workbench.results.SimulationStatus``): "ok", "hub_reversed" (ω changed
#: sign), "recoiled" (straight arms coiled again, or spools reeled in), "diverged" (blow-up,
#: step/wall-time cap; time reached in message).
STATUSES = ("ok", "hub_reversed", "recoiled", "diverged")


@dataclass(frozen=True)
class SimulationEvent:
    """Something that happened at time ``t``: a regime switch, hub reversal, deployment, stop."""

    t: float
    kind: str
    regime: str
    detail: str = ""

    def as_dict(self) -> dict:
        return {"t": self.t, "kind": self.kind, "regime": self.regime, "detail": self.detail}


@dataclass
class SimulationResult:
    """Time histories of one run; arrays share the time axis ``t`` (switch times appear twice)."""

    status: SimulationStatus
    message: str
    model: str
    law: str
    t: np.ndarray
    states: dict[str, np.ndarray]
    torque: np.ndarray
    length: np.ndarray
    tension: np.ndarray
    angular_momentum: np.ndarray
    energy: np.ndarray
    torque_impulse: np.ndarray
    torque_work: np.ndarray
    regime: np.ndarray
    events: list[SimulationEvent] = field(default_factory=list)
    law_parameters: dict = field(default_factory=dict)

    @property
    def success(self) -> bool:
        """The run finished (did not diverge); a recoil or hub reversal is for requirements."""
        return self.status != "diverged"

    @property
    def power(self) -> np.ndarray:
        """P = M ω (Eq. 3.5)."""
        return self.torque * self.states["omega"]

    @property
    def omega(self) -> np.ndarray:
        return self.states["omega"]

    @property
    def t_reached(self) -> float:
        return float(self.t[-1]) if self.t.size else float("nan")

    def event_times(self, kind: str) -> list[float]:
        return [event.t for event in self.events if event.kind == kind]

    @property
    def straight_time(self) -> float | None:
        """First time the arms became straight (arm deployment time), None if never."""
        switches = [e.t for e in self.events if e.kind == "regime" and e.regime == "straight"]
        return switches[0] if switches else None

    def to_dataframe(self) -> pd.DataFrame:
        frame = pd.DataFrame({"t": self.t, **self.states})
        frame["torque"] = self.torque
        frame["L"] = self.length
        frame["tension"] = self.tension
        frame["power"] = self.power
        frame["angular_momentum"] = self.angular_momentum
        frame["energy"] = self.energy
        frame["regime"] = self.regime
        return frame

    def figure(self):
        """Plotly figure: ω, the arm angle, the torque and L against time, switches marked."""
        from plotly.subplots import make_subplots

        names = list(self.states)
        rows = [(names[0], self.omega, "ω [rad/s]"), (names[1], self.states[names[1]], "[rad]")]
        rows += [("torque", self.torque, "M [N m]"), ("L", self.length, "L [m]")]
        fig = make_subplots(rows=len(rows), cols=1, shared_xaxes=True, vertical_spacing=0.04)
        for row, (name, values, unit) in enumerate(rows, start=1):
            fig.add_scatter(x=self.t, y=values, name=name, row=row, col=1)
            fig.update_yaxes(title_text=unit, row=row, col=1)
        for event in self.events:
            if event.kind == "regime":
                fig.add_vline(x=event.t, line_dash="dot", line_color="gray")
        fig.update_xaxes(title_text="t [s]", row=len(rows), col=1)
        fig.update_layout(title=f"{self.model}, law {self.law}: {self.status}")
        return fig

    def summary(self) -> dict:
        """The one-line figures the CLI prints with ``--json`` (plain floats and lists)."""
        angle_name = "alpha" if "alpha" in self.states else "phi"

        def last(values: np.ndarray) -> float | None:
            return float(values[-1]) if values.size else None

        def extreme(values: np.ndarray) -> float | None:
            return float(np.max(np.abs(values))) if values.size else None

        return {
            "status": self.status,
            "message": self.message,
            "model": self.model,
            "law": self.law,
            "law_parameters": self.law_parameters,
            "t_end": self.t_reached,
            "omega_min": float(np.min(self.omega)) if self.t.size else None,
            "omega_final": last(self.omega),
            "alpha_final": last(self.states[angle_name]),
            "torque_peak": extreme(self.torque),
            "power_peak": extreme(self.power),
            "angular_momentum_final": last(self.angular_momentum),
            "straight_time": self.straight_time,
            "events": [event.as_dict() for event in self.events],
        }
