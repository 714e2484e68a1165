"""The shell element registry: names, bending parts and the error for an unknown name."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.shells import bending
from workbench.shells.assembly import ShellBatch
from workbench.shells.benchmarks import scordelis_lo
from workbench.shells.elements import ELEMENTS, SHELL_ELEMENTS, shell_element


def test_every_element_is_described_and_only_morley_carries_rotations():
    assert ELEMENTS == tuple(SHELL_ELEMENTS)
    assert all(shell_element(name).description for name in ELEMENTS)
    assert [name for name in ELEMENTS if not shell_element(name).rotation_free] == ["morley"]


def test_hybrid_is_phaal_calladine_inside_and_sabourin_brunet_on_boundary_elements():
    batch = ShellBatch(scordelis_lo(4))
    codes = batch.stacked.edge_codes
    on_boundary = np.any(codes != 0, axis=1)
    assert on_boundary.any() and not on_boundary.all()
    hybrid = shell_element("hybrid").curvature_matrix(batch.geometry, codes)
    inside = bending.phaal_calladine_matrix(batch.geometry)
    edge = bending.sabourin_brunet_matrix(batch.geometry)
    assert np.array_equal(hybrid[~on_boundary], inside[~on_boundary])
    assert np.array_equal(hybrid[on_boundary], edge[on_boundary])


def test_unknown_element_is_a_one_line_input_error():
    with pytest.raises(InputError, match="unknown element 'kirchhoff'") as error:
        shell_element("kirchhoff")
    assert "--elements" in str(error.value) and "\n" not in str(error.value)
