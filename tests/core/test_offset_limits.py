"""d-offsets at critical and extreme distances (issue 9), against closed forms.

Truth: the offset of a circle of radius r at distance d is the circle of radius r + d
outside and r - d inside (a point at d = r, nothing beyond); the inner offset of the
ellipse (2 cos t, sin t) at its smallest radius of curvature 1/2 is checked against the
distance to the ellipse by dense sampling refined by golden section; the offset of a
polyline against the exact distance to its segments.
"""
import math

import numpy as np
import pytest
import sympy as sp

from freecad_cagd.core import budget
from freecad_cagd.core.offsets.pieces import chain_pieces, piece_from_expressions, piece_from_segment
from freecad_cagd.core.offsets.trim import offset_chains

T = sp.Symbol("t")
TOL = 1e-6


def circle(radius=1.0):
    return chain_pieces([piece_from_expressions(radius * sp.cos(T), radius * sp.sin(T), (0, 2 * math.pi))], 1e-9)


def offset(chains, d, side, tol=TOL, join="round"):
    with budget.limited(timeout=60):
        return offset_chains(chains, d, side, join, tol)


def radii(result):
    return np.concatenate([np.hypot(*ch.points().T) for ch in result.chains])


@pytest.mark.parametrize("d", [1.0, 0.9999999999999989, 1.0 + 1e-12, 1.0 - 1e-12])
def test_circle_offset_inwards_by_its_radius_is_its_centre(d):
    result = offset(circle(), d, "left")
    assert result.chains == []
    (component, side, point), = result.points
    assert component == 0 and side == "left"
    assert math.hypot(*point) <= TOL
    assert any("single point" in m for m in result.messages)


def test_both_sides_at_the_critical_distance():
    result = offset(circle(), 1.0, "both")
    assert len(result.chains) == 1 and result.chains[0].closed
    assert np.abs(radii(result) - 2.0).max() <= TOL
    assert len(result.points) == 1


@pytest.mark.parametrize("gap", [1e-4, 1e-3, 0.1])
def test_near_the_critical_distance_the_inner_offset_is_a_small_circle(gap):
    result = offset(circle(), 1.0 - gap, "left")
    assert len(result.chains) == 1 and result.points == []
    assert np.abs(radii(result) - gap).max() <= TOL


@pytest.mark.parametrize("excess", [1e-4, 0.5, 10.0])
def test_beyond_the_critical_distance_the_inside_vanishes(excess):
    result = offset(circle(), 1.0 + excess, "left")
    assert result.chains == [] and result.points == []
    assert "vanishes" in result.messages[-1] and "inside" in result.messages[-1]


@pytest.mark.parametrize("d", [1e6, 1e300])
def test_large_distances_outwards_give_the_circle_inwards_vanish(d):
    outside = offset(circle(), d, "right")
    assert len(outside.chains) == 1
    assert outside.tolerance <= 1e-8 * d  # the raised tolerance is reported and small
    assert np.abs(radii(outside) - (1.0 + d)).max() <= outside.tolerance + 4 * np.finfo(float).eps * d
    assert any("instead" in m for m in outside.messages)
    inside = offset(circle(), d, "left")
    assert inside.chains == [] and "vanishes" in inside.messages[-1]


def ellipse_distance(q):
    t = np.linspace(0, 2 * math.pi, 20001)
    P = np.column_stack([2 * np.cos(t), np.sin(t)])
    best = np.array([np.argmin(((P - p) ** 2).sum(1)) for p in q])
    a, b = t[best] - 4e-4, t[best] + 4e-4
    g = (math.sqrt(5) - 1) / 2

    def f(s):
        return np.hypot(2 * np.cos(s) - q[:, 0], np.sin(s) - q[:, 1])
    for _ in range(50):
        c, e = b - g * (b - a), a + g * (b - a)
        left = f(c) < f(e)
        b, a = np.where(left, e, b), np.where(left, a, c)
    return f(0.5 * (a + b))


def test_ellipse_inner_offset_at_its_smallest_radius_of_curvature():
    chains = chain_pieces([piece_from_expressions(2 * sp.cos(T), sp.sin(T), (0, 2 * math.pi))], 1e-9)
    result = offset(chains, 0.5, "left")
    pts = np.vstack([ch.points() for ch in result.chains])
    assert np.abs(ellipse_distance(pts) - 0.5).max() <= 4 * TOL


