"""Writing computed plane curves into Sketcher sketches.

* ``fit_curve_2d`` turns a polyline (points in sketch coordinates, assumed dense
  enough that linear interpolation follows the true curve) into ONE Part geometry
  in the XY plane: a ``Part.LineSegment`` when every point lies within ``tol`` of
  the chord, a ``Part.Circle`` / ``Part.ArcOfCircle`` when a least-squares circle
  (Kasa fit: minimise sum (|p - c|^2 - r^2)^2, linear in c and r^2 - |c|^2) has
  every point within ``tol``, else a ``Part.BSplineCurve`` approximating the
  points (OpenCASCADE's GeomAPI_PointsToBSpline, chord-length parameters).
  Every result is checked: each point is within ``tol`` of the curve and the
  curve's midpoints between consecutive points are within ``tol`` of the polyline;
  where no fit passes, the polyline itself is written (a degree-1 B-spline).
* ``fill_sketch`` replaces a sketch's geometry by those curves plus sketch
  points, with Block constraints so that the generated geometry cannot be
  dragged by accident; a polyline that is no line or circle is cut at its corners
  (``fit_polyline_2d``, ``split_at_turns``: where it turns by more than ``CORNER_TURN``
  at one point, or its step changes ``STEP_RATIO`` times), each part its own geometry: the
  loop of a face lying in the plane, edge by edge.
* ``plane_placement`` / ``to_sketch_coords`` / ``from_sketch_coords``: the
  placement of a sketch on the plane ``n . x = level`` (sketch normal = n, in-plane
  x axis = the projection of the world axis least parallel to n) and the change
  of coordinates between 3D points and sketch coordinates; ``place_sketch`` puts a
  sketch there (detached from any support).
"""
import math

import numpy as np

import FreeCAD
import Part
import Sketcher

from freecad_cagd.core.curves.primitives import kasa_circle
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.geom2d import segment_distances

_Z = FreeCAD.Vector(0, 0, 1)
CORNER_TURN = 0.1  # radians: a polyline turning more at one point has a corner there (a dense
# polyline of a smooth curve turns by its step times the curvature; a finer split only makes
# more geometries, each still within the tolerance of its points)
STEP_RATIO = 50.0  # ... or where one step is this many times its neighbour (a line edge's one step
# next to an arc's dense ones: adaptive samples of one smooth curve change by a few times at most)


def _vec(p):
    return FreeCAD.Vector(float(p[0]), float(p[1]), 0.0)


