"""Stall detection in hp refinement: a segment whose p-refinement did not pay is halved."""

import numpy as np

from workbench.ocp.model import Mesh
from workbench.ps.refine import STALL_RATIO, stalled_segments


def test_stalled_segments_are_those_raised_in_degree_without_error_reduction():
    before = Mesh((0.0, 0.25, 0.5, 1.0), (5, 5, 5))
    after = Mesh((0.0, 0.25, 0.375, 0.5, 1.0), (8, 5, 5, 9))
    old_errors = np.array([1e-4, 1e-4, 1e-4])
    # segment 0: degree 5 -> 8, error down only 2x (stalled); segments 1-2: new intervals;
    # segment 3: degree 5 -> 9, error down 1000x (p-refinement paid).
    new_errors = np.array([5e-5, 1e-4, 1e-4, 1e-7])
    assert stalled_segments(after, new_errors, (before, old_errors)) == {0}
    just_paid = np.array([0.99 * STALL_RATIO * 1e-4, 1e-4, 1e-4, 1e-7])
    assert stalled_segments(after, just_paid, (before, old_errors)) == frozenset()
    assert stalled_segments(after, new_errors, None) == frozenset()
