"""Trimmed d-offsets and critical distances (core, no FreeCAD), against closed forms.

Distances are checked against independent truth: the exact foot points of the
parabola (roots of the cubic ``4t^3 + (2 - 4y)t - 2x = 0``), circles, and a
densely sampled + golden-section-refined B-spline.
"""
import math

import numpy as np
import pytest
import sympy as sp

from freecad_cagd.core import BSplineCurve
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.offsets.critical import critical_distances
from freecad_cagd.core.offsets.pieces import (ImplicitCurve, chain_pieces, piece_from_bspline,
                                            piece_from_expressions, piece_from_implicit,
                                            split_at_corners)
from freecad_cagd.core.offsets.trim import offset_chains

TOL = 1e-5
T = sp.Symbol("t")


def check_points(result):
    """Vertices and segment midpoints of every output part."""
    out = []
    for pts, _kind in (part for ch in result.chains for part in ch.parts):
        out.append(pts)
        out.append(0.5 * (pts[1:] + pts[:-1]))
    return np.vstack(out)


def polyline_distance(q, result):
    segs = np.vstack([np.column_stack([p[:-1], p[1:]]) for ch in result.chains for p, _ in ch.parts])
    A, B = segs[:, :2], segs[:, 2:]
    AB = B - A
    L2 = np.maximum(np.einsum("ij,ij->i", AB, AB), 1e-300)
    out = []
    for k in range(0, len(q), 200):
        Q = q[k:k + 200, None, :]
        u = np.clip(np.einsum("qij,ij->qi", Q - A, AB) / L2, 0, 1)
        D = Q - A - u[..., None] * AB
        out.append(np.sqrt(np.einsum("qij,qij->qi", D, D).min(axis=1)))
    return np.concatenate(out)


def parabola_distance(q, lo=-2.0, hi=2.0):
    """Exact distance to (t, t^2), t in [lo, hi]: the foot points solve 4t^3 + (2 - 4y)t - 2x = 0
    (eigenvalues of the companion matrices, all points at once) or are the end points."""
    q = np.asarray(q, float)
    comp = np.zeros((len(q), 3, 3))
    comp[:, 1, 0] = comp[:, 2, 1] = 1.0
    comp[:, 0, 1] = -(2.0 - 4.0 * q[:, 1]) / 4.0
    comp[:, 0, 2] = 2.0 * q[:, 0] / 4.0
    roots = np.linalg.eigvals(comp)
    ts = np.where(np.abs(roots.imag) < 1e-6, np.clip(roots.real, lo, hi), lo)
    ts = np.column_stack([ts, np.full(len(q), lo), np.full(len(q), hi)])
    return np.hypot(ts - q[:, :1], ts ** 2 - q[:, 1:]).min(axis=1)


def curve_distance(evaluate, domain, q, coarse=4000):
    """Distance from q to a parametric curve: best of dense samples, refined by golden section."""
    t = np.linspace(domain[0], domain[1], coarse)
    P = evaluate(t)
    best = np.concatenate([np.argmin(((q[k:k + 200, None, :] - P[None]) ** 2).sum(-1), axis=1)
                           for k in range(0, len(q), 200)])
    h = (domain[1] - domain[0]) / (coarse - 1)
    a = np.clip(t[best] - h, *domain)
    b = np.clip(t[best] + h, *domain)
    g = (math.sqrt(5) - 1) / 2

    def f(s):
        return np.hypot(*(evaluate(s) - q).T)
    for _ in range(60):
        c, d = b - g * (b - a), a + g * (b - a)
        left = f(c) < f(d)
        b = np.where(left, d, b)
        a = np.where(left, a, c)
    return f(0.5 * (a + b))


def assert_true_offset(result, dist_to_source, source_points, d, tol=TOL):
    q = check_points(result)
    err = np.abs(dist_to_source(q) - d)
    assert err.max() <= tol, err.max()
    assert polyline_distance(source_points, result).min() >= d - tol


def parabola_chains():
    return chain_pieces([piece_from_expressions("t", "t**2", (-2, 2))], 1e-9)


def test_parabola_concave_offset_at_distance_one_has_one_corner_on_the_axis():
    result = offset_chains(parabola_chains(), 1.0, "left", "sharp", TOL)
    assert len(result.chains) == 1
    corners = result.corners()
    assert len(corners) == 1
    # on the axis, at the point (0, 5/4) where the two branches of the swallowtail cross
    assert abs(corners[0][0]) < 1e-9 and abs(corners[0][1] - 1.25) < 1e-9
    src = np.column_stack([np.linspace(-2, 2, 1501), np.linspace(-2, 2, 1501) ** 2])
    assert_true_offset(result, parabola_distance, src, 1.0)


