"""Sketch geometry straight from section chains (``core.curves``): no OCC fitting, no projection.

Each branch of a component (a chain between corners) becomes ONE Part geometry in
the sketch's XY plane, its written form (``core.curves.compact.written_forms``): a
``Part.LineSegment`` or ``Part.Circle``/``Part.ArcOfCircle`` where the true points are
within ``tol / 2`` of one, else the compact quintic B-spline within ``CHAIN_SHARE tol`` of
the true curve, else the chain's own B-spline (``SpanChain.to_bspline``, lossless; the
chain too is within ``CHAIN_SHARE tol`` of the true curve).
The chains are already in sketch coordinates (``core.curves.plane_frame``, the rule
of ``sketch_writer.plane_placement``). Checked in tests (``tests/test_chain_sketch.py``),
not at run time: no OCC projection here.
"""
import math

import FreeCAD
import Part

from freecad_cagd.core.curves.compact import written_forms
from freecad_cagd.core.precision import join_tolerance

_Z = FreeCAD.Vector(0, 0, 1)


def _vec(p):
    return FreeCAD.Vector(float(p[0]), float(p[1]), 0.0)


def bspline_geometry(spline):
    """A ``Part.BSplineCurve`` from a {"degree", "knots", "mults", "poles", "weights"} dict."""
    curve = Part.BSplineCurve()
    curve.buildFromPolesMultsKnots([_vec(p) for p in spline["poles"]], spline["mults"], spline["knots"], False,
                                   spline["degree"], spline["weights"])
    return curve


def prepare(sections, tol):
    """Find the written forms of every branch of ``sections`` in one batch (cached on the
    branches, so the sketches of all planes cost one least-squares solve per round)."""
    written_forms([b for sec in sections for comp in sec.components for b in (comp.branches or [])], tol)


def curve_geometry(shape):
    """The Part geometry of a ``primitives.Line``, ``primitives.Arc``, ``compact.CompactSpline``
    or ``SpanChain``."""
    kind = getattr(shape, "kind", None)
    if kind == "line":
        return Part.LineSegment(_vec(shape.start), _vec(shape.end))
    if kind == "arc":
        circle = Part.Circle(_vec(shape.centre), _Z, shape.radius)
        return circle if shape.full else Part.ArcOfCircle(circle, shape.a0, shape.a1)
    return bspline_geometry(shape.to_bspline())


def component_geometries(component, tol):
    """Part geometries of one section component's branches (in order), or None when the
    component has no chains (an edge lying in the plane: its points are fitted instead);
    consecutive ones meet exactly (``meet_ends``) across every junction of the component: the
    section joined its pieces there, within the join tolerance (``precision.join_tolerance``)
    or, where the model's tolerance was used, across a larger gap its messages report. (With
    ``tol`` as the limit, the gaps between ``tol`` and the join tolerance stayed open: on the
    hammer model, x = -8303.51, a closed section was two open wires, 0.007 and 0.018 apart
    at tolerance 0.004.)"""
    if component.kind == "point" or not component.branches:
        return None
    closed = component.kind == "closed"
    return meet_ends([curve_geometry(s) for s in written_forms(component.branches, tol)], closed,
                     max(join_tolerance(tol), _largest_junction_gap(component.branches, closed)))


def _largest_junction_gap(branches, closed):
    """The largest distance from a branch's end to the next one's start (and from the last's
    end to the first's start on a closed component)."""
    pairs = list(zip(branches[:-1], branches[1:])) + ([(branches[-1], branches[0])] if closed else [])
    return max((math.dist(a.end, b.start) for a, b in pairs), default=0.0)


