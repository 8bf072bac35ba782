"""Certified span bounds (``core.curves.certify``) against the true distance to the curve.

Truth, independent of the bound: on ``z = s^2 + t^2`` cut at ``z = d`` the curve is the circle
of radius ``sqrt d`` (the distance of a point is ``| |X| - sqrt d |``); on a rational patch cut by
a tilted plane, ``F(s, t) = 0`` is a quadratic in ``t`` solved in closed form for every ``s``, and
the distance of a span's point is minimised over ``s`` (nearest of 4001 samples, then golden
section). A bound
must never be below the true error of its span (checked at 400 points per span), it must
certify most spans of a chain built within the tolerance, and it must refuse a span moved
off the curve or whose image leaves the patch.
"""
import numpy as np

from freecad_cagd.core.curves import bezier_spans
from freecad_cagd.core.curves.build import build_chains
from freecad_cagd.core.curves.certify import certify_chains, span_bounds
from freecad_cagd.core.curves.chain import SpanChain
from freecad_cagd.core.curves.section_carrier import SectionCarrier, plane_frame

W_PER_SPAN = 400


def span_points(chain):
    w = np.linspace(0.0, 1.0, W_PER_SPAN)
    return np.einsum("kj,mjd->mkd", bezier_spans.bernstein_rows(chain.degree, w), chain.cp)


def stack(X, Y, Z, W, normal):
    """Power forms [X, Y, Z, W, N] (5, 4, 4) from {(i, j): c} dicts."""
    out = np.zeros((5, 4, 4))
    for k, poly in enumerate((X, Y, Z, W)):
        for (i, j), c in poly.items():
            out[k, i, j] = c
    out[4] = sum(n * out[k] for k, n in enumerate(normal))
    return out


def circle_chain(tol, d=0.64):
    normal = (0.0, 0.0, 1.0)
    st = stack({(1, 0): 1.0}, {(0, 1): 1.0}, {(2, 0): 1.0, (0, 2): 1.0}, {(0, 0): 1.0}, normal)
    a = np.linspace(0.05, np.pi / 2 - 0.05, 6)
    nodes = np.sqrt(d) * np.column_stack([np.cos(a), np.sin(a)])
    return build_chains(SectionCarrier(st[None], [0], [d], normal), [nodes], tol)[0]


def test_circle_spans_are_bounded_above_their_true_error_and_mostly_certified():
    tol, d = 1e-7, 0.64
    chain = circle_chain(tol, d)
    bounds = span_bounds([chain], tol)[0]
    true = np.abs(np.linalg.norm(span_points(chain), axis=2) - np.sqrt(d)).max(axis=1)
    assert np.all(bounds >= true) and np.isfinite(bounds).all()
    assert (bounds <= tol).mean() >= 0.8, bounds / tol
    certify_chains([chain])
    assert chain.check["spans"] == chain.spans
    assert chain.check["certified_spans"] == int((bounds <= chain.check["tol"]).sum())
    assert chain.check["certified"] == (chain.check["certified_spans"] == chain.spans)


RATIONAL = dict(X={(1, 0): 1.0}, Y={(0, 1): 1.0}, Z={(2, 0): 1.0, (0, 2): 1.0, (1, 1): 1.0},
                W={(0, 0): 1.0, (1, 0): 0.5, (0, 1): 0.25})


def rational_truth(normal, d, s):
    """Parameters ``(s, t(s))`` on ``n . H - d W = 0`` (a quadratic in t: n_z t^2 + b t + c = 0)."""
    nx, ny, nz = normal
    a = nz
    b = ny + nz * s - 0.25 * d
    c = nx * s + nz * s * s - d * (1.0 + 0.5 * s)
    t = (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)
    return np.column_stack([s, t])


def plane_coordinates(q, normal, d):
    s, t = q[:, 0], q[:, 1]
    W = 1.0 + 0.5 * s + 0.25 * t
    P = np.column_stack([s, t, s * s + t * t + s * t]) / W[:, None]
    n, e1, e2 = plane_frame(normal)
    return np.column_stack([P @ e1, P @ e2])  # the plane's origin d n projects to 0 on e1, e2


def true_distance(X, normal, d, s_range=(0.0, 0.52)):
    """Distance of plane points ``X`` to the true curve: the nearest of 4001 samples ``s``, then
    golden-section search of ``|p(s, t(s)) - X|`` on the two sample steps about it."""
    def at(s):
        return plane_coordinates(rational_truth(normal, d, s), normal, d)
    grid = np.linspace(*s_range, 4001)
    P = at(grid)
    i = np.array([np.argmin(np.linalg.norm(P - x, axis=1)) for x in X])
    lo, hi = grid[np.maximum(i - 1, 0)], grid[np.minimum(i + 1, len(grid) - 1)]
    g = (np.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        left = np.linalg.norm(at(a) - X, axis=1) <= np.linalg.norm(at(b) - X, axis=1)
        hi, lo = np.where(left, b, hi), np.where(left, lo, a)
    return np.linalg.norm(at(0.5 * (lo + hi)) - X, axis=1)


def test_rational_patch_cut_by_a_tilted_plane():
    normal = tuple(np.array([0.2, 0.1, 1.0]) / np.linalg.norm([0.2, 0.1, 1.0]))
    d, tol = 0.5, 1e-7
    st = stack(RATIONAL["X"], RATIONAL["Y"], RATIONAL["Z"], RATIONAL["W"], normal)
    carrier = SectionCarrier(st[None], [0], [d], normal)
    nodes = rational_truth(normal, d, np.linspace(0.02, 0.5, 7))
    assert (nodes >= 0).all() and (nodes <= 1).all()
    chain = build_chains(carrier, [nodes], tol)[0]
    true = true_distance(span_points(chain).reshape(-1, 2), normal, d).reshape(chain.spans, -1).max(axis=1)
    assert true.max() <= tol  # the chain itself is within its tolerance
    bounds = span_bounds([chain], tol)[0]
    assert np.all(bounds >= true) and (bounds <= tol).mean() >= 0.8, (bounds / tol, true / tol)


def test_a_span_moved_off_the_curve_or_leaving_its_patch_is_refused():
    tol = 1e-7
    chain = circle_chain(tol)
    cp = chain.cp.copy()
    k = chain.spans // 2
    mid = 0.5 * (cp[k, 1] + cp[k, 2])
    push = 20 * tol * mid / np.linalg.norm(mid)  # outwards, off the circle
    cp[k, 1:3] += push
    moved = SpanChain(cp, chain.breaks, carriers=chain.carriers, span_carrier=chain.span_carrier,
                      curve_ids=chain.curve_ids, qcp=chain.qcp, check=chain.check)
    bounds = span_bounds([moved], tol)[0]
    true_k = np.abs(np.linalg.norm(span_points(moved)[k], axis=1) - 0.8).max()
    assert true_k > 10 * tol and bounds[k] >= true_k
    qcp = chain.qcp.copy()
    qcp[0] -= (0.9, 0.0)  # the image of the first span now lies beyond s = 0
    outside = SpanChain(chain.cp, chain.breaks, carriers=chain.carriers, span_carrier=chain.span_carrier,
                        curve_ids=chain.curve_ids, qcp=qcp, check=chain.check)
    assert np.isinf(span_bounds([outside], tol)[0][0])