def test_parabola_convex_side_and_both_sides_tube():
    right = offset_chains(parabola_chains(), 1.0, "right", "sharp", TOL)
    assert len(right.chains) == 1 and not right.corners()
    tube = offset_chains(parabola_chains(), 1.0, "both", "round", TOL)
    assert len(tube.chains) == 1 and tube.chains[0].closed  # closed with the two end caps
    src = np.column_stack([np.linspace(-2, 2, 1501), np.linspace(-2, 2, 1501) ** 2])
    for res in (right, tube):
        assert_true_offset(res, parabola_distance, src, 1.0)


def test_parabola_critical_distance_on_the_concave_side_is_one_half():
    left, right = critical_distances(parabola_chains(), "both", TOL)
    assert left["side"] == "left" and abs(left["cusp"] - 0.5) < 1e-9
    assert np.allclose(left["cusp_at"], [0.0, 0.0], atol=1e-6)
    # the end (2, 4) has the inner normal (-4, 1) / sqrt(17): the largest empty disc tangent there
    # is centred on the axis (it touches the other end), of radius sqrt(17) / 2
    assert abs(left["collision"] - math.sqrt(17) / 2) < 1e-9 and left["first"] == left["cusp"]
    assert np.allclose(sorted(map(tuple, left["collision_between"])), [(-2.0, 4.0), (2.0, 4.0)], atol=1e-6)
    assert right["cusp"] is None and right["first"] is None
    # below 1/2 the concave offset is not trimmed at all: no corner
    assert not offset_chains(parabola_chains(), 0.45, "left", "sharp", TOL).corners()


def test_circle_both_sides_and_vanishing_inner_offset():
    chains = chain_pieces([piece_from_expressions(5 * sp.cos(T), 5 * sp.sin(T), (0, 2 * math.pi))], 1e-9)
    res = offset_chains(chains, 1.0, "both", "round", TOL)
    radii = sorted(np.hypot(*ch.points().T).mean() for ch in res.chains)
    assert np.allclose(radii, [4.0, 6.0], atol=TOL)
    assert all(ch.closed and not ch.corners for ch in res.chains)
    gone = offset_chains(chains, 6.0, "left", "round", TOL)
    assert gone.chains == [] and "vanishes" in gone.messages[0] and "inside" in gone.messages[0]
    both = offset_chains(chains, 6.0, "both", "round", TOL)
    assert len(both.chains) == 1 and len(both.messages) == 1
    assert np.allclose(np.hypot(*both.chains[0].points().T), 11.0, atol=TOL)


def test_ellipse_critical_distances_are_closed_forms():
    chains = chain_pieces([piece_from_expressions(5 * sp.cos(T), 3 * sp.sin(T), (0, 2 * math.pi))], 1e-9)
    inside, outside = critical_distances(chains, "both", TOL)
    assert abs(inside["cusp"] - 9.0 / 5.0) < 1e-9      # min radius of curvature b^2 / a
    assert abs(inside["collision"] - 3.0) < 1e-9       # half the minor axis: the bottleneck
    assert outside["cusp"] is None and outside["collision"] is None


def test_two_components_merge_and_several_components():
    c1 = piece_from_expressions(5 * sp.cos(T), 5 * sp.sin(T), (0, 2 * math.pi))
    c2 = piece_from_expressions(12 + 2 * sp.cos(T), 2 * sp.sin(T), (0, 2 * math.pi))
    chains = chain_pieces([c1, c2], 1e-9)
    crit = critical_distances(chains, "right", TOL)[0]
    assert abs(crit["collision"] - 2.5) < 1e-9
    res = offset_chains(chains, 3.0, "right", "round", TOL)
    assert len(res.chains) == 1 and res.chains[0].closed and len(res.corners()) == 2

    def dist(q):
        return np.minimum(np.abs(np.hypot(*q.T) - 5), np.abs(np.hypot(q[:, 0] - 12, q[:, 1]) - 2))
    th = np.linspace(0, 2 * math.pi, 1500)
    src = np.vstack([np.column_stack([5 * np.cos(th), 5 * np.sin(th)]),
                     np.column_stack([12 + 2 * np.cos(th), 2 * np.sin(th)])])
    assert_true_offset(res, dist, src, 3.0)
    small = offset_chains(chains, 1.0, "right", "round", TOL)
    assert len(small.chains) == 2 and not small.corners()


