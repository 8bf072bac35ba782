"""Trimmed sharp-join offsets of polylines against their exact trimmed set.

Truth, in closed form and independent of the trimming code: the raw offset of a polyline
on one side is made of straight segments (the offset segments ``[V_i, V_i+1] + s d N_i``,
and at each convex corner the two miter segments to ``V + s d (N0 + N1) / (1 + N0.N1)``;
a concave-corner bridge is a chord of the circle of radius d about the corner, nearer
than d but at its ends). A point ``P + u (Q - P)`` of such a segment is nearer than d to
the source segment ``[A, B]`` exactly when it is inside the capsule of radius d about it:
inside one of the discs about ``A`` and ``B`` (a quadratic in ``u``) or inside the
rectangle ``|e x (X - A)| < d``, ``0 < e.(X - A) < |B - A|`` (``e`` the unit direction;
linear in ``u``). A sharp join also adds to the dilation the kite ``C, a, m, b`` of each
miter (corner, offset points, miter point): inside it a point is within the offset, as
inside a convex polygon (one linear inequality per edge). The trimmed offset is what is
left of the raw segments once the union of those intervals is removed.

The polylines are zig-zags with segments shorter than d, where the offsets of the
neighbouring segments do not cross each other: a piece between two cuts can then mix a
stretch nearer than d with points at distance d (the last three failed when such a piece
was kept or dropped as a whole by the median distance of 7 probes).
"""
import numpy as np
import pytest

from freecad_cagd.core import offset_chains
from freecad_cagd.core.geom2d import turn_angle
from freecad_cagd.core.offsets.pieces import chain_pieces, piece_from_segment

TOL = 1e-7


def left_normal(A, B):
    t = (B - A) / np.linalg.norm(B - A)
    return np.array([-t[1], t[0]])


def raw_segments(V, side, d):
    """The straight parts of the raw sharp-join offset (bridges left out: nearer than d)
    and the miter kites."""
    side = {"left": 1, "right": -1}[side]
    segs, kites = [], []
    for i in range(len(V) - 1):
        n = left_normal(V[i], V[i + 1])
        if i > 0:
            n0 = left_normal(V[i - 1], V[i])
            t0, t1 = (V[i] - V[i - 1]) / np.linalg.norm(V[i] - V[i - 1]), (V[i + 1] - V[i]) / np.linalg.norm(V[i + 1] - V[i])
            phi = turn_angle(t0, t1)
            assert np.cos(phi / 2) > 0.25  # a miter, not an arc, at every corner of these shapes
            if side * phi < 0:  # convex on this side
                miter = V[i] + side * d * (n0 + n) / (1 + n0 @ n)
                segs += [(V[i] + side * d * n0, miter), (miter, V[i] + side * d * n)]
                kites.append([V[i], V[i] + side * d * n0, miter, V[i] + side * d * n])
        segs.append((V[i] + side * d * n, V[i + 1] + side * d * n))
    return segs, kites


def disc_interval(P, w, c, r):
    """``u`` with ``|P + u w - c| < r``, or None."""
    a, b, cc = w @ w, 2 * w @ (P - c), (P - c) @ (P - c) - r * r
    disc = b * b - 4 * a * cc
    if disc <= 0:
        return None
    root = np.sqrt(disc)
    return (-b - root) / (2 * a), (-b + root) / (2 * a)


def strip_interval(P, w, A, B, r):
    """``u`` with ``P + u w`` strictly inside the rectangle of half-width r about [A, B]."""
    L = np.linalg.norm(B - A)
    e = (B - A) / L
    lo, hi = -np.inf, np.inf
    for value, slope, a, b in ((np.cross(e, P - A), np.cross(e, w), -r, r), (e @ (P - A), e @ w, 0.0, L)):
        if abs(slope) < 1e-300:
            if not a < value < b:
                return None
            continue
        u0, u1 = sorted(((a - value) / slope, (b - value) / slope))
        lo, hi = max(lo, u0), min(hi, u1)
    return (lo, hi) if lo < hi else None


def polygon_interval(P, w, poly):
    """``u`` with ``P + u w`` strictly inside the convex polygon ``poly``, or None."""
    poly = np.asarray(poly)
    edges = np.roll(poly, -1, axis=0) - poly
    turn = np.sign(np.cross(edges[0], edges[1]))
    lo, hi = -np.inf, np.inf
    for v, e in zip(poly, edges):
        value, slope = turn * np.cross(e, P - v), turn * np.cross(e, w)  # > 0 inside
        eps = 1e-12 * np.linalg.norm(e) * (1 + np.abs(P).max())
        if abs(slope) <= eps:
            if value <= eps:
                return None
            continue
        bound = (eps - value) / slope
        lo, hi = (max(lo, bound), hi) if slope > 0 else (lo, min(hi, bound))
    return (lo, hi) if lo < hi else None


