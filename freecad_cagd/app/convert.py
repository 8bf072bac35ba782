"""Conversion between OpenCASCADE geometry (``Part``) and the core spline kernel.

* ``surface_from_part`` / ``curve_from_part``: ``Part.BSplineSurface`` /
  ``Part.BSplineCurve`` (rational or not, any knots, periodic ones through a
  non-periodic copy: ``setNotPeriodic`` keeps the parametrisation, the kernel
  clamps the resulting knot vector), Bezier ones, and any other bounded
  geometry exactly through ``Edge.toNurbs()`` (curves; conics then carry OCC's rational
  parametrisation, not the angle) or ``Part.Face(surface).toNurbs()``; 2D
  (``Geom2d``) conics only have ``toBSpline()``, an approximation (~1e-8).
* ``surface_to_part`` / ``curve_to_part``: back with ``buildFromPolesMultsKnots``.
* ``face_data(face)``: the face's NURBS surface (``face.toNurbs()``, which
  handles planes, cylinders, cones, spheres, tori, revolution and extrusion
  surfaces) with its trimming loops in parameter space: the p-curves of the
  edges of each wire (``face.curveOnSurface(edge)``), sampled adaptively to a
  chord tolerance (straight ones exactly), chained
  end to end, the outer loop first and counter-clockwise, holes clockwise.
  ``contains(u, v)`` is the even-odd point-in-polygon rule on those loops
  (``LoopIndex``).
* ``FaceLoops(face)``: the same loops in the face's *own* surface parameters (for
  planes, cylinders, cones, spheres and tori, sectioned without conversion).
"""
import math

import numpy as np

import FreeCAD
import Part

from freecad_cagd.core.splines.curve import BSplineCurve
from freecad_cagd.core.splines.surface import BSplineSurface
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.splines.knots import distinct_knots, flat_knots


# ------------------------------------------------------------------ surfaces

def _bezier_knots(degree):
    return [0.0, 1.0], [degree + 1, degree + 1]


def _as_part_bspline_surface(surface):
    """A non-periodic ``Part.BSplineSurface`` copy of ``surface`` (exact conversion)."""
    if isinstance(surface, Part.BSplineSurface):
        surf = surface.copy()
    elif isinstance(surface, Part.BezierSurface):
        (ku, mu), (kv, mv) = _bezier_knots(surface.UDegree), _bezier_knots(surface.VDegree)
        surf = Part.BSplineSurface()
        surf.buildFromPolesMultsKnots(surface.getPoles(), mu, mv, ku, kv, False, False,
                                      surface.UDegree, surface.VDegree, surface.getWeights())
    elif hasattr(surface, "bounds") and hasattr(surface, "getDN"):
        if max(abs(b) for b in surface.bounds()) >= 1e99:      # OCC's "infinite"
            raise InputError("cannot convert the unbounded surface %s to a B-spline surface" % surface.TypeId)
        surf = Part.Face(surface).toNurbs().Faces[0].Surface   # exact for elementary surfaces
    else:
        raise InputError("not a Part surface: %r" % (surface,))
    if surf.isUPeriodic():
        surf.setUNotPeriodic()
    if surf.isVPeriodic():
        surf.setVNotPeriodic()
    return surf


def surface_from_part(part_surface):
    """The core ``BSplineSurface`` of a ``Part`` surface (same parametrisation)."""
    surf = _as_part_bspline_surface(part_surface)
    poles = np.array([[tuple(p) for p in row] for row in surf.getPoles()], dtype=float)
    weights = np.array(surf.getWeights(), dtype=float)
    return BSplineSurface(surf.UDegree, surf.VDegree,
                          flat_knots(surf.getUKnots(), surf.getUMultiplicities()),
                          flat_knots(surf.getVKnots(), surf.getVMultiplicities()),
                          poles, weights if surf.isURational() or surf.isVRational() else None)


def surface_to_part(surface):
    """A ``Part.BSplineSurface`` equal to the core ``surface``."""
    ku, mu = distinct_knots(surface.knots_u)
    kv, mv = distinct_knots(surface.knots_v)
    poles = [[FreeCAD.Vector(*map(float, p)) for p in row] for row in surface.poles]
    part = Part.BSplineSurface()
    part.buildFromPolesMultsKnots(poles, mu, mv, ku, kv, False, False,
                                  surface.degree_u, surface.degree_v, surface.weights.tolist())
    return part


