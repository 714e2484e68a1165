"""The analytical model calibrated from the FE web (issue 15, item 3): ``[model]
calibrate_from_fe = "fe-arms.toml"`` takes J₀, a(L) and b(L) from the folded FE mesh of that
case file instead of the folding pattern's.

- J₀ = J_hub + Σ m ρ² of every node of the folded mesh, less an uncoiled start's Σ m d²
  (:meth:`FEModel.coiled_inertia`).
- a(L), the mass of the uncoiled part of all arms (Eq. 3.21): the mesh's mass within L of the
  tips along the arms (:class:`~.model.ArmLayout`: a bar's mass spread evenly between its end
  stations, a node's point mass at its station), sampled at every station L_k = k Δ and fitted
  by a(L) = c₀ + c₁ L + c₂ L² (least squares).  The star pattern's a(L) = m_c + m_w L²/L_max²
  is of this form, so a mesh built to it gives it back.
- b(L) = ∫ l dm about the point where the arm leaves the hub (Eq. 3.22, as corrected in
  docs/references.md §1); db/dL = a(L), so b(L) = c₀ L + c₁ L²/2 + c₂ L³/3.
- L_max is the mesh's arm length K Δ, and the hub of the coiled model (Eqs. 3.41–3.43) gets the
  rest of J₀: J_hub = J₀ − a(L_max) r², so that J_hub + a(L_max) r² = J₀.
- Other masses than the mesh's (a Monte-Carlo sample's m_w, m_c): the corner masses sit at the
  tips, so a(L) is m_c plus a web part, and the web part scales with m_w:
  a(L; m_w, m_c) = m_c + (m_w/m_w,mesh) (a(L) − m_c,mesh), likewise b(L) with m_c L.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from workbench.errors import InputError
from workbench.spinweb.fe.model import FEModel, lumped_masses
from workbench.spinweb.patterns import FoldingPattern, register_pattern
from workbench.store.keys import content_hash

FIELD = "[model].calibrate_from_fe"
FIX = 'name an FE case file ([case] kind = "fe"), relative to this case file'


@dataclass(frozen=True)
class Calibration:
    """J₀, a(L) = c₀ + c₁ L + c₂ L² and L_max of a folded FE mesh, and the web and corner masses
    the mesh was built with."""

    initial_inertia: float  # J₀ [kg m²]
    coefficients: tuple[float, float, float]  # c₀ [kg], c₁ [kg/m], c₂ [kg/m²]
    max_length: float  # K Δ [m]
    fit_error: float  # largest |a_fit − a_mesh| at the stations [kg]
    web_mass: float  # m_w of the mesh [kg]
    corner_mass: float  # m_c of the mesh, at the tips [kg]

    def a(self, length, web_mass=None, corner_mass=None):
        """a(L), Eq. 3.21, of the mesh, or for other masses m_w, m_c (module docstring)."""
        c0, c1, c2 = self.coefficients
        return self._for_masses(c0 + c1 * length + c2 * length**2, 1.0, web_mass, corner_mass)

    def b(self, length, web_mass=None, corner_mass=None):
        """b(L) = ∫₀ᴸ a, Eq. 3.22, of the mesh, or for other masses m_w, m_c."""
        c0, c1, c2 = self.coefficients
        mesh = length * (c0 + c1 * length / 2 + c2 * length**2 / 3)
        return self._for_masses(mesh, length, web_mass, corner_mass)

    def web_share(self, web_mass) -> float:
        """m_w / m_w,mesh: the factor on the web part of a(L) and b(L)."""
        return 1.0 if web_mass is None else web_mass / self.web_mass

    def _for_masses(self, mesh, tip_moment, web_mass, corner_mass):
        """The corners' m_c·u (u = 1 in a, L in b) plus the web part scaled to m_w."""
        if web_mass is None and corner_mass is None:
            return mesh
        corners = self.corner_mass if corner_mass is None else corner_mass
        web = mesh - self.corner_mass * tip_moment
        return corners * tip_moment + self.web_share(web_mass) * web

    def hub_inertia(self, hub_radius: float) -> float:
        """J_hub = J₀ − a(L_max) r² of the coiled model."""
        return self.initial_inertia - self.a(self.max_length) * hub_radius**2