def _clean(points, closed):
    """(k, 2) float array without consecutive duplicates; closed ones end on their start."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if not np.all(np.isfinite(pts)):
        raise InputError("polyline holds non-finite coordinates")
    if len(pts) > 1:
        step = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        keep = np.concatenate([[True], step > 1e-14 * (1.0 + np.abs(pts[1:]).max(axis=1))])
        pts = pts[keep]
    if closed and len(pts) > 1 and np.linalg.norm(pts[0] - pts[-1]) > 1e-14:
        pts = np.vstack([pts, pts[:1]])
    return pts


def _as_line(pts, tol):
    a, b = pts[0], pts[-1]
    chord = b - a
    length = np.linalg.norm(chord)
    if length == 0.0:
        return None
    u = chord / length
    rel = pts - a
    along = rel @ u
    off = np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])
    if off.max() > tol or np.any(np.diff(along) < -tol):
        return None
    return Part.LineSegment(_vec(a), _vec(b))


def _as_circle(pts, tol, closed):
    if len(pts) < 4:
        return None
    centre, radius = kasa_circle(pts)
    if centre is None:
        return None
    extent = np.ptp(pts, axis=0).max()
    if radius > 1e3 * max(extent, tol):
        return None
    rel = pts - centre
    if np.abs(np.linalg.norm(rel, axis=1) - radius).max() > tol:
        return None
    ang = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    steps = np.diff(ang)
    if not (np.all(steps > 0) or np.all(steps < 0)) or np.abs(steps).max() > math.pi / 2:
        return None  # the points must run monotonically around the circle
    sweep = ang[-1] - ang[0]
    circle = Part.Circle(FreeCAD.Vector(centre[0], centre[1], 0), _Z, radius)
    if closed:
        return circle if abs(abs(sweep) - 2 * math.pi) < 1e-6 else None
    if abs(sweep) >= 2 * math.pi - 1e-9:
        return None
    a0, a1 = (ang[0], ang[-1]) if sweep > 0 else (ang[-1], ang[0])
    return Part.ArcOfCircle(circle, float(a0), float(a1))


def _turns(h0, h1):
    """The unsigned turns from headings ``h0`` to ``h1`` (radians, in [0, pi])."""
    return np.abs(np.remainder(h1 - h0 + np.pi, 2 * np.pi) - np.pi)


def _chord_sag_allowance(pts):
    """Per segment, an estimate of how far the true curve may leave the chord: twice the
    sag ``h^2 k / 8`` of a chord of length ``h`` on a curve of curvature ``k``, with ``k``
    the larger of the curvatures at its two ends estimated from the polyline (the turn at
    a point over the mean of its two steps). (Half the second difference, as before, is
    that only for equal steps: where a long line step meets a dense arc it allowed a swing of
    a quarter of the long step.)"""
    k = len(pts)
    if k < 3:
        return np.zeros(max(k - 1, 0))
    d = np.diff(pts, axis=0)
    h = np.linalg.norm(d, axis=1)
    heading = np.arctan2(d[:, 1], d[:, 0])
    curvature = _turns(heading[:-1], heading[1:]) / (0.5 * (h[:-1] + h[1:]))  # at the inner points
    at_ends = np.zeros(k - 1)
    at_ends[:-1] = np.maximum(at_ends[:-1], curvature)
    at_ends[1:] = np.maximum(at_ends[1:], curvature)
    return h * h * at_ends / 4


def curve_deviation(geometry, pts):
    """How far ``geometry`` strays from the polyline ``pts`` beyond the polyline's own
    chord sag: max over (a) the points' distances to the curve and (b) the distances
    of the curve's midpoints (between consecutive points' foot parameters) to the
    polyline segment, minus the segment's ``_chord_sag_allowance``."""
    params = []
    worst = 0.0
    for p in pts:
        v = _vec(p)
        t = geometry.parameter(v)
        params.append(t)
        worst = max(worst, (geometry.value(t) - v).Length)
    params = np.array(params)
    if len(pts) > 1:
        mids = 0.5 * (params[:-1] + params[1:])
        q = np.array([[c.x, c.y] for c in (geometry.value(float(t)) for t in mids)])
        excess = segment_distances(q, pts[:-1], pts[1:]) - _chord_sag_allowance(pts)
        worst = max(worst, excess.max())
    return worst


def _approximate(pts, tol):
    curve = Part.BSplineCurve()
    vecs = [_vec(p) for p in pts]
    curve.approximate(Points=vecs, DegMin=min(3, len(vecs) - 1), DegMax=8,
                      Tolerance=tol, Continuity="C2", ParamType="ChordLength")
    return curve


def _as_bspline(pts, tol, closed):
    """Approximation (tolerance tol/2, then tighter) checked by ``curve_deviation`` on
    every point; dense polylines are first approximated through every 4th point (much
    faster, and usually within tol already); then interpolation through all points (sparse
    polylines), checked too. None where none passes."""
    attempts = []
    if len(pts) > 400:
        sub = np.vstack([pts[:-1:4], pts[-1:]])
        attempts.append((sub, 0.5))
    attempts += [(pts, 0.5), (pts, 0.1), (pts, 0.01)]
    for sample, factor in attempts:
        try:
            curve = _approximate(sample, tol * factor)
        except Part.OCCError:
            continue
        if curve_deviation(curve, pts) <= tol:
            return curve
    curve = Part.BSplineCurve()  # passes through every point
    vecs = [_vec(p) for p in pts]
    try:
        curve.interpolate(Points=vecs[:-1] if closed else vecs, PeriodicFlag=closed)
    except Part.OCCError:
        return None
    return curve if curve_deviation(curve, pts) <= tol else None