def segment_distance(q, polyline):
    A, B = polyline[:-1], polyline[1:]
    AB = B - A
    u = np.clip(np.einsum("qij,ij->qi", q[:, None] - A, AB) / np.einsum("ij,ij->i", AB, AB), 0, 1)
    D = q[:, None] - A - u[..., None] * AB
    return np.sqrt((D ** 2).sum(-1)).min(1)


def test_pieces_meeting_across_a_small_gap_are_bridged():
    """Ends 1e-8 apart chain together (gap 1e-6); the offsets' starts and ends then differ
    and need a bridge: that used to recurse without end (RecursionError on the torus)."""
    corners = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]])
    pieces = [piece_from_segment(corners[0], corners[1]),
              piece_from_segment(corners[1] + [0.0, 1e-8], corners[2])]
    chains = chain_pieces(pieces, 1e-6)
    result = offset(chains, 0.25, "both", join="round")
    pts = np.vstack([ch.points() for ch in result.chains])
    assert np.abs(segment_distance(pts, corners) - 0.25).max() <= 1e-6


# closed polylines that cross themselves (found by a 120-case fuzz run): their left is not
# one bounded inside, so d beyond half their box's smaller side must not drop that side
CROSSING = [
    ([(-0.3095, -0.9198), (0.9026, -2.138), (0.768, -2.6052), (1.0291, -1.7116), (0.0961, -1.6599)],
     1.3119875930466427, "both", "sharp"),
    ([(-0.0704, -0.5616), (-2.4947, 0.2125), (-2.8673, -0.6663), (-2.1904, 0.0739), (-1.3154, -0.1496),
      (-0.7222, -0.671)], 0.842380423806699, "right", "round"),
]


def closed_polyline_distance(q, V):
    """Exact distance from points ``q`` to the closed polyline through ``V``."""
    A, B = V, np.roll(V, -1, axis=0)
    AB = B - A
    u = np.clip(np.einsum("qij,ij->qi", q[:, None] - A, AB) / np.einsum("ij,ij->i", AB, AB), 0, 1)
    D = q[:, None] - A - u[..., None] * AB
    return np.hypot(D[..., 0], D[..., 1]).min(axis=1)


@pytest.mark.parametrize("V, d, side, join", CROSSING)
def test_self_crossing_closed_polyline_offset_is_at_distance_d(V, d, side, join):
    V = np.array(V)
    pieces = [piece_from_segment(a, b) for a, b in zip(V, np.roll(V, -1, axis=0))]
    result = offset(chain_pieces(pieces, 1e-9), d, side, join=join)
    assert result.chains
    for chain in result.chains:
        P = chain.points()
        Q = (P[:-1, None] + np.linspace(0, 1, 9)[None, :, None] * np.diff(P, axis=0)[:, None]).reshape(-1, 2)
        assert closed_polyline_distance(Q, V).min() >= d - 4 * TOL


def _brute_crossing(polylines):
    """Whether two segments of the polylines, not neighbours on one, properly cross (signs of
    the four orientation tests), pair by pair."""
    segs = [(k, i, P[i], P[i + 1]) for k, P in enumerate(polylines) for i in range(len(P) - 1)]
    def orient(a, b, c):
        return np.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    for x, (k1, i1, a, b) in enumerate(segs):
        for k2, i2, c, d in segs[x + 1:]:
            if k1 == k2 and abs(i1 - i2) <= 1:
                continue
            if orient(a, b, c) * orient(a, b, d) < 0 and orient(c, d, a) * orient(c, d, b) < 0:
                return True
    return False


@pytest.mark.parametrize("centres, crossing", [
    (((0.0, 0.0), (5.0, 0.0)), False),  # boxes apart: no search
    (((0.0, 0.0), (1.5, 0.6)), False),  # boxes overlap, arcs apart
    (((0.0, 0.0), (0.3, -0.5)), True),  # the arcs cross
])
def test_open_chains_cross_where_their_samples_do(centres, crossing):
    """``SourceExtent.crossing`` of two open arcs (radius 1, a third of a turn each) against a
    pair-by-pair test of their sample polylines."""
    from freecad_cagd.core.offsets.limits import SourceExtent
    chains = chain_pieces([piece_from_expressions(cx + sp.cos(T), cy + sp.sin(T), (0.2, 0.2 + 2 * math.pi / 3))
                           for cx, cy in centres], 1e-9)
    extent = SourceExtent(chains, TOL)
    polylines = [np.vstack([s.P for s in chain.samples(TOL)]) for chain in chains]
    assert _brute_crossing([P[::25] if len(P) > 400 else P for P in polylines]) == crossing
    assert extent.crossing() == crossing
