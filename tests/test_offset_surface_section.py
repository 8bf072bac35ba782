"""Sections of offset surfaces (the ball-tool centre path), checked with OpenCASCADE distances,
and the difference from the 2D offset of the section (sphere: a closed form)."""
import math

import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.app.offset_surface_section import make_offset_surface_section, offset_surface_section
from freecad_cagd.app.ownership import owned_sketches
from freecad_cagd.app.samples import sample_face
from freecad_cagd.core.errors import InputError


def _distances(points, shape, step=10):
    return np.array([shape.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0] for p in points[::step]])


def test_sphere_ball_path_differs_from_the_2d_offset_of_the_section():
    sphere = Part.makeSphere(10.0)
    sec = offset_surface_section(sphere.Faces, (0, 0, 1), 3.0, 2.0, tol=1e-5)
    assert len(sec.components) == 1 and sec.components[0].kind == "closed"
    pts = sec.components[0].points
    r = np.hypot(pts[:, 0], pts[:, 1])
    assert np.allclose(pts[:, 2], 3.0, atol=1e-9)
    # the centre of a ball of radius 2 on a sphere of radius 10 is on the sphere of radius 12
    assert np.abs(r - math.sqrt(12.0 ** 2 - 3.0 ** 2)).max() < 1e-5
    # ... while the 2D offset of the section circle (radius sqrt(91)) has radius sqrt(91) + 2
    assert abs(math.sqrt(135.0) - (math.sqrt(91.0) + 2.0)) > 0.07
    assert sec.focal == [None]
    inner = offset_surface_section(sphere.Faces, (0, 0, 1), 3.0, 2.0, tol=1e-5, side="back")
    assert np.abs(np.hypot(*inner.components[0].points[:, :2].T) - math.sqrt(64.0 - 9.0)).max() < 1e-5
    assert abs(inner.focal[0] - 10.0) < 1e-3


def test_cylinder_across_its_axis_agrees_with_the_2d_offset():
    cyl = Part.makeCylinder(4.0, 10.0)
    side = [f for f in cyl.Faces if isinstance(f.Surface, Part.Cylinder)]
    sec = offset_surface_section(side, (0, 0, 1), 5.0, 1.5, tol=1e-6)
    pts = np.vstack([c.points for c in sec.components])
    assert np.abs(np.hypot(pts[:, 0], pts[:, 1]) - 5.5).max() < 1e-6


def test_die_offset_surface_section_is_at_distance_d_from_the_die():
    face = sample_face("die")
    sec = offset_surface_section([face], (1, 0, 0), -100.0, 5.0, tol=1e-5)
    assert len(sec.components) == 1
    pts = sec.components[0].points
    assert np.allclose(pts[:, 0], -100.0, atol=1e-7)
    dist = _distances(pts, face)
    assert np.abs(dist - 5.0).max() < 1e-5


def test_feature_and_bad_input(doc):
    obj = doc.addObject("Part::Feature", "Die")
    obj.Shape = sample_face("die")
    doc.recompute()
    before = [o.Name for o in doc.Objects]
    for bad in (0.0, -2.0, float("nan")):
        with pytest.raises(InputError):
            make_offset_surface_section(obj, (1, 0, 0), -100.0, bad)
    with pytest.raises(InputError):
        make_offset_surface_section(obj, (0, 0, 0), -100.0, 1.0)
    assert [o.Name for o in doc.Objects] == before
    feat = make_offset_surface_section(obj, (1, 0, 0), -100.0, 5.0, tol=1e-5)
    sketch = owned_sketches(feat)[0]
    assert feat.isValid() and len(sketch.Geometry) >= 1
    assert "1 curves" in feat.Report[0]
    pts = [p for e in feat.Shape.Edges for p in e.discretize(40)]
    assert np.abs(_distances([tuple(p) for p in pts], obj.Shape, step=1) - 5.0).max() < 1e-5


