"""Common zeros on [0, 1]^2 by Bernstein subdivision (``poly.subdivision``), many pairs at once.

Truth: pairs built from known factors, so their common zeros are known in closed form; the
pairs of one shape are subdivided together and must each get exactly their own zeros.
"""
import numpy as np
import pytest

from freecad_cagd.core.poly.dense import multiply2
from freecad_cagd.core.poly.subdivision import common_zeros, common_zeros_of


def _lin(a, b, c):
    """Power coefficients [i, j] of a + b s + c t (2 x 2)."""
    return np.array([[a, c], [b, 0.0]])


def _pair(zeros):
    """(G1, G2) whose common zeros are exactly ``zeros`` (one or two): G1 = prod_k (s - s_k) and
    G2 = t - l(s), with l the line through the zeros (horizontal through a single one)."""
    (s0, t0), (s1, t1) = zeros if len(zeros) == 2 else (zeros[0], (zeros[0][0] + 0.5, zeros[0][1]))
    g1 = _lin(-s0, 1.0, 0.0)
    if len(zeros) == 2:
        g1 = multiply2(g1, _lin(-s1, 1.0, 0.0))
    slope = (t1 - t0) / (s1 - s0)
    g2 = _lin(-(t0 - slope * s0), -slope, 1.0)
    return g1, g2


CASES = [[(0.3, 0.6)], [(0.25, 0.2), (0.75, 0.9)], [(0.1, 0.15), (0.6, 0.4)], [(0.45, 0.55)], [(1.4, 0.5)]]


def test_each_pair_gets_its_own_zeros_when_solved_together():
    pairs = [_pair(z) for z in CASES]
    together = common_zeros_of(pairs)
    for zeros, found, (g1, g2) in zip(CASES, together, pairs):
        inside = sorted(z for z in zeros if 0 <= z[0] <= 1 and 0 <= z[1] <= 1)
        got = sorted((s, t) for s, t, ok, _size in found)
        assert len(got) == len(inside), (zeros, found)
        for (s, t), (se, te) in zip(got, inside):
            assert s == pytest.approx(se, abs=1e-10) and t == pytest.approx(te, abs=1e-10)
        assert all(ok for *_x, ok, _size in found)
        for s, t, _ok, _size in found:  # genuine zeros of this pair (numpy's own evaluation)
            assert abs(np.polynomial.polynomial.polyval2d(s, t, g1)) <= 1e-12
            assert abs(np.polynomial.polynomial.polyval2d(s, t, g2)) <= 1e-12


def test_a_pair_without_common_zeros_gets_none():
    g1 = _lin(-0.5, 1.0, 0.0)  # s = 0.5
    g2 = _lin(-2.0, 0.0, 1.0)  # t = 2: outside the square
    assert common_zeros_of([(g1, g2), _pair([(0.3, 0.6)])])[0] == []
    assert common_zeros(g1, g2) == []
