"""Sketch geometry straight from section chains (``core.curves``): no fitting, no projection.

Each branch of a component (a chain between corners) becomes ONE Part geometry in
the sketch's XY plane: a ``Part.LineSegment`` or ``Part.Circle``/``Part.ArcOfCircle``
where ``core.curves.primitives.recognise`` finds the true points within ``tol / 2``
of one (the chain itself is within ``tol / 2`` of the true curve), else the chain's
own B-spline (``SpanChain.to_bspline``: its poles, knots and multiplicities, lossless).
The chains are already in sketch coordinates (``core.curves.plane_frame``, the rule
of ``sketch_writer.plane_placement``). Checked in tests (``tests/test_chain_sketch.py``),
not at run time: no OCC projection here.
"""
import FreeCAD
import Part

from freecad_cagd.core.curves.offset_curves import offset_curves
from freecad_cagd.core.curves.primitives import recognise

_Z = FreeCAD.Vector(0, 0, 1)


def _vec(p):
    return FreeCAD.Vector(float(p[0]), float(p[1]), 0.0)


def bspline_geometry(spline):
    """A ``Part.BSplineCurve`` from a {"degree", "knots", "mults", "poles", "weights"} dict."""
    curve = Part.BSplineCurve()
    curve.buildFromPolesMultsKnots([_vec(p) for p in spline["poles"]], spline["mults"], spline["knots"], False,
                                   spline["degree"], spline["weights"])
    return curve


def branch_geometry(chain, tol):
    """The Part geometry of one branch."""
    shape = recognise(chain, 0.5 * tol)
    return bspline_geometry(chain.to_bspline()) if shape is None else curve_geometry(shape)


def curve_geometry(shape):
    """The Part geometry of a ``primitives.Line``, ``primitives.Arc`` or ``SpanChain``."""
    kind = getattr(shape, "kind", None)
    if kind == "line":
        return Part.LineSegment(_vec(shape.start), _vec(shape.end))
    if kind == "arc":
        circle = Part.Circle(_vec(shape.centre), _Z, shape.radius)
        return circle if shape.full else Part.ArcOfCircle(circle, shape.a0, shape.a1)
    return bspline_geometry(shape.to_bspline())


def offset_geometries(result, tol):
    """The Part geometries of a trimmed offset (``core.offsets.trim.OffsetResult``): each
    part's lines, arcs and chains on the true offset (``core.curves.offset_curves``)."""
    return [curve_geometry(s) for parts in offset_curves(result.chains, result.distance, tol)
            for shapes in parts for s in shapes]


def component_geometries(component, tol):
    """Part geometries of one section component's branches (in order), or None when the
    component has no chains (an edge lying in the plane: its points are fitted instead)."""
    if component.kind == "point" or not component.branches:
        return None
    return [branch_geometry(b, tol) for b in component.branches]