# ------------------------------------------------------------------ curves

def _as_part_bspline_curve(curve):
    """A non-periodic B-spline copy (``Part.BSplineCurve`` or ``Geom2d``) of ``curve`` or an edge.

    Other 3D curves go through the edge's ``toNurbs()`` (exact rational conics;
    ``toBSpline()`` would approximate them): the curve's own ``Part.Circle.toNurbs()``
    of FreeCAD 0.20.2 puts every circle in the XY plane, the shape-level conversion
    ``Part.Edge(curve, first, last).toNurbs()`` keeps it where it is. 2D (``Geom2d``)
    curves only have ``toBSpline()``.
    """
    first = last = None
    if isinstance(curve, Part.Edge):
        curve, first, last = curve.Curve, curve.FirstParameter, curve.LastParameter
    if isinstance(curve, (Part.BSplineCurve, Part.Geom2d.BSplineCurve2d)):
        bsp = curve.copy()
        if first is not None and (first, last) != (bsp.FirstParameter, bsp.LastParameter):
            bsp.segment(first, last)
    elif hasattr(curve, "toNurbs") or hasattr(curve, "toBSpline"):
        if first is None and max(abs(curve.FirstParameter), abs(curve.LastParameter)) >= 1e99:
            raise InputError("cannot convert the unbounded curve %s to a B-spline curve" % curve.TypeId)
        if first is None:
            first, last = curve.FirstParameter, curve.LastParameter
        try:
            if hasattr(curve, "toNurbs"):
                bsp = Part.Edge(curve, first, last).toNurbs().Edges[0].Curve
            else:
                bsp = curve.toBSpline(first, last)
        except Exception as exc:  # unbounded lines etc.
            raise InputError("cannot convert %s to a B-spline curve: %s"
                             % (getattr(curve, "TypeId", curve), exc))
    else:
        raise InputError("not a Part curve: %r" % (curve,))
    if bsp.isPeriodic():
        bsp.setNotPeriodic()
    return bsp


def curve_from_part(part_curve):
    """The core ``BSplineCurve`` of a Part curve (3D, or 2D ``Geom2d``), or of an edge."""
    bsp = _as_part_bspline_curve(part_curve)
    dim = 2 if isinstance(bsp, Part.Geom2d.BSplineCurve2d) else 3
    poles = np.array([(p.x, p.y, p.z)[:dim] if dim == 3 else (p.x, p.y) for p in bsp.getPoles()], dtype=float)
    weights = np.array(bsp.getWeights(), dtype=float)
    return BSplineCurve(bsp.Degree, flat_knots(bsp.getKnots(), bsp.getMultiplicities()), poles,
                        weights if bsp.isRational() else None)


def curve_to_part(curve):
    """A ``Part.BSplineCurve`` (3D) or ``Part.Geom2d.BSplineCurve2d`` (2D) equal to ``curve``."""
    knots, mults = distinct_knots(curve.knots)
    if curve.dimension == 2:
        part = Part.Geom2d.BSplineCurve2d()
        poles = [FreeCAD.Base.Vector2d(*map(float, p)) for p in curve.poles]
    else:
        part = Part.BSplineCurve()
        poles = [FreeCAD.Vector(*map(float, p)) for p in curve.poles]
    part.buildFromPolesMultsKnots(poles, mults, knots, False, curve.degree, curve.weights.tolist())
    return part


# ------------------------------------------------------------------ faces and their trimming loops

def _sample_adaptively(curve2d, first, last, start, tol, max_points=20000):
    """Parameters on ``[first, last]`` whose polyline is within ``tol`` of the curve.

    Starting from ``start`` uniform samples, every segment whose mid-parameter point is
    farther than ``tol`` from its chord is halved, until none is (or ``max_points``).
    """
    def values(ts):
        return np.array([(q.x, q.y) for q in map(curve2d.value, ts)], dtype=float)

    ts = np.linspace(first, last, start)
    pts = values(ts)
    while len(ts) < max_points:
        mid_t = 0.5 * (ts[:-1] + ts[1:])
        mid = values(mid_t)
        chord = pts[1:] - pts[:-1]
        length = np.maximum(np.linalg.norm(chord, axis=1), 1e-300)
        rel = mid - pts[:-1]
        deviation = np.abs(chord[:, 0] * rel[:, 1] - chord[:, 1] * rel[:, 0]) / length
        deviation = np.where(length > 1e-300, deviation, np.linalg.norm(rel, axis=1))
        split = deviation > tol
        if not split.any():
            break
        order = np.argsort(np.r_[ts, mid_t[split]], kind="stable")
        ts = np.r_[ts, mid_t[split]][order]
        pts = np.vstack([pts, mid[split]])[order]
    return pts


