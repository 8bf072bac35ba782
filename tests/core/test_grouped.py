"""``core.grouped.maximum_at`` against numpy's own ``np.maximum.at`` (fixed seed)."""
import numpy as np

from freecad_cagd.core.grouped import maximum_at


def test_maximum_at_gives_numpys_maxima_for_sorted_unsorted_and_empty_indices():
    rng = np.random.default_rng(7)
    for sort in (True, False):
        index = rng.integers(0, 40, 500)
        if sort:
            index = np.sort(index)
        values = rng.normal(size=500)
        values[rng.integers(0, 500, 5)] = np.inf
        start = rng.normal(size=50)
        want = start.copy()
        np.maximum.at(want, index, values)
        got = maximum_at(start.copy(), index, values)
        assert np.array_equal(got, want)
    untouched = rng.normal(size=5)
    assert np.array_equal(maximum_at(untouched.copy(), np.zeros(0, int), np.zeros(0)), untouched)


def test_maximum_at_propagates_nan_like_numpy():
    want = np.zeros(3)
    np.maximum.at(want, [1, 1, 2], [np.nan, 1.0, 2.0])
    got = maximum_at(np.zeros(3), [1, 1, 2], [np.nan, 1.0, 2.0])
    assert np.array_equal(np.isnan(got), np.isnan(want)) and got[2] == want[2] == 2.0
