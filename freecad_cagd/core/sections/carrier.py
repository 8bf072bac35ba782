"""Carriers: the curves of a surface's *untrimmed* section, before the face's loops cut them.

A carrier is a parametrised curve ``t -> (u(t), v(t))`` in the surface's parameters,
lifted to 3-D, on ``[t0, t1]`` (``closed``: periodic in ``t``). Trimming
(:mod:`freecad_cagd.core.sections.trim`) only needs four things of it:

* ``locate(x, within=None)``: the parameter of the carrier point nearest to a 3-D point
  ``x`` and the distance (the points where the face's edges cross the plane are located on
  it); with ``within``, a point surely farther than that may get ``(None, inf)`` unsearched;
* ``uv_at(t)``, ``point_at(t)``: surface parameters (to classify one interior point of
  a piece) and the 3-D point;
* ``points(ta, tb, tol)``: the piece ``[ta, tb]`` as 3-D points within ``tol``
  (chord error, adaptive bisection on the sagitta; a straight carrier gives its ends);
* ``start_key`` / ``end_key``: the node an end of an open carrier belongs to when
  that end is inside the surface (a cone's apex, a torus section's turning point),
  ``None`` otherwise.

``FunctionCarrier`` takes closed-form ``xyz(t)`` and ``uv(t)`` (the elementary
surfaces of :mod:`freecad_cagd.core.sections.analytic`); ``PolylineCarrier`` wraps a
traced polyline of a B-spline section (points on the surface and the plane), with
``t`` the vertex index (fractional between vertices).
"""
import numpy as np

from freecad_cagd.core.geom2d import nearest_on_polyline, segment_distances

_SAMPLES = 17          # first uniform samples of a curved carrier piece
_MAX_POINTS = 200000   # bound on one piece's points


def adaptive_parameters(xyz, ta, tb, tol, start=_SAMPLES):
    """Parameters in ``[ta, tb]`` whose polyline through ``xyz(t)`` is within ``tol`` of the
    curve: segments whose mid-parameter point is farther than ``tol`` from the chord are
    halved (sampled check; a chord error, not a certified bound). The first pass
    resamples uniformly at the density the sagitta law (error ~ step^2) asks for."""
    ts = np.linspace(ta, tb, start)
    pts = xyz(ts)
    first = True
    while len(ts) < _MAX_POINTS:
        mt = 0.5 * (ts[:-1] + ts[1:])
        mp = xyz(mt)
        err = segment_distances(mp, pts[:-1], pts[1:])
        split = err > tol
        if not split.any():
            break
        if first:
            first = False
            count = int(min(_MAX_POINTS, np.ceil((len(ts) - 1) * 1.1 * np.sqrt(err.max() / tol)) + 1))
            if count > 2 * len(ts):
                ts = np.linspace(ta, tb, count)
                pts = xyz(ts)
                continue
        order = np.argsort(np.r_[ts, mt[split]], kind="stable")
        ts = np.r_[ts, mt[split]][order]
        pts = np.vstack([pts, mp[split]])[order]
    return ts, pts


