"""Exact lines and circular arcs recognised from a chain's true points.

A branch is a *line* when every true point it was checked against (nodes, check
points, absorbed points: ``chain.truth``) lies within ``tol`` of the segment between
its end points, and a *circle/arc* when a least-squares circle through them (Kasa:
minimise ``sum (|p - c|^2 - r^2)^2``, linear in ``c`` and ``r^2 - |c|^2``) has every
true point within ``tol`` of it and the chain runs monotonically round the centre.
"Within" is checked at those points only (the same points that check the chain); the
chain's span ends, true points too, are tried first, so a chain that is neither costs no
projection.

Results: ``Line(start, end)``, ``Arc(centre, radius, start_angle, end_angle)`` (counter-
clockwise from start to end; ``end - start`` = 2 pi for a full circle), with their
exact B-spline forms (degree 1; rational quadratic with weights ``cos(theta/2)``).
"""
import math

import numpy as np


class Line:
    kind = "line"

    def __init__(self, start, end):
        self.start, self.end = np.asarray(start, float), np.asarray(end, float)

    def to_bspline(self):
        return {"degree": 1, "knots": [0.0, float(np.linalg.norm(self.end - self.start))], "mults": [2, 2],
                "poles": [self.start.tolist(), self.end.tolist()], "weights": [1.0, 1.0]}

    def sample(self, chord_tol):
        return np.array([self.start, self.end])


class Arc:
    kind = "arc"

    def __init__(self, centre, radius, a0, a1):
        self.centre, self.radius = np.asarray(centre, float), float(radius)
        self.a0, self.a1 = float(a0), float(a1)

    @property
    def full(self):
        return abs(self.a1 - self.a0 - 2 * math.pi) < 1e-12

    def point(self, a):
        a = np.asarray(a, float)
        return self.centre + self.radius * np.stack([np.cos(a), np.sin(a)], axis=-1)

    def to_bspline(self):
        """Rational quadratic arcs of at most 90 degrees each (weights cos(theta/2))."""
        sweep = self.a1 - self.a0
        m = max(1, int(math.ceil(abs(sweep) / (math.pi / 2) - 1e-12)))
        theta = sweep / m
        w = math.cos(theta / 2)
        poles, weights = [], []
        for i in range(m):
            a = self.a0 + i * theta
            mid = self.centre + self.radius / w * np.array([math.cos(a + theta / 2), math.sin(a + theta / 2)])
            poles += [self.point(a).tolist(), mid.tolist()]
            weights += [1.0, w]
        poles.append(self.point(self.a1).tolist())
        weights.append(1.0)
        knots = [self.radius * abs(theta) * i for i in range(m + 1)]
        return {"degree": 2, "knots": knots, "mults": [3] + [2] * (m - 1) + [3], "poles": poles, "weights": weights}

    def sample(self, chord_tol):
        half = math.acos(max(-1.0, 1.0 - chord_tol / self.radius)) if chord_tol < self.radius else math.pi / 2
        k = max(2, int(math.ceil(abs(self.a1 - self.a0) / (2 * half))))
        return self.point(np.linspace(self.a0, self.a1, k + 1))


def kasa_circle(pts):
    """The Kasa least-squares circle of points (k, 2): (centre, radius), (None, None) if none."""
    A = np.column_stack([2 * pts[:, 0], 2 * pts[:, 1], np.ones(len(pts))])
    sol, *_ = np.linalg.lstsq(A, (pts ** 2).sum(axis=1), rcond=None)
    r2 = sol[2] + sol[:2] @ sol[:2]
    return (sol[:2], math.sqrt(r2)) if np.isfinite(r2) and r2 > 0 else (None, None)


def _nodes(chain):
    """The chain's span ends: points of the true curve, a first test that needs no projection."""
    return np.vstack([chain.cp[:, 0], chain.cp[-1:, -1]])


def _off_line(pts, a, ab, L):
    rel = pts - a
    return np.abs(rel[:, 0] * ab[1] - rel[:, 1] * ab[0]) / L


def as_line(nodes, truth, start, end, closed, tol):
    """The ``Line`` from ``start`` to ``end`` when the true points ``nodes`` (tried first) and
    ``truth()`` (asked for only when the nodes pass) are within ``tol`` of it, else None."""
    a, b = start, end
    ab = b - a
    L = float(np.linalg.norm(ab))
    if closed or L <= tol or _off_line(nodes, a, ab, L).max() > tol:
        return None
    rel = truth() - a
    along = rel @ ab / L
    off = np.abs(rel[:, 0] * ab[1] - rel[:, 1] * ab[0]) / L
    if off.max() > tol or along.min() < -tol or along.max() > L + tol:
        return None
    return Line(a, b)


def as_arc(nodes, truth, start, end, closed, walk, tol):
    """The ``Arc`` (a whole circle when ``closed``) from ``start`` to ``end`` when the true points
    ``nodes`` (tried first) and ``truth()`` (as for ``as_line``) are within ``tol`` of one circle
    and the points ``walk(r)`` (the curve in order, within ``0.01 r`` of it) run monotonically
    round its centre, else None."""
    if len(nodes) >= 3:
        centre, r = kasa_circle(nodes)
        if centre is None or np.abs(np.linalg.norm(nodes - centre, axis=1) - r).max() > tol:
            return None  # the true nodes are already off every circle near them
    pts = truth()
    if len(pts) < 5:
        return None
    centre, r = kasa_circle(pts)
    if centre is None or r > 1e3 * max(np.ptp(pts, axis=0).max(), tol):
        return None
    if np.abs(np.linalg.norm(pts - centre, axis=1) - r).max() > tol:
        return None
    steps_along = walk(r)
    ang = np.unwrap(np.arctan2(steps_along[:, 1] - centre[1], steps_along[:, 0] - centre[0]))
    steps = np.diff(ang)
    if not (np.all(steps > 0) or np.all(steps < 0)):
        return None
    sweep = ang[-1] - ang[0]
    if closed:
        if abs(abs(sweep) - 2 * math.pi) > 1e-6:
            return None
        return Arc(centre, r, ang[0], ang[0] + 2 * math.pi)
    if abs(sweep) >= 2 * math.pi - 1e-9:
        return None
    a0, a1 = (ang[0], ang[-1]) if sweep > 0 else (ang[-1], ang[0])
    arc = Arc(centre, r, a0, a1)
    ends = arc.point([a0, a1]) if sweep > 0 else arc.point([a1, a0])
    if max(np.linalg.norm(ends[0] - start), np.linalg.norm(ends[1] - end)) > tol:
        return None
    return arc


def recognise(chain, tol):
    """``Line``, ``Arc`` or None (keep the chain); its true points (``chain.truth``, projected on
    first use for a cut or joined chain) only where its span ends already fit."""
    nodes, ends = _nodes(chain), (chain.start, chain.end, chain.closed)
    return as_line(nodes, lambda: chain.truth, *ends, tol) or \
        as_arc(nodes, lambda: chain.truth, *ends, lambda r: chain.sample(0.01 * r), tol)


def recognise_points(pts, closed, tol, stride=64):
    """``Line``, ``Arc`` or None for true points ``pts`` of a curve in order, dense enough that
    their polyline is within ``tol`` of it (every ``stride``-th of them is tried first)."""
    nodes, ends = np.vstack([pts[::stride], pts[-1:]]), (pts[0], pts[-1], closed)
    return as_line(nodes, lambda: pts, *ends, tol) or as_arc(nodes, lambda: pts, *ends, lambda r: pts, tol)
