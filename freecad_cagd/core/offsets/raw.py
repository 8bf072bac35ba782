"""Raw d-offset paths of a chain of source pieces, with their joins at corners.

The raw offset of a piece is ``O(t) = P(t) + s d N(t)`` (``s = +1`` left, ``-1`` right;
``core.offsets.pieces`` samples it adaptively within ``tol``). Consecutive pieces of a
chain meet at a *corner* ``C`` when their end normals ``N0``, ``N1`` differ (turning
angle ``phi`` above ``CORNER_ANGLE``); the two offsets ``C + s d N0`` and ``C + s d N1``
are then joined:

* on the convex side (``s phi < 0``) by an arc of radius ``d`` about ``C`` turning by
  ``phi`` (``join="round"``: the true boundary of the dilation) or by the two offset
  tangent lines meeting at the miter point ``C + s d (N0 + N1) / (1 + N0.N1)``
  (``join="sharp"``; when ``cos(phi / 2) <= 1/4`` the miter would reach farther than
  ``4 d`` and the arc is used instead). The kite ``C, a, miter, b`` (``a``, ``b`` the
  two offset points) is the *wedge* the miter adds to the dilation;
* on the concave side by a straight *bridge*: the chord of that circle, nearer than
  ``d`` to ``C`` everywhere but at its ends, removed by the trimming.

With ``side="both"`` and round joins an open chain also gets half-circle end caps, so
its raw offset is the closed boundary of the tube of radius ``d``.
"""
import math

import numpy as np

from freecad_cagd.core.geom2d import turn_angle
from freecad_cagd.core.offsets.pieces import sample_offset

SIDES = {"left": (1,), "right": (-1,), "both": (1, -1)}
JOINS = ("sharp", "round")
CORNER_ANGLE = 1e-9  # turning angle (rad) above which consecutive pieces meet in a corner


class RawPath:
    """One raw offset polyline: vertices ``V`` (m, 2) and, per segment, the run it belongs to
    and the piece parameters of its ends (NaN on joins). ``runs[r]`` = (kind, piece, side)."""

    def __init__(self, closed):
        self.closed = closed
        self.runs = []
        self.wedges = []  # (corner, a, miter, b) of each miter join: its kite
        self.centres = {}  # run index -> centre of each arc run (its radius is the distance)
        self.run_start = {}  # run index -> the piece parameter of its first point (piece runs)
        self.cusps = 0  # cusps of its piece runs (``Samples.cusps``)
        self._V, self._run, self._t = [], [], []  # per run: vertices, run id, vertex parameters

    def _last(self):
        return self._V[-1][-1] if self._V else None

    def add_run(self, kind, points, piece=None, ts=None, side=0, centre=None):
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        ts = np.full(len(pts), np.nan) if ts is None else np.asarray(ts, dtype=float)
        start = float(ts[0]) if len(ts) else None
        last = self._last()
        if last is not None and np.linalg.norm(pts[0] - last) > 1e-12 * (1 + np.abs(pts[0]).max()):
            self._append("bridge", None, 0, pts[:1], [np.nan])  # a straight bridge over the gap
            last = pts[0]
        if last is not None:
            pts, ts = pts[1:], ts[1:]  # continues from the previous run's end
        self._append(kind, piece, side, pts, ts)
        if centre is not None:
            self.centres[len(self.runs) - 1] = np.asarray(centre, dtype=float)
        if piece is not None and start is not None:
            self.run_start[len(self.runs) - 1] = start

    def _append(self, kind, piece, side, pts, ts):
        self.runs.append((kind, piece, side))
        self._V.append(np.asarray(pts, dtype=float).reshape(-1, 2))
        self._t.append(np.asarray(ts, dtype=float))
        self._run.append(np.full(len(pts), len(self.runs) - 1))

    def finish(self, merge=0.0):
        """Close the path; vertices within ``merge`` (by arc length) of the previous kept one
        are dropped, so a stretch that collapses (a circle offset to its centre) is a
        single vertex and costs nothing in the intersections."""
        V = np.vstack(self._V)
        run = np.concatenate(self._run)
        t = np.concatenate(self._t)
        if merge > 0 and len(V) > 2:
            arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(V, axis=0).T))])
            bucket = np.floor(arc / merge)
            keep = np.r_[True, bucket[1:] != bucket[:-1]]
            keep[-1] = True
            V, run, t = V[keep], run[keep], t[keep]
        if self.closed:
            if np.linalg.norm(V[0] - V[-1]) > 1e-12 * (1 + np.abs(V[0]).max()):
                self.runs.append(("bridge", None, 0))
                V = np.vstack([V, V[:1]])
                run = np.concatenate([run, [len(self.runs) - 1]])
                t = np.concatenate([t, [np.nan]])
            else:
                V[-1] = V[0]
        self.V = V
        self.vertex_run, self.vertex_t = run, t  # per vertex: its run and piece parameter (NaN: a join)
        # segment i runs from vertex i to i + 1 and belongs to the run of vertex i + 1; its
        # parameters are those of its ends when both lie on the same piece run
        self.seg_run = run[1:]
        same = run[1:] == run[:-1]
        self.seg_t = np.column_stack([np.where(same, t[:-1], np.nan), t[1:]])
        return self


