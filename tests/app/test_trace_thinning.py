"""Long trajectories are thinned to at most MAX_POINTS_PER_TRACE samples per plotted trace."""

import numpy as np

from app.figures import MAX_POINTS_PER_TRACE, thinned


def test_thinned_trace_is_an_exact_subset_with_both_ends():
    t = np.linspace(0.0, 200.0, 48_017)
    kept = thinned(t)
    assert len(kept) <= MAX_POINTS_PER_TRACE + 1
    assert kept[0] == t[0] and kept[-1] == t[-1]
    assert np.all(np.isin(kept, t)) and np.all(np.diff(kept) > 0)
    # An even stride: the largest gap is one stride of the original spacing (the last may be less).
    stride = -(-len(t) // MAX_POINTS_PER_TRACE)
    np.testing.assert_allclose(np.max(np.diff(kept)), stride * (t[1] - t[0]), rtol=1e-9)


def test_short_traces_are_sent_whole():
    t = np.arange(MAX_POINTS_PER_TRACE, dtype=float)
    assert thinned(t) is t