def exact_trimmed(V, side, d):
    """The kept stretches ``(X0, X1)`` of the raw segments: away from every capsule."""
    r = d * (1 - 1e-12)  # the own segment's capsule touches its offset: not a crossing
    kept = []
    segs, kites = raw_segments(V, side, d)
    for P, Q in segs:
        w = Q - P
        near = [iv for iv in (polygon_interval(P, w, k) for k in kites) if iv is not None]
        near = [(max(a, 0.0), min(b, 1.0)) for a, b in near if b > 0 and a < 1]
        for A, B in zip(V[:-1], V[1:]):
            for iv in (disc_interval(P, w, A, r), disc_interval(P, w, B, r), strip_interval(P, w, A, B, r)):
                if iv is not None and iv[1] > 0 and iv[0] < 1:
                    near.append((max(iv[0], 0.0), min(iv[1], 1.0)))
        u = 0.0
        for a, b in sorted(near) + [(1.0, 1.0)]:
            if a > u:
                kept.append((P + u * w, P + a * w))
            u = max(u, b)
    return kept


def exact_distance(q, V):
    A, B = V[:-1], V[1:]
    AB = B - A
    u = np.clip(np.einsum("qij,ij->qi", q[:, None] - A, AB) / np.einsum("ij,ij->i", AB, AB), 0, 1)
    D = q[:, None] - A - u[..., None] * AB
    return np.hypot(D[..., 0], D[..., 1]).min(1)


def distance_to_polylines(q, lines):
    return np.min([exact_distance(q, P) for P in lines], axis=0)


ZIGZAGS = [
    # a zig-zag whose middle segment (length 0.64) is shorter than d
    ([(0.0, 0.0), (3.0, 0.0), (2.6, 0.5), (5.0, 0.5)], 0.8, "right"),
    ([(0.0, 0.0), (3.0, 0.0), (2.6, 0.5), (5.0, 0.5)], 1.5, "left"),
    # short polylines on which the median of 7 probes went wrong: it dropped a part at
    # distance d (the first) or kept a part nearer than d (the other two)
    ([(-1.0, 0.0), (-0.5, 0.0), (0.5, -0.5)], 0.5, "right"),
    ([(1.0, 0.5), (0.5, 0.5), (1.0, 1.0), (2.0, 0.0)], 1.5, "left"),
    ([(0.5, 0.5), (1.0, 1.5), (1.5, 1.0), (0.5, 1.0)], 0.5, "right"),
]


@pytest.mark.parametrize("V, d, side", ZIGZAGS)
def test_sharp_offset_of_a_zigzag_is_its_exact_trimmed_set(V, d, side):
    V = np.array(V, dtype=float)
    result = offset_chains(chain_pieces([piece_from_segment(a, b) for a, b in zip(V[:-1], V[1:])], 1e-9),
                           d, side, "sharp", TOL)
    truth = [(a, b) for a, b in exact_trimmed(V, side, d) if np.linalg.norm(b - a) > 1e-9]
    assert truth and result.chains
    lines = [ch.points() for ch in result.chains]
    # nothing nearer than d: every output point, densely along every output segment
    for P in lines:
        Q = (P[:-1, None] + np.linspace(0, 1, 33)[None, :, None] * np.diff(P, axis=0)[:, None]).reshape(-1, 2)
        assert exact_distance(Q, V).min() >= d - 4 * TOL
    # everything at distance >= d is there: the exact kept stretches lie on the output
    u = np.linspace(0, 1, 41)
    for a, b in truth:
        assert distance_to_polylines(a + u[:, None] * (b - a), lines).max() <= 1e-5
    # and nothing else: the lengths agree (the ends lie within a few tol of the exact ones)
    length = sum(ch.length() for ch in result.chains)
    exact = sum(np.linalg.norm(b - a) for a, b in truth)
    assert abs(length - exact) <= 1e-5 * (1 + exact)


def test_turning_of_a_part_skips_segments_of_no_length():
    """A cut landing on a vertex leaves a segment of length 0 in a kept piece; the turning of a
    join arc between its first and last segments with a length is still measured (it was NaN,
    with numpy's warning on every such offset)."""
    import warnings
    from freecad_cagd.core.offsets.assemble import _turning
    pts = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 1.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert _turning(pts) == pytest.approx(np.pi / 2, abs=1e-15)
        assert _turning(pts[:2]) == 0.0
