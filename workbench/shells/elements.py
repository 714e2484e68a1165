"""The shell elements of paper 4 by name: CST membrane plus an RF (or Morley) bending part."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError
from workbench.shells import bending
from workbench.shells.geometry import ElementGeometry

CurvatureMatrix = Callable[[ElementGeometry], np.ndarray]


@dataclass(frozen=True)
class ShellElement:
    """One element: its name, a one-line description and its bending part.

    ``interior`` gives the ``(E, 3, 3)`` hinge-to-curvature matrices ``C`` of an RF element
    (:mod:`workbench.shells.bending`), ``boundary`` replaces them on elements with a boundary
    edge where given; without ``interior`` the element is Morley's, with mid-edge rotation DOFs.
    """

    name: str
    description: str
    interior: CurvatureMatrix | None
    boundary: CurvatureMatrix | None = None

    @property
    def rotation_free(self) -> bool:
        """Whether the element has translations only (all but Morley's plate)."""
        return self.interior is not None

    def curvature_matrix(self, geometry: ElementGeometry, edge_codes: np.ndarray) -> np.ndarray:
        """``C`` of every element; ``edge_codes`` ``(E, 3)`` are nonzero on boundary edges."""
        inside = self.interior(geometry)
        if self.boundary is None:
            return inside
        on_boundary = np.any(edge_codes != 0, axis=1)
        return np.where(on_boundary[:, None, None], self.boundary(geometry), inside)


#: Elements by name, in the order reports list them.
SHELL_ELEMENTS: dict[str, ShellElement] = {
    element.name: element
    for element in (
        ShellElement(
            "phaal-calladine",
            "Phaal-Calladine, patch quadratic, mirror fictitious nodes on boundaries",
            bending.phaal_calladine_matrix,
        ),
        ShellElement(
            "sabourin-brunet",
            "Sabourin-Brunet, constant curvature normal to each edge",
            bending.sabourin_brunet_matrix,
        ),
        ShellElement(
            "onate-cervera", "Onate-Cervera BST, mean edge gradients", bending.onate_cervera_matrix
        ),
        ShellElement(
            "guo",
            "Guo et al., Morley curvature with estimated mid-edge rotations",
            bending.guo_matrix,
        ),
        ShellElement("morley", "Morley plate with mid-edge rotation DOFs (reference)", None),
        ShellElement(
            "hybrid",
            "Phaal-Calladine inside, Sabourin-Brunet on boundary elements (paper 4)",
            bending.phaal_calladine_matrix,
            bending.sabourin_brunet_matrix,
        ),
    )
}

#: Element names, in the order reports list them.
ELEMENTS: tuple[str, ...] = tuple(SHELL_ELEMENTS)


def shell_element(name: str) -> ShellElement:
    """The element called ``name``, else a one-line :class:`InputError`."""
    try:
        return SHELL_ELEMENTS[name]
    except KeyError:
        raise InputError(
            "--elements", f"unknown element {name!r}", f"use {', '.join(ELEMENTS)}"
        ) from None