def arc_points(centre, start_dir, sweep, radius, tol):
    """Points of the arc ``centre + radius (cos, sin)`` from ``start_dir`` turning by ``sweep``,
    its chords within ``tol / 4`` of the arc like the sampled offsets of the pieces: a chord
    turning by ``step`` sags by ``radius (1 - cos(step / 2))``."""
    sag = min(max(0.25 * tol, 1e-15), radius)
    step = 2.0 * math.acos(max(-1.0, 1.0 - sag / radius)) if radius > 0 else math.pi
    n = max(2, int(math.ceil(abs(sweep) / max(step, 1e-6))) + 1)
    a0 = math.atan2(start_dir[1], start_dir[0])
    ang = a0 + np.linspace(0.0, sweep, n)
    return centre + radius * np.column_stack([np.cos(ang), np.sin(ang)])


def _add_join(path, corner, n0, n1, t0, t1, side, distance, join, tol):
    """Join the offsets of two pieces meeting at ``corner`` (end normal ``n0``, start ``n1``)."""
    phi = turn_angle(t0, t1)
    if abs(phi) <= CORNER_ANGLE:
        return
    a = corner + side * distance * n0
    b = corner + side * distance * n1
    if side * phi > 0:  # concave on this side: a bridge, trimmed later
        path.add_run("bridge", [a, b])
        return
    half = math.cos(0.5 * phi)
    if join == "sharp" and half > 0.25:
        miter = corner + side * distance * (n0 + n1) / (1.0 + n0 @ n1)
        path.add_run("miter", [a, miter, b], side=side)
        path.wedges.append((corner, a, miter, b))
    else:
        path.add_run("arc", arc_points(corner, side * n0, phi, distance, tol), side=side, centre=corner)


def _end_frame(samples, at_end):
    k = -1 if at_end else 0
    n = samples.N[k]
    return samples.P[k], n, np.array([n[1], -n[0]])


MERGE = 1e-3  # raw offset vertices closer than MERGE * tol (by arc length) are merged


def raw_offset_paths(chain, sides, distance, join, tol):
    """The raw offset polylines of one chain for the given sides (+1 / -1)."""
    per_side = {s: [sample_offset(p, s, distance, tol) for p in chain.pieces] for s in sides}
    paths = []
    if len(sides) == 2 and join == "round" and not chain.closed:
        # the tube boundary: left offset, cap at the end, left offset of the reversed chain, cap
        path = RawPath(closed=True)
        _append_side(path, per_side[1], chain, 1, distance, join, tol)
        P, n, t = _end_frame(per_side[1][-1], True)
        path.add_run("arc", arc_points(P, n, -math.pi, distance, tol), side=0, centre=P)
        _append_side(path, per_side[-1][::-1], chain, -1, distance, join, tol, backwards=True)
        P, n, t = _end_frame(per_side[1][0], False)
        path.add_run("arc", arc_points(P, -n, -math.pi, distance, tol), side=0, centre=P)
        return [path.finish(MERGE * tol)]
    for s in sides:
        path = RawPath(closed=chain.closed)
        _append_side(path, per_side[s], chain, s, distance, join, tol)
        paths.append(path.finish(MERGE * tol))
    return paths


def _append_side(path, samples_list, chain, side, distance, join, tol, backwards=False):
    """Offsets of the pieces in order (``backwards``: walking the chain reversed) with joins."""
    order = samples_list
    count = len(order)
    for k, s in enumerate(order):
        path.cusps += len(s.cusps)
        if backwards:
            # walking backwards the offset on side ``side`` is the *left* offset of the reversed piece
            path.add_run("piece", s.O[::-1], s.piece, s.t[::-1], side)
        else:
            path.add_run("piece", s.O, s.piece, s.t, side)
        last = k == count - 1
        if last and not chain.closed:
            break
        nxt = order[(k + 1) % count]
        if backwards:
            corner = s.P[0]
            n0, n1 = -s.N[0], -nxt.N[-1]
            t0, t1 = -_tangent(s.N[0]), -_tangent(nxt.N[-1])
            _add_join(path, corner, n0, n1, t0, t1, 1, distance, join, tol)
        else:
            corner = s.P[-1]
            n0, n1 = s.N[-1], nxt.N[0]
            _add_join(path, corner, n0, n1, _tangent(n0), _tangent(n1), side, distance, join, tol)


def _tangent(n):
    """Unit tangent of a unit left normal ``n``."""
    return np.array([n[1], -n[0]])


class EndCircle:
    """The circle of radius ``distance`` about an open chain's end: it only cuts the raw paths
    in the trimming (``intersect.circle_crossings``, with no polygon) and is never kept.

    It is drawn ``tol / 4`` inside (``radius``), as a polygon of chords within ``tol / 4``
    would lie: the raw offset of the chain touches the circle at its own end, tangentially
    (``O = P + d N`` with ``O'`` along the tangent), and its first chord, within ``tol / 4`` of
    the offset, would dip into the exact circle and cut it there."""

    def __init__(self, centre, distance, tol):
        self.centre = np.asarray(centre, dtype=float)
        self.radius = max(float(distance) - 0.25 * tol, 0.0)
