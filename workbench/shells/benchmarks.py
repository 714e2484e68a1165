"""The shell obstacle course of paper 4 (Belytschko et al. 1985, Raasch hook, square plates).

Reference values are those of docs/references.md §5.  Symmetry is used wherever the problem
has it; every builder takes the mesh density ``N`` (elements along the shorter mesh side) and
returns a :class:`ShellProblem` on a structured mesh, whose parameter coordinates can be
perturbed (:func:`workbench.shells.mesh.perturbed_parameters`) and mapped by ``mesh.surface``.
"""

from __future__ import annotations

import numpy as np

from workbench.errors import InputError
from workbench.shells.mesh import rectangle_grid, triangle_grid
from workbench.shells.problem import Material, ShellProblem, SideCondition

#: Square plate centre deflection coefficients w L^-4 D / q (Timoshenko), nu = 0.3.
PLATE_COEFFICIENT = {"simply": 0.004062, "clamped": 0.0012653}


def square_plate(density: int, support: str = "simply") -> ShellProblem:
    """Quarter of a unit square plate under uniform load, symmetry on x = 0 and y = 0.

    L = 1 m, t = 0.01 m, E = 1e7 Pa, nu = 0.3, q = 1 Pa; reference ``0.004062 q L^4 / D``
    (simply supported) or ``0.0012653 q L^4 / D`` (clamped) at the centre.
    """
    if support not in PLATE_COEFFICIENT:
        raise InputError("square plate support", f"{support!r}", "use 'simply' or 'clamped'")
    side = 1.0
    material = Material(1e7, 0.3, 0.01)

    def surface(p):
        return np.stack([0.5 * side * p[..., 0], 0.5 * side * p[..., 1], 0 * p[..., 0]], -1)

    edge = SideCondition(support, (2,) if support == "simply" else (0, 1, 2))
    return ShellProblem(
        name=f"{support} plate" if support == "clamped" else "simply supported plate",
        mesh=rectangle_grid(density, density, surface),
        material=material,
        sides={
            1: SideCondition("symmetry", (0,)),
            4: SideCondition("symmetry", (1,)),
            2: edge,
            8: edge,
        },
        area_load=(0.0, 0.0, 1.0),
        probe_point=(0.0, 0.0, 0.0),
        probe_direction=(0.0, 0.0, 1.0),
        reference=PLATE_COEFFICIENT[support] * side**4 / material.bending_stiffness,
    )


def _cylinder_surface(radius: float, length: float, angle: float):
    def surface(p):
        phi = angle * p[..., 1]
        return np.stack([length * p[..., 0], radius * np.sin(phi), radius * np.cos(phi)], -1)

    return surface


def scordelis_lo(density: int) -> ShellProblem:
    """Scordelis--Lo roof, quarter model: diaphragm at x = 0, symmetry at x = L/2 and the crown.

    R = 25, L = 50, t = 0.25, E = 4.32e8, nu = 0, 40 deg, self-weight 90 per area; reference
    vertical displacement 0.3024 at the middle of the free edge.
    """
    radius, length, angle = 25.0, 50.0, np.deg2rad(40.0)
    return ShellProblem(
        name="Scordelis-Lo roof",
        mesh=rectangle_grid(density, density, _cylinder_surface(radius, length / 2, angle)),
        material=Material(4.32e8, 0.0, 0.25),
        sides={
            1: SideCondition("simply", (1, 2)),
            2: SideCondition("symmetry", (0,)),
            4: SideCondition("symmetry", (1,)),
            8: SideCondition("free"),
        },
        area_load=(0.0, 0.0, -90.0),
        probe_point=(length / 2, radius * np.sin(angle), radius * np.cos(angle)),
        probe_direction=(0.0, 0.0, -1.0),
        reference=0.3024,
    )