def _polyline_bspline(pts):
    """The polyline ``pts`` itself as a degree-1 B-spline (chord-length knots)."""
    knots = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    curve = Part.BSplineCurve()
    curve.buildFromPolesMultsKnots([_vec(p) for p in pts], [2] + [1] * (len(pts) - 2) + [2], knots.tolist(),
                                   False, 1)
    return curve


def _validated(points, tol, closed):
    """The cleaned points (``_clean``) of a polyline to fit, ``InputError`` for bad ones."""
    if not tol > 0:
        raise InputError("tolerance must be > 0, got %r" % (tol,))
    pts = _clean(points, closed)
    if len(pts) < 2 or (closed and len(pts) < 4):
        raise InputError("a curve needs at least two distinct points (closed: three)")
    return pts


def _line_or_circle(pts, tol, closed):
    """The line (open polylines only), circle or arc every point is within ``tol`` of, or None."""
    line = None if closed else _as_line(pts, tol)
    return line if line is not None else _as_circle(pts, tol, closed)


def fit_curve_2d(points, tol, closed=False):
    """One Part geometry in the XY plane through ``points`` ((k, 2)), within ``tol``.

    Line, circle or arc when the points really are one (every point within tol),
    else a B-spline approximation, checked against the polyline; the polyline itself (a
    degree-1 B-spline) where no approximation passes."""
    pts = _validated(points, tol, closed)
    geometry = _line_or_circle(pts, tol, closed)
    return geometry if geometry is not None else _fitted_or_polyline(pts, tol, closed)


def _fitted_or_polyline(pts, tol, closed):
    """The checked B-spline approximation of ``pts`` (``_as_bspline``), else the polyline itself."""
    curve = _as_bspline(pts, tol, closed)
    return curve if curve is not None else _polyline_bspline(pts)


def fit_polyline_2d(points, tol, closed=False):
    """Part geometries through ``points``, within ``tol``: its line, circle or arc where it is
    one; else, where it has corners (``split_at_turns``), each part between them fitted on
    its own (``fit_curve_2d``: the loop of a face lying in the plane, lines and arcs of very
    different steps, that no one B-spline followed: on ``face2.brep`` OCC's approximations of
    its two loops took 20 s and failed, the parts take 1 s); else ``fit_curve_2d``'s one
    geometry."""
    pts = _validated(points, tol, closed)
    simple = _line_or_circle(pts, tol, closed)
    if simple is not None:
        return [simple]
    parts = split_at_turns(pts, closed)
    if len(parts) == 1:  # no corner: its line or circle was tried above
        return [_fitted_or_polyline(pts, tol, closed)]
    return [fit_curve_2d(part, tol, part_closed) for part, part_closed in parts]


def split_at_turns(points, closed, angle=CORNER_TURN, ratio=STEP_RATIO):
    """``[(points, closed)]``: the polyline cut at every point where it turns by more than
    ``angle`` or where one step is more than ``ratio`` times the next or the one before (a
    closed one with such points becomes open parts starting at one of them)."""
    pts = _clean(points, closed)
    if len(pts) < 3:
        return [(pts, closed)]
    ring = pts[:-1] if closed else pts
    d = np.diff(np.vstack([ring, ring[:1]]) if closed else ring, axis=0)
    heading, step = np.arctan2(d[:, 1], d[:, 0]), np.hypot(d[:, 0], d[:, 1])
    nxt, nxt_step = (np.roll(heading, -1), np.roll(step, -1)) if closed else (heading[1:], step[1:])
    turn = _turns(heading[:len(nxt)], nxt)
    jump = np.maximum(nxt_step, step[:len(nxt)]) > ratio * np.minimum(nxt_step, step[:len(nxt)])
    corners = np.nonzero((turn > angle) | jump)[0] + 1  # the point after step i
    if closed:
        corners %= len(ring)
        if not len(corners):
            return [(pts, True)]
        corners = np.sort(corners)
        ring = np.roll(ring, -int(corners[0]), axis=0)
        cuts = np.concatenate([corners - corners[0], [len(ring)]])
        ring = np.vstack([ring, ring[:1]])
        return [(ring[a:b + 1], False) for a, b in zip(cuts[:-1], cuts[1:]) if b > a]
    cuts = np.concatenate([[0], corners[corners < len(pts) - 1], [len(pts) - 1]])
    return [(pts[a:b + 1], False) for a, b in zip(cuts[:-1], cuts[1:]) if b > a]