def _edge_polyline(face, edge, tol):
    """Parameter-space points of ``edge`` on ``face`` from its p-curve, in the edge's direction.

    Straight p-curves (lines, degree-1 B-splines) are exact polylines through their
    breakpoints; others are sampled to within ``tol`` (chord error: OCC's
    ``discretize(Deflection=tol)``, else adaptive halving). An edge without a p-curve
    is projected: its 3-D points (within ``tol`` of the edge) mapped by the surface's
    ``parameter``.
    """
    pcurve = face.curveOnSurface(edge)
    if pcurve is None:
        surf = face.Surface
        pts = np.array([tuple(surf.parameter(q)) for q in edge.discretize(Deflection=tol)], dtype=float)
        return pts[::-1] if edge.Orientation == "Reversed" else pts
    curve2d, first, last = pcurve
    if isinstance(curve2d, (Part.Geom2d.Line2dSegment, Part.Geom2d.Line2d)):
        ts = [first, last]
    elif isinstance(curve2d, Part.Geom2d.BSplineCurve2d) and curve2d.Degree == 1:
        knots = np.array(curve2d.getKnots())
        ts = np.r_[first, knots[(knots > first) & (knots < last)], last]
    else:
        try:
            pts = np.array([(q.x, q.y) for q in curve2d.discretize(Deflection=tol, First=first, Last=last)])
        except (Part.OCCError, RuntimeError, TypeError):
            start = max(17, 4 * curve2d.NbPoles + 1) if hasattr(curve2d, "NbPoles") else 33
            pts = _sample_adaptively(curve2d, first, last, start, tol)
        return pts[::-1] if edge.Orientation == "Reversed" else pts
    pts = np.array([(q.x, q.y) for q in map(curve2d.value, ts)], dtype=float)
    return pts[::-1] if edge.Orientation == "Reversed" else pts


def _chain(pieces):
    """Join polylines end to end into one closed loop (each piece flipped when that fits better)."""
    loop = [pieces[0]]
    rest = list(pieces[1:])
    while rest:
        end = loop[-1][-1]
        gaps = [(min(np.linalg.norm(p[0] - end), np.linalg.norm(p[-1] - end)), i) for i, p in enumerate(rest)]
        _, i = min(gaps)
        piece = rest.pop(i)
        if np.linalg.norm(piece[-1] - end) < np.linalg.norm(piece[0] - end):
            piece = piece[::-1]
        loop.append(piece[1:])
    pts = np.vstack(loop)
    if np.linalg.norm(pts[-1] - pts[0]) > 0:
        pts = np.vstack([pts, pts[:1]])
    return pts


def signed_area(loop):
    """Shoelace area of a closed polyline (positive when counter-clockwise)."""
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]))


