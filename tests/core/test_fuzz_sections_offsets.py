"""Fuzz: random surfaces and planes into ``core.section_surface``, random offsets of random
polylines and B-splines (issue 9), fixed seeds.

Contract per case: a verified result or an ``InputError`` with a one-line message; never
another exception, never a hang (``budget.limited`` around each case).

Truth: a section point must be on the plane and on the surface (its distance to the
surface found by Gauss-Newton from the nearest point of a dense grid of the surface, with
the kernel's evaluation only); an offset point must be at distance d from the source
(exact distance to the segments of a polyline; for a B-spline, dense samples refined by
golden section), within the tolerance the result reports; with sharp joins the miter
corners lie farther, so there only "nothing nearer than d" is asserted.
"""
import math
import random

import numpy as np
import pytest

from freecad_cagd.core import BSplineCurve, BSplineSurface, budget, section_surface
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.offsets.pieces import chain_pieces, piece_from_bspline, piece_from_segment
from freecad_cagd.core.offsets.trim import offset_chains

SEED = 909
CASE_SECONDS = 30


def random_surface(rng):
    p, q = rng.randint(1, 3), rng.randint(1, 3)
    nu, nv = p + 1 + rng.randint(0, 1), q + 1 + rng.randint(0, 1)
    ku = [0.0] * (p + 1) + [0.5] * (nu - p - 1) + [1.0] * (p + 1)
    kv = [0.0] * (q + 1) + [0.5] * (nv - q - 1) + [1.0] * (q + 1)
    poles = [[(i + rng.uniform(-0.3, 0.3), j + rng.uniform(-0.3, 0.3), rng.uniform(-1, 1))
              for j in range(nv)] for i in range(nu)]
    weights = None
    if rng.random() < 0.3:
        weights = [[rng.uniform(0.5, 2.0) for _ in range(nv)] for _ in range(nu)]
    return BSplineSurface(p, q, ku, kv, poles, weights)


def surface_distance(surface, points, grid=81):
    """Distance from each point to the surface: nearest grid point, then Gauss-Newton on
    (u, v) with finite-difference derivatives, clamped to the domain."""
    (u0, u1), (v0, v1) = surface.domain
    u, v = np.meshgrid(np.linspace(u0, u1, grid), np.linspace(v0, v1, grid), indexing="ij")
    S = surface.evaluate(u.ravel(), v.ravel()).reshape(-1, 3)
    out = []
    for p in points:
        k = int(np.argmin(((S - p) ** 2).sum(1)))
        uv = np.array([u.ravel()[k], v.ravel()[k]])
        for _ in range(30):
            f = surface.evaluate(uv[:1], uv[1:]).reshape(3) - p
            h = 1e-7
            J = np.column_stack([(surface.evaluate(uv[:1] + h, uv[1:]).reshape(3) - f - p) / h,
                                 (surface.evaluate(uv[:1], uv[1:] + h).reshape(3) - f - p) / h])
            step = np.linalg.lstsq(J, -f, rcond=None)[0]
            uv = np.clip(uv + step, [u0, v0], [u1 - h, v1 - h])
        out.append(float(np.linalg.norm(surface.evaluate(uv[:1], uv[1:]).reshape(3) - p)))
    return np.array(out)


@pytest.mark.parametrize("case", range(8))
def test_random_surfaces_and_planes(case):
    rng = random.Random(SEED + case)
    surface = random_surface(rng)
    normal = np.array([rng.uniform(-1, 1) for _ in range(3)])
    if rng.random() < 0.3:
        normal = np.array([0.0, 0.0, 1.0])
    P = np.asarray(surface.evaluate(np.array([0.3, 0.7]), np.array([0.6, 0.2]))).reshape(-1, 3)
    unit = normal / np.linalg.norm(normal)
    levels = [float(P[0] @ unit), float(P[1] @ unit), rng.uniform(-5, 5)]
    tol = 1e-6
    try:
        with budget.limited(timeout=CASE_SECONDS):
            sections = section_surface(surface, normal, levels, tol=tol)
    except InputError as exc:
        assert "\n" not in str(exc).strip() and "time limit" not in str(exc)
        return
    for level, sec in zip(levels, sections):
        pts = [c.points for c in sec.components if len(c.points)]
        if not pts:
            continue
        pts = np.vstack(pts)
        assert np.abs(pts @ unit - level).max() <= 10 * tol
        sample = pts[np.linspace(0, len(pts) - 1, min(len(pts), 12)).astype(int)]
        assert surface_distance(surface, sample).max() <= 10 * tol, (case, level)
    assert sections[0].components and sections[1].components  # planes through surface points