def placed_edges(geometries, placement):
    """Edges of sketch ``geometries`` moved to ``placement`` (the sketch's plane)."""
    out = []
    for g in geometries:
        edge = g.toShape()
        edge.Placement = placement
        out.append(edge)
    return out


def fill_sketch(sketch, polylines, points=(), tol=1e-7, block=True, geometries=()):
    """Replace ``sketch``'s geometry by ready Part ``geometries``, fitted ``polylines``
    [(array (k, 2), closed)] and sketch ``points`` [(x, y)]; Block constraints on everything
    when ``block``.

    Returns {"curves": [geometry indices], "points": [geometry indices]}."""
    geometries = list(geometries) + [g for pl, closed in polylines for g in fit_polyline_2d(pl, tol, bool(closed))]
    geometries_pts = [Part.Point(_vec(p)) for p in points]
    sketch.deleteAllGeometry()
    curves, pts_idx = [], []
    for geo in geometries:
        curves.append(sketch.addGeometry(geo, False))
    for geo in geometries_pts:
        pts_idx.append(sketch.addGeometry(geo, False))
    if block and (curves or pts_idx):
        sketch.addConstraint([Sketcher.Constraint("Block", i) for i in curves + pts_idx])
    return {"curves": curves, "points": pts_idx}


def plane_placement(normal, level):
    """Placement of a sketch on the plane ``normal . x = level`` (normal normalised here).

    Sketch z axis = n; sketch x axis = the world axis with the smallest |n_i| (first
    on ties) projected into the plane; y = n x (x axis); origin = level * n."""
    n = np.asarray(normal, dtype=float)
    length = np.linalg.norm(n)
    if not np.isfinite(length) or length == 0:
        raise InputError("plane normal must be a non-zero finite vector")
    n = n / length
    ref = np.zeros(3)
    ref[int(np.argmin(np.abs(n)))] = 1.0
    e1 = ref - (ref @ n) * n
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    m = FreeCAD.Matrix(e1[0], e2[0], n[0], 0,
                       e1[1], e2[1], n[1], 0,
                       e1[2], e2[2], n[2], 0,
                       0, 0, 0, 1)
    origin = FreeCAD.Vector(*(float(level) * n))
    return FreeCAD.Placement(origin, FreeCAD.Rotation(m))


def place_sketch(sketch, placement):
    """Detach ``sketch`` (no support, map mode Deactivated) and give it ``placement``."""
    if "AttachmentSupport" in sketch.PropertiesList:  # FreeCAD 1.x
        sketch.AttachmentSupport = None
    elif "Support" in sketch.PropertiesList:
        sketch.Support = None
    sketch.MapMode = "Deactivated"
    sketch.Placement = placement


def _frame(placement):
    m = placement.toMatrix()
    rot = np.array([[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]])
    base = placement.Base
    return rot, np.array([base.x, base.y, base.z])


def to_sketch_coords(placement, points3d):
    """(k, 2) sketch coordinates of 3D points (projected onto the sketch plane)."""
    rot, base = _frame(placement)
    p = np.asarray(points3d, dtype=float).reshape(-1, 3)
    return ((p - base) @ rot)[:, :2]


def from_sketch_coords(placement, points2d):
    """(k, 3) global points of sketch coordinates (k, 2)."""
    rot, base = _frame(placement)
    p = np.asarray(points2d, dtype=float).reshape(-1, 2)
    return p[:, :1] * rot[:, 0] + p[:, 1:2] * rot[:, 1] + base