def test_random_closed_bspline_trimmed_offset_is_at_distance_d():
    rng = np.random.default_rng(7)
    n = 9
    ang = np.sort(rng.uniform(0, 2 * math.pi, n))
    rad = rng.uniform(2.0, 5.0, n)
    poles = np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
    poles = np.vstack([poles, poles[:3]])  # periodic cubic: wrap three poles
    knots = np.arange(len(poles) + 4, dtype=float)
    curve = BSplineCurve(3, knots, poles)
    chains = chain_pieces([piece_from_bspline(curve)], 1e-7)
    assert chains[0].closed
    crit_in = critical_distances(chains, "left", TOL)[0]
    d = 1.2 * crit_in["first"]  # beyond the first critical distance: trimming happens
    res = offset_chains(chains, d, "both", "round", TOL)
    assert res.corners()

    def dist(q):
        return curve_distance(curve.evaluate, curve.domain, q)
    src = curve.evaluate(np.linspace(*curve.domain, 1500))
    assert_true_offset(res, dist, src, d)


def test_square_corners_sharp_and_round_joins():
    sq = [piece_from_expressions(*e, (0, 1)) for e in [("t", "0"), ("1", "t"), ("1-t", "1"), ("0", "1-t")]]
    chains = chain_pieces(sq, 1e-9)
    inner = offset_chains(chains, 0.1, "left", "round", TOL)
    assert sorted(map(tuple, np.round(inner.corners(), 9))) == [(0.1, 0.1), (0.1, 0.9), (0.9, 0.1), (0.9, 0.9)]
    sharp = offset_chains(chains, 0.1, "right", "sharp", TOL)
    assert sorted(map(tuple, np.round(sharp.corners(), 9))) == [(-0.1, -0.1), (-0.1, 1.1), (1.1, -0.1), (1.1, 1.1)]
    round_ = offset_chains(chains, 0.1, "right", "round", TOL)
    assert not round_.corners() and [k for _, k in round_.chains[0].parts].count("arc") == 4
    crit = critical_distances(chains, "left", TOL)[0]
    # straight pieces: the double normals form a family, found to the grid's accuracy
    assert len(crit["concave_corners"]) == 4 and abs(crit["collision"] - 0.5) < 5e-3


def test_polyline_bspline_is_split_at_its_corners():
    curve = BSplineCurve(1, [0, 0, 1, 2, 3, 3], [[0, 0], [1, 0], [1, 1], [2, 1]])
    parts = split_at_corners(curve)
    assert len(parts) == 3 and np.allclose(parts[1].poles, [[1, 0], [1, 1]])


def test_implicit_parabola_offset_matches_the_parametric_one():
    f = ImplicitCurve("y - x**2")
    xs = np.linspace(-2, 2, 60)
    rough = np.column_stack([xs, xs ** 2 + 1e-3])  # a rough trace; pieces project onto f = 0
    chains = chain_pieces([piece_from_implicit(f, rough)], 1e-9)
    res = offset_chains(chains, 1.0, "both", "sharp", TOL)
    src = np.column_stack([np.linspace(-2, 2, 1501), np.linspace(-2, 2, 1501) ** 2])
    assert_true_offset(res, parabola_distance, src, 1.0)
    corners = res.corners()
    assert len(corners) == 1 and np.allclose(corners[0], [0.0, 1.25], atol=1e-8)
    assert abs(critical_distances(chains, "both", TOL)[0]["cusp"] - 0.5) < 1e-7 or \
        abs(critical_distances(chains, "both", TOL)[1]["cusp"] - 0.5) < 1e-7


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "x"])
def test_bad_distances_are_input_errors(bad):
    with pytest.raises(InputError):
        offset_chains(parabola_chains(), bad, "left", "sharp", TOL)


def test_bad_side_join_and_empty_source():
    with pytest.raises(InputError):
        offset_chains(parabola_chains(), 1.0, "up", "sharp", TOL)
    with pytest.raises(InputError):
        offset_chains(parabola_chains(), 1.0, "left", "bevel", TOL)
    with pytest.raises(InputError):
        offset_chains([], 1.0, "left", "sharp", TOL)


def test_implicit_ellipse_through_its_topology_graph():
    from freecad_cagd.core.offsets.pieces import chains_from_implicit
    chains = chains_from_implicit("x**2/4 + y**2 - 1", (-3, 3, -3, 3), TOL)
    assert len(chains) == 1 and chains[0].closed
    inside = critical_distances(chains, "left", TOL)[0]
    assert abs(inside["cusp"] - 0.5) < 1e-6 and abs(inside["collision"] - 1.0) < 1e-6
    res = offset_chains(chains, 0.8, "left", "round", TOL)
    assert len(res.chains) == 1 and res.chains[0].closed and len(res.corners()) == 2
    # the two corners are on the major axis, where the swallowtails were cut off
    assert all(abs(c[1]) < 1e-6 for c in res.corners())
