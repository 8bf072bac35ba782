"""Where a family of planes crosses a B-rep's edges (``app.brep.EdgeCrossings``), against OCC.

The crossings of all levels are solved together (``prefetch``: one batch of Bernstein rows
per Bezier span); every crossing must be a point OCC's own ``Edge.section`` with the plane
finds, and none of OCC's may be missing.
"""
import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.app.brep import BRepIndex, EdgeCrossings

V = FreeCAD.Vector


def _wavy_face():
    """A bicubic B-spline face whose four boundary edges are wavy (polynomial B-splines)."""
    rng = np.random.default_rng(7)
    surf = Part.BSplineSurface()
    n = 6
    poles = [[V(i * 10.0, j * 10.0, float(rng.uniform(-6, 6))) for j in range(n)] for i in range(n)]
    knots = [0.0, 1.0, 2.0, 3.0]
    surf.buildFromPolesMultsKnots(poles, [4, 1, 1, 4], [4, 1, 1, 4], knots, knots, False, False, 3, 3)
    return surf.toShape()


def _rational_face():
    """A quarter of a cylinder as a NURBS face: two of its edges are rational arcs."""
    cyl = Part.makeCylinder(8.0, 20.0, V(), V(0, 0, 1), 90.0)
    face = [f for f in cyl.Faces if isinstance(f.Surface, Part.Cylinder)][0]
    return face.toNurbs().Faces[0]


def _occ_points(edge, normal, d):
    size = 10.0 * edge.BoundBox.DiagonalLength + 100.0
    n = V(*normal)
    plane = Part.makePlane(2 * size, 2 * size, V(), n)
    plane.translate(n * d - plane.CenterOfMass)
    return [np.array([p.X, p.Y, p.Z]) for p in edge.section(plane).Vertexes]


@pytest.mark.parametrize("make, normal", [(_wavy_face, (0.3, 0.2, 0.93)), (_wavy_face, (1.0, 0.0, 0.0)),
                                          (_rational_face, (0.0, 0.6, 0.8))])
def test_crossings_of_many_levels_are_occs_points(make, normal):
    face = make()
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    heights = np.array([[v.X, v.Y, v.Z] for v in face.Vertexes]) @ n
    box = face.BoundBox
    corners = np.array([[x, y, z] for x in (box.XMin, box.XMax) for y in (box.YMin, box.YMax)
                        for z in (box.ZMin, box.ZMax)]) @ n
    levels = [float(d) for d in np.linspace(corners.min(), corners.max(), 41)[1:-1]
              if np.min(np.abs(heights - d)) > 1e-3]  # no level through a vertex: edge crossings only
    index = BRepIndex([face])
    tol = 1e-7 * box.DiagonalLength
    crossings = EdgeCrossings(index, n, tol)
    crossings.prefetch(levels)
    found = 0
    for k, edge in enumerate(index.edges):
        for d in levels:
            ours, in_plane = crossings.at(k, d)
            assert not in_plane
            occ = _occ_points(edge, n, d)
            assert len(ours) == len(occ), (k, d)
            for c in ours:
                assert abs(c.point @ n - d) <= 1e-9 * box.DiagonalLength
                assert min(np.linalg.norm(c.point - p) for p in occ) <= 1e-6 * box.DiagonalLength
            found += len(ours)
    assert found > len(levels)  # the test crossed edges at all