def meet_ends(geometries, closed, limit):
    """``geometries`` (consecutive curves of one wire; a ``closed`` one's last meets its first)
    with every junction closed where its gap is at most ``limit``: two branches meet at a true
    point computed on each side (two patches, or a patch and a closed form), so their ends differ
    by rounding or a little more, and OpenCASCADE takes a wire as connected only within 1e-7.
    The ends that meet are the nearest pair (an arc runs counter-clockwise whichever way its wire
    passes it). The common point is an arc's end (its circle stays exact), else a segment's (an
    exact point of a closed form), else the mean of the two; a segment's end or a B-spline's end
    pole moves there, so a curve moves by at most the gap, near its end. Two arcs both end at
    the crossing of their circles, each end moving along its own circle, which loses nothing:
    up to the join tolerance away (where a polygon found the shallow crossing of two arcs, an
    end may be off by more than the gap). Gaps above ``limit`` (a model's own gaps, far above its
    tolerance) and whole circles are left as they are."""
    pairs = [(k, k + 1) for k in range(len(geometries) - 1)]
    if closed and len(geometries) > 1:
        pairs.append((len(geometries) - 1, 0))
    rank = {Part.ArcOfCircle: 0, Part.LineSegment: 1}
    for a, b in pairs:
        ga, gb = geometries[a], geometries[b]
        if not (hasattr(ga, "StartPoint") and hasattr(gb, "StartPoint")):
            continue  # a whole circle has no ends
        # the ends that meet (an arc runs counter-clockwise whichever way its wire passes it)
        gap, la, lb = min(((ea - eb).Length, ia, ib) for ia, ea in ((False, ga.StartPoint), (True, ga.EndPoint))
                          for ib, eb in ((False, gb.StartPoint), (True, gb.EndPoint)))
        if gap == 0 or gap > limit:
            continue
        end, start = (ga.EndPoint if la else ga.StartPoint), (gb.EndPoint if lb else gb.StartPoint)
        ra, rb = rank.get(type(ga), 2), rank.get(type(gb), 2)
        if ra == rb == 0:  # two arcs: both ends go along their circles to the circles' crossing
            common = _circle_crossing(ga, gb, (end + start) * 0.5)
            reach = join_tolerance(limit)  # an end moving along its own circle loses nothing
            if common is not None and (common - end).Length <= reach and (common - start).Length <= reach:
                _move_arc_end(ga, common, la)
                _move_arc_end(gb, common, lb)
            continue
        common = end if ra < rb else start if rb < ra else (end + start) * 0.5
        _move_end(ga, common, la)
        _move_end(gb, common, lb)
    return geometries


def _circle_crossing(a, b, near):
    """The crossing of the circles of arcs ``a`` and ``b`` nearest ``near`` (their common chord's
    foot ``c1 + t u`` plus or minus ``h`` across it; one point where they touch), or None for
    concentric circles or circles that miss by more than rounding."""
    c1, c2 = a.Center, b.Center
    r1, r2 = a.Radius, b.Radius
    axis = c2 - c1
    dist = axis.Length
    if dist == 0:
        return None
    u = axis * (1.0 / dist)
    t = (r1 * r1 - r2 * r2 + dist * dist) / (2 * dist)
    h2 = r1 * r1 - t * t
    if h2 < -1e-12 * r1 * r1:
        return None
    across = FreeCAD.Vector(-u.y, u.x, 0) * max(h2, 0.0) ** 0.5
    foot = c1 + u * t
    return min((foot + across, foot - across), key=lambda p: (p - near).Length)


def _move_arc_end(arc, point, last):
    """Move the end (``last``) or start of an arc along its circle to the angle of ``point``
    (on that circle), keeping the arc's sweep within a turn of what it was."""
    angle = arc.Circle.parameter(point)  # on the whole circle: the end may move past the arc
    first, final = arc.FirstParameter, arc.LastParameter
    if last:
        final = first + (angle - first) % (2 * math.pi)
    else:
        first = final - (final - angle) % (2 * math.pi)
    arc.setParameterRange(first, final)


def _move_end(geometry, point, last):
    """Move the end (``last``) or start of a segment or B-spline to ``point`` (arcs stay)."""
    if isinstance(geometry, Part.LineSegment):
        if last:
            geometry.EndPoint = point
        else:
            geometry.StartPoint = point
    elif isinstance(geometry, Part.BSplineCurve):
        geometry.setPole(geometry.NbPoles if last else 1, point)
