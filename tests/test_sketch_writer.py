"""app/sketch_writer.py against closed forms: fitted curves within tol of the true curve,
lines/arcs/circles recognised, Block constraints, recompute, save and reopen."""
import math

import numpy as np
import pytest

import FreeCAD
import Part  # noqa: F401
import Sketcher  # noqa: F401

from freecad_cagd.app.sketch_writer import (fill_sketch, fit_curve_2d, from_sketch_coords,
                                            plane_placement, to_sketch_coords)
from freecad_cagd.core.errors import InputError


def _samples(geo, n=4001):
    a, b = geo.FirstParameter, geo.LastParameter
    return np.array([[p.x, p.y, p.z] for p in (geo.value(t) for t in np.linspace(a, b, n))])


def test_line_recognised():
    t = np.linspace(0.0, 1.0, 37)
    geo = fit_curve_2d(np.c_[1 + 3 * t, -2 + t], 1e-9)
    assert isinstance(geo, Part.LineSegment)
    assert (geo.StartPoint - FreeCAD.Vector(1, -2, 0)).Length < 1e-12
    assert (geo.EndPoint - FreeCAD.Vector(4, -1, 0)).Length < 1e-12


@pytest.mark.parametrize("reverse", [False, True])
def test_arc_recognised(reverse):
    a = np.linspace(0.3, 2.5, 200)
    if reverse:
        a = a[::-1]
    geo = fit_curve_2d(np.c_[1 + 2 * np.cos(a), -1 + 2 * np.sin(a)], 1e-9)
    assert isinstance(geo, Part.ArcOfCircle)
    assert abs(geo.Radius - 2) < 1e-9
    assert (geo.Center - FreeCAD.Vector(1, -1, 0)).Length < 1e-9
    ends = {tuple(np.round([p.x, p.y], 9)) for p in (geo.StartPoint, geo.EndPoint)}
    assert ends == {tuple(np.round([1 + 2 * math.cos(x), -1 + 2 * math.sin(x)], 9)) for x in (0.3, 2.5)}


def test_closed_circle_recognised_and_not_mistaken():
    a = np.linspace(0, 2 * math.pi, 300)[:-1]
    geo = fit_curve_2d(np.c_[0.5 + 3 * np.cos(a), 3 * np.sin(a)], 1e-9, closed=True)
    assert isinstance(geo, Part.Circle) and abs(geo.Radius - 3) < 1e-9
    # an ellipse this close to a circle is still no circle at tol 1e-9
    geo = fit_curve_2d(np.c_[3 * np.cos(a), (3 + 1e-6) * np.sin(a)], 1e-9, closed=True)
    assert isinstance(geo, Part.BSplineCurve)


def test_bspline_within_tol_of_dense_truth():
    tol = 1e-6
    x = np.linspace(-1.0, 1.0, 2000)
    geo = fit_curve_2d(np.c_[x, x ** 3 - x], tol)
    assert isinstance(geo, Part.BSplineCurve)
    s = _samples(geo)
    # distance to the graph y = x^3 - x, to first order |y - g(x)| / sqrt(1 + g'(x)^2)
    dist = np.abs(s[:, 1] - (s[:, 0] ** 3 - s[:, 0])) / np.sqrt(1 + (3 * s[:, 0] ** 2 - 1) ** 2)
    assert dist.max() <= tol
    assert np.abs(s[:, 2]).max() == 0.0
    assert (geo.StartPoint - FreeCAD.Vector(-1, 0, 0)).Length <= tol
    assert (geo.EndPoint - FreeCAD.Vector(1, 0, 0)).Length <= tol


def test_closed_bspline_within_tol_of_ellipse():
    tol = 1e-6
    a = np.linspace(0, 2 * math.pi, 3000)
    geo = fit_curve_2d(np.c_[2 * np.cos(a), np.sin(a)], tol, closed=True)
    assert isinstance(geo, Part.BSplineCurve) and geo.isClosed()
    s = _samples(geo)
    f = (s[:, 0] / 2) ** 2 + s[:, 1] ** 2 - 1
    grad = np.hypot(s[:, 0] / 2, 2 * s[:, 1])
    assert np.abs(f / grad).max() <= tol