class LoopIndex:
    """Even-odd point-in-region test for closed polylines, with the edges binned in
    horizontal strips so a point is only tested against the edges crossing its strip.

    A point is inside when a ray towards ``+u`` crosses the loops' edges an odd number
    of times (edges counted half-open in ``v``, so vertices are not counted twice).
    """

    def __init__(self, loops):
        segments = np.concatenate([np.c_[loop[:-1], loop[1:]] for loop in loops])
        segments = segments[segments[:, 1] != segments[:, 3]]          # horizontal edges never cross
        self.x0, self.y0, self.x1, self.y1 = segments.T
        lo, hi = np.minimum(self.y0, self.y1), np.maximum(self.y0, self.y1)
        self.v_min, self.v_max = float(lo.min()), float(hi.max())
        self.n_bins = int(np.clip(len(segments) // 8, 1, 1024))
        self.height = (self.v_max - self.v_min) / self.n_bins
        first = self._bin(lo)
        last = self._bin(hi)
        # edge e belongs to every strip first[e]..last[e]
        counts = last - first + 1
        edge_ids = np.repeat(np.arange(len(segments)), counts)
        strip = np.repeat(first, counts) + (np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts))
        order = np.argsort(strip, kind="stable")
        self.edges = edge_ids[order]
        self.starts = np.searchsorted(strip[order], np.arange(self.n_bins + 1))
        self._x0, self._y0, self._x1, self._y1 = (a.tolist() for a in (self.x0, self.y0, self.x1, self.y1))

    def _bin(self, v):
        return np.clip(((v - self.v_min) / self.height).astype(int), 0, self.n_bins - 1)

    def contains_one(self, u, v):
        """Whether the single point ``(u, v)`` is inside (the same rule, scalar arithmetic)."""
        if not self.v_min <= v <= self.v_max:
            return False
        b = self._bin(np.array([v]))[0]
        count = 0
        for e in self.edges[self.starts[b]:self.starts[b + 1]].tolist():
            y0, y1 = self._y0[e], self._y1[e]
            if (y0 > v) != (y1 > v):
                x0 = self._x0[e]
                if u < x0 + (v - y0) * (self._x1[e] - x0) / (y1 - y0):
                    count += 1
        return count % 2 == 1

    def contains(self, u, v):
        """Boolean array: is each point ``(u, v)`` (flat arrays) inside?"""
        inside = np.zeros(u.size, dtype=bool)
        candidates = np.flatnonzero((v >= self.v_min) & (v <= self.v_max))
        if candidates.size == 0:
            return inside
        bins = self._bin(v[candidates])
        order = np.argsort(bins, kind="stable")
        candidates, bins = candidates[order], bins[order]
        cuts = np.flatnonzero(np.diff(bins)) + 1
        for group in np.split(np.arange(candidates.size), cuts):
            b = bins[group[0]]
            e = self.edges[self.starts[b]:self.starts[b + 1]]
            idx = candidates[group]
            pu, pv = u[idx, None], v[idx, None]
            y0, y1, x0, x1 = self.y0[e], self.y1[e], self.x0[e], self.x1[e]
            straddles = (y0 > pv) != (y1 > pv)
            with np.errstate(divide="ignore", invalid="ignore"):
                x_cross = x0 + (pv - y0) * (x1 - x0) / (y1 - y0)
            inside[idx] = np.count_nonzero(straddles & (pu < x_cross), axis=1) % 2 == 1
        return inside


class FaceData:
    """A face as the kernel sees it: ``surface`` (core BSplineSurface), ``nurbs_face``
    (the Part face after ``toNurbs``), ``loops`` (closed ``(k, 2)`` parameter polylines,
    outer first and counter-clockwise, holes clockwise), ``is_natural`` (the face is
    its whole parameter rectangle) and ``contains(u, v)``."""

    def __init__(self, surface, nurbs_face, loops, is_natural):
        self.surface = surface
        self.nurbs_face = nurbs_face
        self.loops = loops
        self.is_natural = is_natural
        self._index = None

    @property
    def domain(self):
        return self.surface.domain

    def contains(self, u, v):
        """True where ``(u, v)`` (scalars or arrays) lies in the trimmed face."""
        (u0, u1), (v0, v1) = self.surface.domain
        u, v = np.broadcast_arrays(np.asarray(u, dtype=float), np.asarray(v, dtype=float))
        in_box = (u >= u0) & (u <= u1) & (v >= v0) & (v <= v1)
        if self.is_natural:
            result = in_box
        else:
            if self._index is None:
                self._index = LoopIndex(self.loops)
            result = in_box & self._index.contains(u.ravel(), v.ravel()).reshape(u.shape)
        return bool(result) if result.ndim == 0 else result

    def __repr__(self):
        return "FaceData(%r, loops=%d, natural=%s)" % (self.surface, len(self.loops), self.is_natural)


def _shift_into(loop, lo, hi):
    """Shift a loop of a periodic direction by whole periods into ``[lo, hi]``."""
    period = hi - lo
    centre = 0.5 * (loop.min() + loop.max())
    return loop - period * np.floor((centre - lo) / period) if not lo <= centre <= hi else loop


def _oriented_loops(face, chord_tol, shift=None):
    """Closed parameter polylines of ``face``'s wires: outer first and counter-clockwise,
    holes clockwise; ``shift(loop)`` moves a loop of a periodic direction into range."""
    loops = []
    for wire in face.Wires:
        loop = _chain([_edge_polyline(face, e, chord_tol) for e in wire.OrderedEdges])
        loops.append(shift(loop) if shift is not None else loop)
    outer = face.OuterWire
    order = sorted(range(len(loops)), key=lambda i: not face.Wires[i].isSame(outer))
    loops = [loops[i] for i in order]
    return [loop if (signed_area(loop) > 0) == (i == 0) else loop[::-1] for i, loop in enumerate(loops)]


class FaceLoops:
    """A face's trimming loops in its *own* surface parameters (no conversion):
    ``loops`` as in ``FaceData``, ``contains(u, v)`` (even-odd rule), ``box`` (the
    loops' parameter bounds). Periodic directions: a query is first moved by whole
    periods into the face's parameter range, and where that range is longer than one period
    (a helical strip on a cylinder, running round it twice: the root face of a bottle's
    thread) each further whole period within it is tried too; the face never overlaps
    itself, so at most one of them is inside."""

    def __init__(self, face, loop_tol=1e-6):
        u0, u1, v0, v1 = face.ParameterRange
        surf = face.Surface
        self.periods = (surf.UPeriod() if surf.isUPeriodic() else None,
                        surf.VPeriod() if surf.isVPeriodic() else None)
        self.lows = (u0, v0)
        chord_tol = loop_tol * max(u1 - u0, v1 - v0, 1e-300)
        self.loops = _oriented_loops(face, chord_tol)
        allpts = np.vstack(self.loops)
        self.box = (float(allpts[:, 0].min()), float(allpts[:, 0].max()),
                    float(allpts[:, 1].min()), float(allpts[:, 1].max()))
        self._index = LoopIndex(self.loops)

    def _candidates(self, k, w):
        """The parameters ``w`` (a float or an array) of direction ``k`` moved into the face's
        range, and the further whole periods that stay within its box: a list."""
        period = self.periods[k]
        if not period:
            return [w]
        lo = self.lows[k] - 1e-9 * period
        base = lo + (w - lo) % period
        turns = max(1, int(math.ceil((self.box[2 * k + 1] - lo) / period - 1e-12)))
        return [base + j * period for j in range(turns)]

    def contains_one(self, u, v):
        """Whether the single point ``(u, v)`` lies in the face (scalar arithmetic)."""
        u0, u1, v0, v1 = self.box
        return any(u0 <= cu <= u1 and v0 <= cv <= v1 and self._index.contains_one(cu, cv)
                   for cu in self._candidates(0, float(u)) for cv in self._candidates(1, float(v)))

    def contains(self, u, v):
        u, v = np.broadcast_arrays(np.atleast_1d(np.asarray(u, float)), np.atleast_1d(np.asarray(v, float)))
        u, v = u.astype(float).ravel(), v.astype(float).ravel()
        u0, u1, v0, v1 = self.box
        inside = np.zeros(u.size, bool)
        for cu in self._candidates(0, u):
            for cv in self._candidates(1, v):
                test = ~inside & (cu >= u0) & (cu <= u1) & (cv >= v0) & (cv <= v1)
                if test.any():
                    idx = np.flatnonzero(test)
                    inside[idx] = self._index.contains(cu[idx], cv[idx])
        return inside


def face_data(face, loop_tol=1e-6):
    """``FaceData`` of a Part face (see the module docstring).

    ``loop_tol``: largest distance between the sampled loops and the true p-curves,
    relative to the size of the parameter domain.
    """
    if not isinstance(face, Part.Face):
        raise InputError("face_data needs a Part.Face, got %r" % (face,))
    nurbs = face.toNurbs().Faces[0]
    part_surface = nurbs.Surface
    surface = surface_from_part(part_surface)
    (u0, u1), (v0, v1) = surface.domain
    chord_tol = loop_tol * max(u1 - u0, v1 - v0)

    def shift(loop):
        if part_surface.isUPeriodic():
            loop[:, 0] = _shift_into(loop[:, 0], u0, u1)
        if part_surface.isVPeriodic():
            loop[:, 1] = _shift_into(loop[:, 1], v0, v1)
        return loop

    loops = _oriented_loops(nurbs, chord_tol, shift)
    scale = max(u1 - u0, v1 - v0)
    box_area = (u1 - u0) * (v1 - v0)
    tol = 1e-9 * scale
    on_box = (len(loops) == 1 and abs(abs(signed_area(loops[0])) - box_area) <= 1e-9 * box_area
              and bool(np.all((np.abs(loops[0][:, 0] - u0) <= tol) | (np.abs(loops[0][:, 0] - u1) <= tol)
                              | (np.abs(loops[0][:, 1] - v0) <= tol) | (np.abs(loops[0][:, 1] - v1) <= tol))))
    return FaceData(surface, nurbs, loops, on_box)
