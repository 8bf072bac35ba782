"""Small loops near a tangent plane through the document side (issue 12): the paraboloid
bump ``z = 1 - x^2 - y^2`` as a trimmed ``Part`` face (so the face's edges trim it), cut at
``z = 1 - r^2`` with ``r`` a few tolerances, is one closed curve, checked by OCC
(``distToShape`` to the face) and against the closed-form circle of radius ``r``; the
sketch ``make_section`` writes holds one closed geometry."""
import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.app import make_section, owned_sketches
from freecad_cagd.app.section_compute import compute_sections, default_tolerance


def bump_face():
    xs, sq = [-1.0, 0.0, 1.0], [1.0, -1.0, 1.0]
    poles = [[FreeCAD.Vector(xs[i], xs[j], 1.0 - sq[i] - sq[j]) for j in range(3)] for i in range(3)]
    surface = Part.BSplineSurface()
    surface.buildFromPolesMultsKnots(poles, [3, 3], [3, 3], [0, 1], [0, 1], False, False, 2, 2)
    return surface.toShape()


@pytest.mark.parametrize("times", [2, 10, 100])
def test_small_loop_is_one_closed_curve_on_the_face(times):
    face = bump_face()
    tol = default_tolerance([face])
    r = times * tol / 2
    (sec,) = compute_sections(face, (0, 0, 1), [1.0 - r * r])
    assert [c.kind for c in sec.components] == ["closed"], sec.messages
    pts = sec.components[0].points
    assert np.abs(np.hypot(pts[:, 0], pts[:, 1]) - r).max() <= tol
    for p in pts[:: max(1, len(pts) // 10)]:
        assert Part.Vertex(FreeCAD.Vector(*p)).distToShape(face)[0] <= tol


def test_sketch_of_a_small_loop_is_one_closed_geometry(doc):
    obj = doc.addObject("Part::Feature", "Bump")
    obj.Shape = bump_face()
    tol = default_tolerance([obj.Shape])
    r = 10 * tol / 2
    feature = make_section(obj, (0, 0, 1), levels=[1.0 - r * r], doc=doc)
    (sketch,) = owned_sketches(feature)
    assert sketch.GeometryCount == 1
    (wire,) = sketch.Shape.Wires
    assert wire.isClosed()
    assert abs(wire.Length - 2 * np.pi * r) <= 2 * np.pi * tol