def test_bad_input():
    with pytest.raises(InputError):
        fit_curve_2d([[0, 0]], 1e-6)
    with pytest.raises(InputError):
        fit_curve_2d([[0, 0], [1, 1]], 0.0)
    with pytest.raises(InputError):
        plane_placement((0, 0, 0), 1.0)


def test_plane_placement_and_coordinates():
    assert plane_placement((0, 0, 1), 0.0).isIdentity()
    for normal, offset in [((1, 2, 3), 4.0), ((0, -1, 0), -2.5), ((1, 1e-9, 0), 1.0)]:
        pl = plane_placement(normal, offset)
        n = np.array(normal, float) / np.linalg.norm(normal)
        z = pl.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
        assert np.allclose([z.x, z.y, z.z], n, atol=1e-12)
        uv = np.array([[1.0, 2.0], [-3.0, 0.5], [0.0, 0.0]])
        p3 = from_sketch_coords(pl, uv)
        assert np.allclose(p3 @ n, offset, atol=1e-12)
        assert np.allclose(to_sketch_coords(pl, p3), uv, atol=1e-12)
        # the same as FreeCAD's own placement of sketch points
        q = pl.multVec(FreeCAD.Vector(1.0, 2.0, 0.0))
        assert np.allclose([q.x, q.y, q.z], p3[0], atol=1e-12)


def test_fill_sketch_block_recompute_save_reopen(tmp_path):
    doc = FreeCAD.newDocument("SketchWriterTest")
    sketch = doc.addObject("Sketcher::SketchObject", "Generated")
    sketch.Placement = plane_placement((0, 1, 1), 2.0)
    t = np.linspace(0, 1, 50)
    a = np.linspace(0, 2 * math.pi, 500)
    x = np.linspace(0, 2, 800)
    polylines = [(np.c_[t, t], False),
                 (np.c_[5 + np.cos(a), np.sin(a)], True),
                 (np.c_[x, np.sin(x) + 3], False)]
    out = fill_sketch(sketch, polylines, points=[(7.0, 7.0), (-1.0, 2.0)], tol=1e-6)
    assert out == {"curves": [0, 1, 2], "points": [3, 4]}
    doc.recompute()
    assert sketch.isValid()
    assert [c.Type for c in sketch.Constraints] == ["Block"] * 5
    assert len(sketch.Shape.Edges) == 3
    kinds = [type(g).__name__ for g in sketch.Geometry]
    assert kinds == ["LineSegment", "Circle", "BSplineCurve", "Point", "Point"]
    # the sketch's shape lies on the plane n.x = 2
    n = np.array([0, 1, 1]) / math.sqrt(2)
    for v in sketch.Shape.Vertexes:
        assert abs(np.dot([v.X, v.Y, v.Z], n) - 2.0) < 1e-9
    # refilling replaces the geometry
    fill_sketch(sketch, polylines[:1], tol=1e-6)
    doc.recompute()
    assert len(sketch.Geometry) == 1 and len(sketch.Constraints) == 1
    fill_sketch(sketch, polylines, points=[(7.0, 7.0)], tol=1e-6)
    doc.recompute()
    path = str(tmp_path / "sketch.FCStd")
    doc.saveAs(path)
    name = doc.Name
    FreeCAD.closeDocument(name)
    reopened = FreeCAD.openDocument(path)
    try:
        sk = reopened.getObject("Generated")
        reopened.recompute()
        assert sk.isValid()
        assert len(sk.Geometry) == 4 and len(sk.Shape.Edges) == 3
        assert [c.Type for c in sk.Constraints] == ["Block"] * 4
        expected = plane_placement((0, 1, 1), 2.0).toMatrix().A
        assert np.allclose(sk.Placement.toMatrix().A, expected, atol=1e-12)
    finally:
        FreeCAD.closeDocument(reopened.Name)
