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
import FreeCAD
import Part

from freecad_cagd.core.curves.build import CHAIN_SHARE
from freecad_cagd.core.curves.compact import compact_forms, written_forms
from freecad_cagd.core.curves.offset_curves import offset_curves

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


def offset_geometries(result, tol):
    """The Part geometries of a trimmed offset (``core.offsets.trim.OffsetResult``): each
    part's lines, arcs and chains on the true offset (``core.curves.offset_curves``), a
    chain written as its compact B-spline where that is smaller (within ``CHAIN_SHARE tol``
    of the true offset, as the chain)."""
    shapes = [s for parts in offset_curves(result.chains, result.distance, tol) for shapes in parts for s in shapes]
    chains = [s for s in shapes if getattr(s, "kind", None) is None]
    compact = dict(zip(map(id, chains), compact_forms(chains, CHAIN_SHARE * tol)))
    return [curve_geometry(compact.get(id(s)) or s) for s in shapes]


def component_geometries(component, tol):
    """Part geometries of one section component's branches (in order), or None when the
    component has no chains (an edge lying in the plane: its points are fitted instead)."""
    if component.kind == "point" or not component.branches:
        return None
    return [curve_geometry(s) for s in written_forms(component.branches, tol)]