class FunctionCarrier:
    """A carrier given in closed form: ``xyz(t)`` (k,) -> (k, 3), ``uv(t)`` -> (k, 2).

    ``straight``: the carrier is a line segment (pieces are their two ends);
    ``locator(x) -> t``: closed-form inverse (optional; else nearest sampled point).
    Either start is refined by Gauss-Newton on ``|xyz(t) - x|^2`` (a closed-form inverse reads
    the point's own parameter, which a point off the carrier - a crossing within the edge's
    tolerance - maps far along a carrier that is steep in it: a cylinder cut almost along
    its axis, whose ellipse runs 1e7 along the axis per radian)."""

    def __init__(self, xyz, uv, t0, t1, closed=False, straight=False, locator=None,
                 start_key=None, end_key=None):
        self.xyz, self.uv = xyz, uv
        self.t0, self.t1, self.closed, self.straight = float(t0), float(t1), closed, straight
        self.locator = locator
        self.start_key, self.end_key = start_key, end_key
        self._samples = None

    @property
    def period(self):
        return self.t1 - self.t0

    def _wrap(self, t):
        return self.t0 + (t - self.t0) % self.period if self.closed else min(max(t, self.t0), self.t1)

    def locate(self, x, within=None):
        x = np.asarray(x, float)
        if self.locator is not None:
            t = self._wrap(float(self.locator(x)))
        else:
            if self._samples is None:
                ts = np.linspace(self.t0, self.t1, 65)
                self._samples = (ts, self.xyz(ts))
            ts, pts = self._samples
            k, _ = nearest_on_polyline(pts, x)
            i = min(int(k), len(ts) - 2)
            t = ts[i] + (k - i) * (ts[i + 1] - ts[i])
        p = self.xyz(np.array([t]))[0]
        dist = float(np.linalg.norm(p - x))
        h = 1e-7 * max(self.period, 1e-300)
        for _ in range(8):  # Gauss-Newton on |xyz(t) - x|^2, while it comes nearer
            p2 = self.xyz(np.array([t - h, t + h]))
            d1 = (p2[1] - p2[0]) / (2 * h)
            dg = d1 @ d1
            if not dg > 0.0:
                break
            step = self._wrap(t - (p - x) @ d1 / dg)
            q = self.xyz(np.array([step]))[0]
            near = float(np.linalg.norm(q - x))
            if not near < dist:
                break
            t, p, dist = step, q, near
        return t, dist

    def uv_at(self, t):
        return self.uv(np.array([t], float))[0]

    def point_at(self, t):
        return self.xyz(np.array([t], float))[0]

    def points(self, ta, tb, tol):
        if self.straight:
            return self.xyz(np.array([ta, tb], float))
        return adaptive_parameters(self.xyz, ta, tb, tol)[1]


class PolylineCarrier:
    """A traced section polyline ``xyz`` (k, 3) with surface parameters ``uv`` (k, 2);
    ``closed`` when its last point repeats the first. ``t`` is the vertex index."""

    def __init__(self, xyz, uv, closed=False, start_key=None, end_key=None):
        self.pts = np.asarray(xyz, float)
        self.uvs = np.asarray(uv, float)
        self.closed = closed
        self.t0, self.t1 = 0.0, float(len(self.pts) - 1)
        self.start_key, self.end_key = start_key, end_key
        self._box = None

    @property
    def period(self):
        return self.t1

    def locate(self, x, within=None):
        x = np.asarray(x, float)
        if within is not None:  # the distance to the bounding box is a lower bound of the distance
            if self._box is None:
                self._box = (self.pts.min(axis=0), self.pts.max(axis=0))
            if np.linalg.norm(np.maximum(0.0, np.maximum(self._box[0] - x, x - self._box[1]))) > within:
                return None, np.inf
        return nearest_on_polyline(self.pts, x)

    def _interp(self, arr, t):
        t = self.t0 + (t - self.t0) % self.period if self.closed else min(max(t, self.t0), self.t1)
        i = min(int(np.floor(t)), len(arr) - 2)
        w = t - i
        return (1 - w) * arr[i] + w * arr[i + 1]

    def uv_at(self, t):
        return self._interp(self.uvs, t)

    def point_at(self, t):
        return self._interp(self.pts, t)

    def points(self, ta, tb, tol):
        """Vertices strictly between ``ta`` and ``tb`` (wrapping on a closed carrier), with the
        interpolated end points."""
        n = len(self.pts) - 1
        idx = np.arange(int(np.floor(ta)) + 1, int(np.ceil(tb)))
        if self.closed:
            idx = idx % n
        inner = self.pts[idx] if idx.size else np.zeros((0, 3))
        return np.vstack([self._interp(self.pts, ta), inner, self._interp(self.pts, tb)])
