"""The real-model suite: multi-face models built with FreeCAD and small public ones.

``MODELS``: name -> builder returning a Part shape. Built ones (deterministic):
a B-spline solid fused with a box and cut by a cylinder, a box with fillets and
chamfers, a loft of B-spline sections, a sweep of a circle along a B-spline path, a
B-spline shell with holes, the filleted box through a STEP export and import, and a
compound of the elementary solids (torus, cone, sphere, cylinder). Public ones
(``tests/data``, provenance and licence in ``tests/data/README.md``): FreeCAD's own
model-refine test shapes ``filletBox``, ``spline``, ``Y_Rod_Mount`` and ``aox``, and OCCT's
sample ``screw.step``, written by Matra Datavision's EUCLID (planes, cones, tori and a
cylinder; B-spline edges; edge tolerances 3e-4).

``planes(shape, direction, count)``: ``count`` levels spread across the shape's
extent in ``direction`` (fixed offsets, avoiding the extremes).
"""
import os
import tempfile

import numpy as np

import FreeCAD
import Part

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
DIRECTIONS = ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.3, 0.5, 0.8))


def _bump_surface(size=10.0, height=2.0, n=6):
    poles = [[FreeCAD.Vector(size * i / (n - 1), size * j / (n - 1),
                             height * np.sin(np.pi * i / (n - 1)) * np.sin(np.pi * j / (n - 1)) + 3.0)
              for j in range(n)] for i in range(n)]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, [4, 1, 1, 4], [4, 1, 1, 4], [0, 1 / 3, 2 / 3, 1], [0, 1 / 3, 2 / 3, 1],
                               False, False, 3, 3)
    return s


def bspline_solid_fused():
    """A B-spline-topped block fused with a box and cut by a cylinder."""
    top = Part.Face(_bump_surface())
    block = top.extrude(FreeCAD.Vector(0, 0, -3.0))
    box = Part.makeBox(4, 4, 8, FreeCAD.Vector(7, 7, -1))
    hole = Part.makeCylinder(1.5, 12, FreeCAD.Vector(3, 4, -2))
    return block.fuse(box).cut(hole).removeSplitter()


def filleted_chamfered_box():
    """A box with a pocket, fillets on its vertical edges, chamfers on the top ones."""
    body = Part.makeBox(10, 8, 5).cut(Part.makeBox(4, 3, 3, FreeCAD.Vector(3, 2.5, 2.5)))
    vertical = [e for e in body.Edges if abs(e.Vertexes[0].Z - e.Vertexes[-1].Z) > 4.9]
    body = body.makeFillet(1.0, vertical)
    top = [e for e in body.Edges if all(abs(v.Z - 5) < 1e-9 for v in e.Vertexes)
           and isinstance(e.Curve, Part.Line) and e.Length > 5]
    return body.makeChamfer(0.5, top)


def loft():
    """A solid loft through a circle, an ellipse and a smaller circle (B-spline faces)."""
    c0 = Part.Wire(Part.makeCircle(3, FreeCAD.Vector(0, 0, 0)))
    e1 = Part.Ellipse(FreeCAD.Vector(0, 0, 4), 4, 2)
    c1 = Part.Wire(e1.toShape())
    return Part.makeLoft([c0, c1, Part.Wire(Part.makeCircle(1.5, FreeCAD.Vector(0, 0, 8)))], True, False)


def sweep():
    """A circle swept along a B-spline path."""
    path = Part.BSplineCurve()
    path.interpolate([FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(3, 1, 2), FreeCAD.Vector(6, 0, 3),
                      FreeCAD.Vector(9, -2, 3)])
    spine = Part.Wire(path.toShape())
    tangent = path.tangent(path.FirstParameter)[0]
    profile = Part.Wire(Part.makeCircle(0.8, FreeCAD.Vector(0, 0, 0), tangent))
    return spine.makePipeShell([profile], True, True)


def shell_with_holes():
    """A B-spline face with three holes (cylinders cut through it), as a shell."""
    face = Part.Face(_bump_surface(height=3.0))
    for x, y, r in ((3, 3, 1.0), (7, 4, 1.5), (4, 7.5, 0.8)):
        face = face.cut(Part.makeCylinder(r, 20, FreeCAD.Vector(x, y, -5)))
    return Part.Shell(face.Faces)


def step_round_trip():
    """The filleted and chamfered box written to STEP and read back."""
    shape = filleted_chamfered_box()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "box.step")
        shape.exportStep(path)
        back = Part.Shape()
        back.read(path)
    return back


def elementary_solids():
    """A torus, a cone, a sphere and a cylinder side by side (a compound)."""
    return Part.Compound([Part.makeTorus(3, 1), Part.makeCone(0, 2, 2, FreeCAD.Vector(9, 0, -1)),
                          Part.makeSphere(1.5, FreeCAD.Vector(0, 8, 0)),
                          Part.makeCylinder(1, 3, FreeCAD.Vector(8, 8, -1.5), FreeCAD.Vector(1, 1, 0))])


def _brep(name):
    def read():
        shape = Part.Shape()
        shape.read(os.path.join(DATA, name + ".brep"))
        return shape
    read.__doc__ = "tests/data/%s.brep" % name
    return read


def _step(name):
    def read():
        return Part.read(os.path.join(DATA, name + ".step"))
    read.__doc__ = "tests/data/%s.step" % name
    return read


MODELS = {
    "bspline_solid_fused": bspline_solid_fused,
    "filleted_chamfered_box": filleted_chamfered_box,
    "loft": loft,
    "sweep": sweep,
    "shell_with_holes": shell_with_holes,
    "step_round_trip": step_round_trip,
    "elementary_solids": elementary_solids,
    "filletBox": _brep("filletBox"),
    "spline": _brep("spline"),
    "Y_Rod_Mount": _brep("Y_Rod_Mount"),
    "aox": _brep("aox"),
    "screw": _step("screw"),
}


def planes(shape, direction, count):
    """``count`` levels across ``shape`` in ``direction``: an irrational-ish spread that
    avoids the extreme levels (fixed, no randomness)."""
    n = np.asarray(direction, float)
    n = n / np.linalg.norm(n)
    b = shape.BoundBox
    h = np.array([[x, y, z] for x in (b.XMin, b.XMax) for y in (b.YMin, b.YMax) for z in (b.ZMin, b.ZMax)]) @ n
    lo, hi = h.min(), h.max()
    return list(lo + (hi - lo) * (np.arange(1, count + 1) - 0.5 + 0.137) / (count + 0.3))


def section_sketch(doc, name, normal, level):
    """``(shape, n, sketch)``: the BREP ``tests/data/<name>`` in a ``Part::Feature`` of ``doc`` and
    the one sketch of its ``make_section`` by ``n . x = level`` (``n``: ``normal`` made a unit
    ``FreeCAD.Vector``)."""
    from freecad_cagd.app import make_section, owned_sketches
    shape = Part.Shape()
    shape.read(os.path.join(DATA, name))
    obj = doc.addObject("Part::Feature", "Model")
    obj.Shape = shape
    doc.recompute()
    n = FreeCAD.Vector(*normal).normalize()
    (sketch,) = owned_sketches(make_section(obj, (n.x, n.y, n.z), [level], doc=doc))
    return shape, n, sketch


def gaps_to(shape, sketch, distance, per_edge=24):
    """OCC's distances from ``per_edge`` points of each edge of ``sketch`` to ``shape``, minus
    ``distance`` (an offset's points against its source: 0 on the true offset)."""
    return [Part.Vertex(p).distToShape(shape)[0] - distance for e in sketch.Shape.Edges for p in e.discretize(per_edge)]
