"""Every folding map keeps all bar lengths (section 3.4.2; issue 6 test 1)."""

import math

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.spinweb.fe.folding import (
    coiled_star,
    complete_star,
    incomplete_star,
    star_fold_angle,
)
from workbench.spinweb.fe.mesh import square_net

NET = square_net(100.0, 2.5)


def _relative_length_error(positions, keep=None):
    d = positions[NET.bars[:, 0]] - positions[NET.bars[:, 1]]
    error = np.abs(np.linalg.norm(d, axis=1) / NET.mesh_width - 1.0)
    return error[keep].max() if keep is not None else error.max()


def _web_bars(folded):
    """Bars with at least one end off the rigid hub (the others are part of the hub)."""
    return ~(folded.attached[NET.bars[:, 0]] & folded.attached[NET.bars[:, 1]])


@pytest.mark.parametrize("theta", [math.pi, 2.5, 1.3, 0.4, 0.0])
def test_complete_star_keeps_lengths(theta):
    assert _relative_length_error(complete_star(NET, theta)) < 1e-9


def test_complete_star_is_identity_when_deployed_and_flat_fold_on_diagonals():
    assert np.allclose(complete_star(NET, math.pi), NET.positions, atol=1e-12)
    folded = complete_star(NET, 0.0)
    # θ = 0: every node lies on a diagonal at the radius |x₀| of its sector frame (Eq. 3.69–3.70)
    assert np.allclose(np.abs(folded[:, 0]), np.abs(folded[:, 1]), atol=1e-9)


def test_fold_angle_joins_neighbouring_sectors():
    """Eq. 3.71 solves cos φ − tan(π/n) sin φ = sin(θ/2) (side lines of both sectors coincide)."""
    for theta in np.linspace(0.0, math.pi, 7):
        phi = star_fold_angle(theta)
        assert math.cos(phi) - math.sin(phi) == pytest.approx(math.sin(theta / 2), abs=1e-12)


@pytest.mark.parametrize("circular", [False, True])
def test_incomplete_star_keeps_lengths(circular):
    folded = incomplete_star(NET, circular=circular)
    assert _relative_length_error(folded.positions, _web_bars(folded)) < 1e-9
    assert folded.attached.sum() == 25  # the two deployed inner rings: 5 × 5 nodes


def test_circular_centre_is_the_16_gon_of_side_delta():
    folded = incomplete_star(NET, circular=True)
    ring = np.max(np.abs(NET.lattice), axis=1) == 2
    radii = np.linalg.norm(folded.positions[ring, :2], axis=1)
    assert np.allclose(radii, 2.5 / (2 * math.sin(math.pi / 16)), rtol=1e-12)


@pytest.mark.parametrize("perturbation,seed", [(0.0, None), (0.3, 7)])
def test_coiled_arms_keep_lengths_and_stay_outside_the_hub(perturbation, seed):
    folded = coiled_star(NET, separation=0.01, perturbation=perturbation, seed=seed)
    assert _relative_length_error(folded.positions, _web_bars(folded)) < 1e-9
    radii = np.linalg.norm(folded.positions[~folded.attached, :2], axis=1)
    assert radii.min() >= folded.attachment_radius * (1 - 1e-12)
    assert radii.min() > 6.3  # outside the default hub cylinder


def test_perturbation_is_seeded_and_breaks_symmetry():
    a = coiled_star(NET, perturbation=0.3, seed=3).positions
    b = coiled_star(NET, perturbation=0.3, seed=3).positions
    symmetric = coiled_star(NET).positions
    assert np.array_equal(a, b)
    assert np.abs(a - symmetric).max() > 0.1


def test_mesh_width_must_divide_the_half_side():
    with pytest.raises(InputError, match="mesh_width"):
        square_net(100.0, 3.0)