def polyline_distance(q, V):
    A, B = V[:-1], V[1:]
    AB = B - A
    L2 = np.maximum(np.einsum("ij,ij->i", AB, AB), 1e-300)
    u = np.clip(np.einsum("qij,ij->qi", q[:, None] - A, AB) / L2, 0, 1)
    D = q[:, None] - A - u[..., None] * AB
    return np.hypot(D[..., 0], D[..., 1]).min(1)


def bspline_distance(curve, q, coarse=6000):
    t0, t1 = curve.domain
    t = np.linspace(t0, t1, coarse)
    P = np.asarray(curve.evaluate(t))[:, :2]
    best = np.array([int(np.argmin(((P - p) ** 2).sum(1))) for p in q])
    h = (t1 - t0) / (coarse - 1)
    a, b = np.clip(t[best] - h, t0, t1), np.clip(t[best] + h, t0, t1)
    g = (math.sqrt(5) - 1) / 2

    def f(s):
        return np.hypot(*(np.asarray(curve.evaluate(s))[:, :2] - q).T)
    for _ in range(60):
        c, e = b - g * (b - a), a + g * (b - a)
        left = f(c) < f(e)
        b, a = np.where(left, e, b), np.where(left, a, c)
    return f(0.5 * (a + b))


def random_offset_case(rng):
    d = 10 ** rng.uniform(-2, 1)
    side = rng.choice(["left", "right", "both"])
    join = rng.choice(["sharp", "round"])
    if rng.random() < 0.5:
        n = rng.randint(2, 6)
        V = np.cumsum(np.array([[rng.uniform(-1, 1), rng.uniform(-1, 1)] for _ in range(n)]), axis=0)
        if rng.random() < 0.4:
            V = np.vstack([V, V[:1]])
        pieces = [piece_from_segment(a, b) for a, b in zip(V[:-1], V[1:]) if np.linalg.norm(b - a) > 1e-3]
        return pieces, d, side, join, (lambda q: polyline_distance(q, V))
    degree = rng.randint(2, 3)
    count = degree + 1 + rng.randint(0, 3)
    poles = [(float(k) + rng.uniform(-0.5, 0.5), rng.uniform(-1.5, 1.5), 0.0) for k in range(count)]
    knots = [0.0] * (degree + 1) + list(np.linspace(0, 1, count - degree + 1)[1:-1]) + [1.0] * (degree + 1)
    curve = BSplineCurve(degree, knots, poles)
    return [piece_from_bspline(curve)], d, side, join, (lambda q: bspline_distance(curve, q))


@pytest.mark.parametrize("case", range(12))
def test_random_offsets_are_at_distance_d(case):
    rng = random.Random(SEED * 7 + case)
    pieces, d, side, join, distance_to_source = random_offset_case(rng)
    tol = 1e-6
    try:
        with budget.limited(timeout=CASE_SECONDS):
            result = offset_chains(chain_pieces(pieces, 1e-9), d, side, join, tol)
    except InputError as exc:
        assert "\n" not in str(exc).strip() and "time limit" not in str(exc)
        return
    for chain in result.chains:
        P = chain.points()
        sample = P[np.linspace(0, len(P) - 1, min(len(P), 60)).astype(int)]
        dist = distance_to_source(sample)
        bound = 4 * result.tolerance + 1e-9 * d
        assert dist.min() >= d - bound, (case, d, side, join, dist.min())  # trimmed: nothing nearer
        if join == "round":  # sharp joins put miter corners farther than d, by design
            assert np.abs(dist - d).max() <= bound, (case, d, side, join, np.abs(dist - d).max())
    for _, _, point in result.points:
        assert abs(distance_to_source(np.array([point]))[0] - d) <= 4 * result.tolerance