def uncoiled_mass(model: FEModel) -> tuple[np.ndarray, np.ndarray]:
    """(L_k, a(L_k)) at every station of the mesh's arms: the mass within L_k of the tips."""
    layout = model.arm_layout
    stations = 0 if layout is None else int(layout.station.max())
    if stations == 0:
        raise InputError(FIELD, "the FE web has no star arms", 'fold it as "coiled" or "arms"')
    station, spacing = layout.station, layout.spacing
    point = model.mass - lumped_masses(model.n_nodes, model.bars, layout.bar_mass)
    lengths = np.arange(stations + 1) * spacing
    sigma = (stations - station) * spacing  # distance from the tip along the arm
    on_arms = station > 0
    ends = station[model.bars]
    moves = ends.max(axis=1) > 0  # bars with an end on an arm leave the hub with it
    near = (stations - ends.max(axis=1)) * spacing
    far = (stations - ends.min(axis=1)) * spacing
    span = np.where(far > near, far - near, 1.0)
    a = np.empty(len(lengths))
    for k, length in enumerate(lengths):
        share = np.where(far > near, np.clip((length - near) / span, 0.0, 1.0), near <= length)
        a[k] = np.sum(point[on_arms & (sigma <= length)]) + np.sum((layout.bar_mass * share)[moves])
    return lengths, a


def calibrate(model: FEModel, web_mass: float, corner_mass: float) -> Calibration:
    """The :class:`Calibration` of a folded FE model built with m_w and m_c (module docstring)."""
    lengths, a = uncoiled_mass(model)
    c2, c1, c0 = np.polyfit(lengths, a, 2)
    fitted = c0 + c1 * lengths + c2 * lengths**2
    return Calibration(
        model.coiled_inertia(),
        (float(c0), float(c1), float(c2)),
        float(lengths[-1]),
        float(np.abs(fitted - a).max()),
        web_mass,
        corner_mass,
    )


def calibrated_pattern(calibration: Calibration, name: str) -> FoldingPattern:
    """A folding pattern with the calibrated a(L), b(L) and L_max, registered as ``name``."""
    _, c1, c2 = calibration.coefficients
    return register_pattern(
        FoldingPattern(
            name=name,
            equations="3.21, 3.22 fitted to the FE mesh",
            deployed_mass=lambda L, c, m: calibration.a(L, c.web_mass, c.corner_mass),
            first_moment=lambda L, c, m: calibration.b(L, c.web_mass, c.corner_mass),
            max_length=lambda p: calibration.max_length,
            line_density=lambda l, L, c: (
                calibration.web_share(c.web_mass) * (c1 + 2 * c2 * (L - l))
            ),
            tip_mass=lambda c: calibration.a(0.0, c.web_mass, c.corner_mass),
        )
    )


def read_fe_case(path: Path) -> dict[str, Any]:
    """The FE case file at ``path``, parsed, without a ``calibrate_from_fe`` of its own; a
    one-line InputError naming :data:`FIELD` when it cannot be read."""
    from workbench.tomlfile import read_toml

    try:
        data = read_toml(path)
    except InputError as error:
        raise InputError(FIELD, str(error), FIX) from None
    model = {k: v for k, v in data.get("model", {}).items() if k != "calibrate_from_fe"}
    return {**data, "model": model}


def fe_calibration(fe_case: Mapping[str, Any], source: str) -> Calibration:
    """The calibration of the FE web of a parsed FE case (``source`` names it in messages; a file
    there is where the case's own relative paths resolve, as :func:`load_case` does it); a
    one-line InputError naming :data:`FIELD` when it is not an FE case with star arms."""
    from workbench.spinweb.case import load_case

    try:
        case = load_case(dict(fe_case), source, kinds=("fe",))
        p = case.physics.parameters
        return calibrate(case.model(), p.web_mass, p.corner_mass)
    except InputError as error:
        if error.where == FIELD:
            raise
        raise InputError(FIELD, str(error), FIX) from None


def calibrated_parameters(
    fe_case: Mapping[str, Any], source: str, hub_radius: float
) -> dict[str, object]:
    """The [parameters] overrides of a calibrated analytical case: the registered pattern's
    name (by the FE case's content, so the same web has one name wherever its file lies), L_max
    and J_hub (:class:`Calibration`) for a hub of radius ``hub_radius``."""
    calibration = fe_calibration(fe_case, source)
    name = f"fe-calibrated:{content_hash(dict(fe_case))[:16]}"
    calibrated_pattern(calibration, name)
    return {
        "pattern": name,
        "max_length": calibration.max_length,
        "hub_inertia": calibration.hub_inertia(hub_radius),
    }