def test_face_by_face_distance_is_the_distance_to_all_faces():
    """The trimming's distance, found face by face in the order of the faces' bounding boxes,
    is OpenCASCADE's distance to all the faces at once: on the 126 faces of ``aox.brep``
    (planes, cylinders, fillets), at random points of its box and points 1 off its faces
    (fixed seed)."""
    import os
    from freecad_cagd.app.offset_surface_section import FaceDistance
    shape = Part.read(os.path.join(os.path.dirname(__file__), "data", "aox.brep"))
    rng = np.random.default_rng(7)
    bb = shape.BoundBox
    lo, hi = np.array([bb.XMin, bb.YMin, bb.ZMin]), np.array([bb.XMax, bb.YMax, bb.ZMax])
    points = list(lo + (hi - lo) * rng.random((15, 3)))
    for k in rng.choice(len(shape.Faces), 15, replace=False):
        face = shape.Faces[int(k)]
        u0, u1, v0, v1 = face.ParameterRange
        u, v = u0 + (u1 - u0) * rng.random(), v0 + (v1 - v0) * rng.random()
        points.append(np.array(face.valueAt(u, v)) + np.array(face.normalAt(u, v)))
    compound = Part.makeCompound(shape.Faces)
    truth = _distances(np.array(points), compound, step=1)
    assert np.abs(FaceDistance(shape.Faces)(points) - truth).max() <= 1e-12 * (1 + truth.max())


@pytest.mark.parametrize("normal", [(0.0, 0.0, 1.0), (1.0, 0.3, 0.2)])
def test_trimmed_faces_give_only_their_own_ball_centres(doc, normal):
    """``spline.brep`` has two faces on one B-spline surface, each trimmed to its half: the ball
    centres come from each face's own region only, so every point of the section is at distance
    d from the model (OpenCASCADE), and the two halves join into one of the four curves. Before, the traces of
    the whole surface were kept: points up to 0.7 farther than d, and on the plane at 0.6 of the
    height a doubled curve whose sketch could not be written."""
    import os
    shape = Part.read(os.path.join(os.path.dirname(__file__), "data", "spline.brep"))
    obj = doc.addObject("Part::Feature", "Spline")
    obj.Shape = shape
    doc.recompute()
    n = np.array(normal) / np.linalg.norm(normal)
    bb = shape.BoundBox
    heights = np.array([[x, y, z] for x in (bb.XMin, bb.XMax) for y in (bb.YMin, bb.YMax)
                        for z in (bb.ZMin, bb.ZMax)]) @ n
    d = 0.02 * bb.DiagonalLength
    feature = make_offset_surface_section(obj, tuple(n), heights.min() + 0.6 * np.ptp(heights), d, doc=doc)
    edges = feature.Shape.Edges
    assert len(edges) == 4 and feature.Report[0].endswith("4 curves (0 closed)")
    faces = Part.makeCompound(shape.Faces)
    points = [p for e in edges for p in e.discretize(60)]
    assert np.abs(_distances(np.array([[p.x, p.y, p.z] for p in points]), faces, step=1) - d).max() <= 1e-6


def test_a_closed_ball_centre_path_on_the_hammer_model(doc):
    """OCCT's ``hammer.brep`` (see ``tests/data/README.md``): its B-spline surfaces reach 0.003
    beyond their faces. At a third of its height the ball centres of the faces' own regions
    make one closed curve, every point at distance d from the model (OpenCASCADE). Before, the
    strips outside the faces were traced too: two open curves, 9.3 apart at both ends."""
    import os
    shape = Part.read(os.path.join(os.path.dirname(__file__), "data", "hammer.brep"))
    obj = doc.addObject("Part::Feature", "Hammer")
    obj.Shape = shape
    doc.recompute()
    bb = shape.BoundBox
    d = 0.02 * bb.DiagonalLength
    feature = make_offset_surface_section(obj, (0, 0, 1), bb.ZMin + 0.3 * (bb.ZMax - bb.ZMin), d, doc=doc)
    assert feature.Report[0].endswith("1 curves (1 closed)")
    (edge,) = feature.Shape.Edges
    assert edge.isClosed()
    points = np.array([[p.x, p.y, p.z] for p in edge.discretize(50)])
    assert np.abs(_distances(points, Part.makeCompound(shape.Faces), step=1) - d).max() <= 1e-8 * d
