"""Shared cases for the section tests: random B-spline faces and independent truths.

``random_face(rng)``: a Part B-spline face of random degrees 1-4 (independently in u
and v), 1-3 patches per direction, random interior knots, a wavy height field of
poles, rational (random weights) or not. ``sampled_component_count``: the number of
components of the section curve on the face's parameter rectangle counted from a
dense sign grid of ``n.S(u, v) - d`` (regions of each sign: a curve family that
cuts a disc into R regions has R - 1 components when the curves are disjoint).
"""
import numpy as np

import FreeCAD
import Part


def bspline_face(poles, weights, degree_u, degree_v, knots_u, knots_v):
    """A Part face of the B-spline given by pole grid, weights (or None), degrees and
    distinct-knot lists (end multiplicity degree+1, interior 1)."""
    mu = [degree_u + 1] + [1] * (len(knots_u) - 2) + [degree_u + 1]
    mv = [degree_v + 1] + [1] * (len(knots_v) - 2) + [degree_v + 1]
    vp = [[FreeCAD.Vector(*p) for p in row] for row in poles]
    s = Part.BSplineSurface()
    if weights is None:
        s.buildFromPolesMultsKnots(vp, mu, mv, knots_u, knots_v, False, False, degree_u, degree_v)
    else:
        s.buildFromPolesMultsKnots(vp, mu, mv, knots_u, knots_v, False, False, degree_u, degree_v,
                                   [[float(w) for w in row] for row in weights])
    return Part.Face(s)


def random_face(rng):
    """(face, description) of a random B-spline face (see module docstring)."""
    p, q = int(rng.integers(1, 5)), int(rng.integers(1, 5))
    ku, kv = int(rng.integers(0, 3)), int(rng.integers(0, 3))
    nu, nv = p + 1 + ku, q + 1 + kv
    knots_u = [0.0] + sorted(rng.uniform(0.15, 0.85, ku).tolist()) + [1.0]
    knots_v = [0.0] + sorted(rng.uniform(0.15, 0.85, kv).tolist()) + [1.0]
    if ku == 2 and knots_u[2] - knots_u[1] < 0.05:
        knots_u[2] = knots_u[1] + 0.05
    if kv == 2 and knots_v[2] - knots_v[1] < 0.05:
        knots_v[2] = knots_v[1] + 0.05
    poles = np.zeros((nu, nv, 3))
    for i in range(nu):
        for j in range(nv):
            poles[i, j] = (10.0 * i / (nu - 1) + rng.uniform(-0.8, 0.8),
                           10.0 * j / (nv - 1) + rng.uniform(-0.8, 0.8),
                           rng.uniform(-3.0, 3.0))
    rational = bool(rng.integers(0, 2))
    weights = rng.uniform(0.5, 2.0, (nu, nv)) if rational else None
    face = bspline_face(poles.tolist(), None if weights is None else weights.tolist(), p, q, knots_u, knots_v)
    return face, {"degree": (p, q), "patches": (ku + 1, kv + 1), "rational": rational}


def sampled_component_count(face, normal, d, n_grid=700):
    """Components of {n.S = d} on the face's parameter rectangle, from a dense sign grid."""
    import scipy.ndimage as ndimage
    from freecad_cagd.app.convert import face_data
    surf = face_data(face).surface
    (u0, u1), (v0, v1) = surf.domain
    u = np.linspace(u0, u1, n_grid)
    rows = []
    for uu in u:
        pts = surf.evaluate(np.full(n_grid, uu), np.linspace(v0, v1, n_grid))
        rows.append(pts @ np.asarray(normal) - d)
    g = np.array(rows)
    pos = ndimage.label(g > 0)[1]
    neg = ndimage.label(g <= 0, structure=np.ones((3, 3)))[1]
    return pos + neg - 1