def pinched_cylinder(density: int) -> ShellProblem:
    """Pinched cylinder with end diaphragms, one eighth: R = 300, L = 600, t = 3, E = 3e6,
    nu = 0.3, P = 1 (P/4 in the model); reference radial deflection 1.8248e-5 under the load."""
    radius, length = 300.0, 600.0
    return ShellProblem(
        name="pinched cylinder",
        mesh=rectangle_grid(density, density, _cylinder_surface(radius, length / 2, np.pi / 2)),
        material=Material(3e6, 0.3, 3.0),
        sides={
            1: SideCondition("simply", (1, 2)),
            2: SideCondition("symmetry", (0,)),
            4: SideCondition("symmetry", (1,)),
            8: SideCondition("symmetry", (2,)),
        },
        point_loads=(((length / 2, 0.0, radius), (0.0, 0.0, -0.25)),),
        probe_point=(length / 2, 0.0, radius),
        probe_direction=(0.0, 0.0, -1.0),
        reference=1.8248e-5,
    )


def pinched_hemisphere(density: int) -> ShellProblem:
    """Full pinched hemisphere, one quarter (an octant of the sphere, meshed by projecting a
    structured grid of the plane x + y + z = 1, so elements are of unequal size as in Fig. 4.7).

    R = 10, t = 0.04, E = 6.825e7, nu = 0.3, loads +-2 on the free equator (1 in the model);
    normalised by the full-hemisphere value 0.0924.  The pole is held vertically.
    """
    radius = 10.0

    def surface(p):
        point = np.stack([p[..., 0], p[..., 1], 1.0 - p[..., 0] - p[..., 1]], -1)
        return radius * point / np.linalg.norm(point, axis=-1, keepdims=True)

    return ShellProblem(
        name="pinched hemisphere",
        mesh=triangle_grid(density, surface),
        material=Material(6.825e7, 0.3, 0.04),
        sides={
            1: SideCondition("symmetry", (0,)),
            2: SideCondition("symmetry", (1,)),
            4: SideCondition("free"),
        },
        point_loads=(((radius, 0.0, 0.0), (1.0, 0.0, 0.0)), ((0.0, radius, 0.0), (0, -1.0, 0))),
        fixed_points=(((0.0, 0.0, radius), (2,)),),
        probe_point=(radius, 0.0, 0.0),
        probe_direction=(1.0, 0.0, 0.0),
        reference=0.0924,
    )


def raasch_hook(density: int) -> ShellProblem:
    """Raasch hook: arc R1 = 14 over 60 deg (clamped end) then reverse arc R2 = 46 over 150 deg,
    width 20, t = 2, E = 3300, nu = 0.35, unit shear across the width at the free end;
    reference tip displacement 5.02 (Knight 1997) at mid-width.  Mesh 6N x N.

    Choice: the second arc curves the other way (centres on opposite sides, an S-shaped strip);
    The reference data do not fix the sense.  The clamped end holds all translations and takes the
    mirror (zero-slope) bending rule.
    """
    r1, r2, width = 14.0, 46.0, 20.0
    arc1, arc2 = r1 * np.pi / 3, r2 * 5 * np.pi / 6
    centre2 = (r1 + r2) * np.array([np.cos(np.pi / 3), np.sin(np.pi / 3)])

    def centreline(s):
        alpha = s / r1
        beta = 4 * np.pi / 3 - (s - arc1) / r2
        first = np.stack([r1 * np.cos(alpha), r1 * np.sin(alpha)], -1)
        second = centre2 + r2 * np.stack([np.cos(beta), np.sin(beta)], -1)
        return np.where((s <= arc1)[..., None], first, second)

    def surface(p):
        plane = centreline(p[..., 0] * (arc1 + arc2))
        return np.concatenate([plane, width * p[..., 1:2]], -1)

    tip = centreline(np.array(arc1 + arc2))
    return ShellProblem(
        name="Raasch hook",
        mesh=rectangle_grid(6 * density, density, surface),
        material=Material(3300.0, 0.35, 2.0),
        sides={1: SideCondition("clamped", (0, 1, 2))},
        edge_load={2: (0.0, 0.0, 1.0 / width)},
        probe_point=(tip[0], tip[1], width / 2),
        probe_direction=(0.0, 0.0, 1.0),
        reference=5.02,
    )


#: The obstacle course: name -> builder(density).
BENCHMARKS = {
    "scordelis-lo": scordelis_lo,
    "pinched-cylinder": pinched_cylinder,
    "pinched-hemisphere": pinched_hemisphere,
    "raasch-hook": raasch_hook,
    "simply-supported-plate": lambda n: square_plate(n, "simply"),
    "clamped-plate": lambda n: square_plate(n, "clamped"),
}
