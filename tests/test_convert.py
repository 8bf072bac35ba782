"""Conversion between Part geometry and the kernel: round trips, periodic input, faces of every
elementary type through toNurbs() with their trimming loops, and contains() against OpenCASCADE."""
import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.app import curve_from_part, curve_to_part, face_data, surface_from_part, surface_to_part
from freecad_cagd.app.convert import signed_area
from freecad_cagd.app.samples import sample_face
from freecad_cagd.core import BSplineCurve, BSplineSurface, InputError

from test_kernel_curves import CASES as CURVES, assert_rel_close
from test_kernel_surfaces import CASES as SURFACES, random_params

V = FreeCAD.Vector


@pytest.mark.parametrize("index", range(0, len(SURFACES), 5))
def test_surface_round_trip(index):
    surface = SURFACES[index]
    part = surface_to_part(surface)
    assert isinstance(part, Part.BSplineSurface)
    assert (part.UDegree, part.VDegree) == surface.degree
    us, vs = random_params(surface, np.random.default_rng(index), 10)
    assert_rel_close(surface.evaluate(us, vs), [tuple(part.value(u, v)) for u, v in zip(us, vs)])
    back = surface_from_part(part)
    assert back.degree == surface.degree and back.is_rational == surface.is_rational
    np.testing.assert_array_equal(back.knots_u, surface.knots_u)
    np.testing.assert_array_equal(back.knots_v, surface.knots_v)
    np.testing.assert_allclose(back.Pw, surface.Pw, rtol=1e-15, atol=1e-15)


@pytest.mark.parametrize("index", range(0, len(CURVES), 5))
def test_curve_round_trip(index):
    curve = CURVES[index]
    part = curve_to_part(curve)
    assert isinstance(part, Part.BSplineCurve) and part.Degree == curve.degree
    us = np.random.default_rng(index).uniform(*curve.domain, 10)
    assert_rel_close(curve.evaluate(us), [tuple(part.value(u)) for u in us])
    back = curve_from_part(part)
    np.testing.assert_array_equal(back.knots, curve.knots)
    np.testing.assert_allclose(back.Pw, curve.Pw, rtol=1e-15, atol=1e-15)


def test_planar_curve_round_trip():
    rng = np.random.default_rng(5)
    curve = BSplineCurve(3, [0, 0, 0, 0, 0.3, 0.3, 1, 1, 1, 1], rng.uniform(-1, 1, (6, 2)), rng.uniform(0.5, 2, 6))
    part = curve_to_part(curve)
    assert isinstance(part, Part.Geom2d.BSplineCurve2d)
    for u in rng.uniform(0, 1, 10):
        q = part.value(u)
        assert_rel_close(curve.evaluate(u), (q.x, q.y))
    np.testing.assert_allclose(curve_from_part(part).Pw, curve.Pw, rtol=1e-15, atol=1e-15)


def test_periodic_curve_and_other_curves():
    rng = np.random.default_rng(11)
    angles = np.sort(rng.uniform(0, 2 * np.pi, 7))
    points = [V(np.cos(a) * (2 + np.sin(3 * a)), np.sin(a), 0.3 * np.cos(2 * a)) for a in angles]
    periodic = Part.BSplineCurve()
    periodic.interpolate(points, PeriodicFlag=True)
    assert periodic.isPeriodic()
    circle = Part.Circle(V(1, 2, 3), V(0, 0, 1), 2.0)
    edge = Part.makeCircle(1.5, V(), V(1, 1, 0), 30, 200)
    # OCC's NURBS of a circle or arc is the exact rational conic, parametrised differently
    # from the angle: compare with OCC's own (shape-level) conversion, and check the points lie
    # on the circle
    for part, ref in [(periodic, periodic), (circle, Part.Edge(circle).toNurbs().Edges[0].Curve),
                      (edge, edge.toNurbs().Edges[0].Curve)]:
        curve = curve_from_part(part)
        a, b = ref.FirstParameter, ref.LastParameter
        assert curve.domain == pytest.approx((a, b), abs=1e-12)
        for u in np.linspace(a, b, 23):
            assert_rel_close(curve.evaluate(u), tuple(ref.value(u)))
            assert_rel_close(curve.derivatives(u, 1)[1], tuple(ref.getD1(u)[1]), 1e-9)
    points = curve_from_part(circle).evaluate(np.linspace(*curve_from_part(circle).domain, 50))
    np.testing.assert_allclose(np.linalg.norm(points - [1, 2, 3], axis=1), 2.0, rtol=1e-13)
    assert curve_from_part(circle).is_rational
    with pytest.raises(InputError):
        curve_from_part(Part.Line(V(), V(1, 0, 0)))   # unbounded


def test_conics_in_tilted_planes_stay_in_their_plane():
    """FreeCAD 0.20.2's ``Part.Circle.toNurbs()`` puts every circle in the XY plane; ours
    keeps circles and ellipses in their own (tilted) plane: checked against OCC's values
    (the conic itself: the points lie on it; its end points) and the closed forms."""
    rng = np.random.default_rng(5)
    rot = FreeCAD.Rotation(V(1, 2, 0.5), 37)
    circle = Part.Circle(V(1, -2, 3), rot.multVec(V(0, 0, 1)), 2.5)
    ellipse = Part.Ellipse(V(0, 0, 0), 4.0, 1.5)
    ellipse.rotate(FreeCAD.Placement(V(), rot))
    ellipse.translate(V(-1, 0.5, 2))
    for conic, (a, b) in [(circle, (0.3, 4.0)), (ellipse, (-1.0, 2.2)), (circle, (0.0, 2 * np.pi))]:
        edge = Part.Edge(conic, a, b)
        curve = curve_from_part(edge)
        whole = curve_from_part(conic) if (a, b) == (0.0, 2 * np.pi) else curve
        ts = np.sort(rng.uniform(*curve.domain, 25))
        pts = curve.evaluate(ts)
        for p in pts:
            assert edge.distToShape(Part.Vertex(V(*p)))[0] < 1e-12
        axis = np.array(conic.Axis)
        centre = np.array(conic.Center)
        np.testing.assert_allclose((pts - centre) @ axis, 0.0, atol=1e-12)     # in the conic's plane
        if conic is circle:
            np.testing.assert_allclose(np.linalg.norm(pts - centre, axis=1), 2.5, rtol=1e-13)
        else:  # |P - F1| + |P - F2| = 2 a
            f1, f2 = np.array(conic.Focus1), np.array(conic.Focus2)
            np.testing.assert_allclose(np.linalg.norm(pts - f1, axis=1) + np.linalg.norm(pts - f2, axis=1),
                                       8.0, rtol=1e-13)
        ends = curve.evaluate(np.array(curve.domain))
        np.testing.assert_allclose(ends[0], tuple(conic.value(a)), atol=1e-12)
        np.testing.assert_allclose(ends[1], tuple(conic.value(b)), atol=1e-12)
        np.testing.assert_allclose(whole.evaluate(np.array(whole.domain)), ends, atol=1e-12)
    assert abs(circle.toNurbs().value(1.0).z - 3.0) < 1e-12   # the FreeCAD behaviour worked around


def test_periodic_and_multiple_knot_surfaces():
    cylinder = Part.makeCylinder(2, 5).Faces[0].toNurbs().Faces[0].Surface
    assert cylinder.isUPeriodic()
    surface = surface_from_part(cylinder)
    assert isinstance(surface, BSplineSurface) and surface.is_rational
    assert surface.domain[0] == pytest.approx((0.0, 2 * np.pi))
    us, vs = random_params(surface, np.random.default_rng(3), 30)
    assert_rel_close(surface.evaluate(us, vs), [tuple(cylinder.value(u, v)) for u, v in zip(us, vs)])
    D = surface.derivatives(us, vs, 2)
    for j, (u, v) in enumerate(zip(us, vs)):
        for k, l in [(1, 0), (0, 1), (2, 0), (1, 1)]:
            assert_rel_close(D[k, l, j], tuple(cylinder.getDN(u, v, k, l)))
    # a periodic surface interpolated through points (non-uniform, not from toNurbs)
    grid = [[V(np.cos(a) * (3 + z), np.sin(a) * (3 - z), z * z) for z in (0, 0.5, 1.5, 2)]
            for a in np.linspace(0, 2 * np.pi, 9)[:-1]]
    part = Part.BSplineSurface()
    part.interpolate(grid)
    if not part.isUPeriodic():
        part.setUPeriodic()
    surface = surface_from_part(part)
    us, vs = random_params(surface, np.random.default_rng(4), 30)
    assert_rel_close(surface.evaluate(us, vs), [tuple(part.value(u, v)) for u, v in zip(us, vs)])
    bezier = Part.BezierSurface()
    assert surface_from_part(bezier).degree == (bezier.UDegree, bezier.VDegree)
    with pytest.raises(InputError):
        surface_from_part(Part.Plane())                      # unbounded


def _extrusion_face():
    profile = Part.BSplineCurve()
    profile.interpolate([V(0, 0, 0), V(1, 0.5, 0), V(2, -0.3, 0), V(3, 0.2, 0)])
    return Part.Edge(profile).extrude(V(0.2, 0.1, 2)).Faces[0]


def _revolution_face():
    profile = Part.BSplineCurve()
    profile.interpolate([V(1, 0, 0), V(1.5, 0, 1), V(1.2, 0, 2), V(2, 0, 3)])
    return Part.Edge(profile).revolve(V(), V(0, 0, 1), 360).Faces[0]


ELEMENTARY = {
    "plane": lambda: Part.makePlane(3, 2, V(1, 1, 0), V(0, 1, 1)),
    "cylinder": lambda: Part.makeCylinder(2, 5).Faces[0],
    "cone": lambda: Part.makeCone(2, 1, 3).Faces[0],
    "sphere": lambda: Part.makeSphere(3).Faces[0],
    "sphere_zone": lambda: Part.makeSphere(3, V(), V(0, 0, 1), -30, 60, 200).Faces[0],
    "torus": lambda: Part.makeTorus(5, 1).Faces[0],
    "revolution": _revolution_face,
    "extrusion": _extrusion_face,
    "sample_revolution": lambda: sample_face("revolution"),
    "sample_die": lambda: sample_face("die"),
}


def _distance_to_loops(loops, u, v):
    """Distance of each point to the nearest loop polyline vertex/segment (sampled)."""
    pts = np.c_[u, v]
    best = np.full(len(pts), np.inf)
    for loop in loops:
        a, b = loop[:-1], loop[1:]
        ab = b - a
        t = np.clip(np.einsum("kpd,pd->kp", pts[:, None, :] - a[None], ab) / np.maximum(
            np.einsum("pd,pd->p", ab, ab), 1e-300), 0, 1)
        proj = a[None] + t[..., None] * ab[None]
        best = np.minimum(best, np.linalg.norm(pts[:, None, :] - proj, axis=2).min(axis=1))
    return best


def _check_face(face, natural, n_loops, rng):
    data = face_data(face)
    assert isinstance(data.surface, BSplineSurface)
    assert data.is_natural is natural
    assert len(data.loops) == n_loops
    nurbs = data.nurbs_face
    (u0, u1), (v0, v1) = data.surface.domain
    # the kernel surface is the NURBS face's surface
    us, vs = rng.uniform(u0, u1, 40), rng.uniform(v0, v1, 40)
    assert_rel_close(data.surface.evaluate(us, vs), [tuple(nurbs.Surface.value(u, v)) for u, v in zip(us, vs)])
    # loops: closed, outer counter-clockwise, holes clockwise, their points on the face's edges
    boundary = Part.Compound(nurbs.Edges)
    size = max(face.BoundBox.DiagonalLength, 1.0)
    for i, loop in enumerate(data.loops):
        assert loop.shape[1] == 2 and len(loop) >= 4
        np.testing.assert_allclose(loop[0], loop[-1], atol=1e-9)
        assert (signed_area(loop) > 0) == (i == 0)
        for u, v in loop[rng.choice(len(loop), min(8, len(loop)), replace=False)]:
            dist = Part.Vertex(V(*data.surface.evaluate(u, v))).distToShape(boundary)[0]
            assert dist < 1e-6 * size
    # contains() against OpenCASCADE's own domain test, away from the (sampled) boundary
    us, vs = rng.uniform(u0, u1, 400), rng.uniform(v0, v1, 400)
    far = _distance_to_loops(data.loops, us, vs) > 1e-3 * max(u1 - u0, v1 - v0)
    ours = data.contains(us, vs)
    occ = np.array([nurbs.isPartOfDomain(u, v) for u, v in zip(us, vs)])
    assert np.array_equal(ours[far], occ[far])
    assert data.contains(float(us[0]), float(vs[0])) in (True, False)
    return data, us[far], vs[far], ours[far]


@pytest.mark.parametrize("name", sorted(ELEMENTARY))
def test_elementary_faces_through_to_nurbs(name):
    face = ELEMENTARY[name]()
    data, _, _, inside = _check_face(face, True, 1, np.random.default_rng(len(name)))
    assert inside.all()
    (u0, u1), (v0, v1) = data.surface.domain
    assert abs(signed_area(data.loops[0]) - (u1 - u0) * (v1 - v0)) < 1e-9 * (u1 - u0) * (v1 - v0)


def test_disc_from_circle_wire():
    face = Part.Face(Part.Plane(), Part.Wire(Part.makeCircle(1.0, V(0.2, -0.1, 0))))
    data, us, vs, inside = _check_face(face, False, 1, np.random.default_rng(1))
    assert inside.any() and not inside.all()
    assert signed_area(data.loops[0]) == pytest.approx(np.pi, rel=1e-3)
    assert np.array_equal(inside, np.hypot(us - 0.2, vs + 0.1) < 1.0)
    # the loop is within its chord tolerance (1e-6 of the domain size 2) of the circle, and not much finer
    loop = data.loops[0]
    mids = 0.5 * (loop[1:] + loop[:-1])
    assert np.max(np.abs(np.hypot(mids[:, 0] - 0.2, mids[:, 1] + 0.1) - 1.0)) <= 2e-6
    assert len(loop) < 5000
    coarse = face_data(face, loop_tol=1e-3).loops[0]
    assert len(coarse) < len(loop) / 10


def test_plane_with_hole():
    face = Part.makePlane(4, 3).cut(Part.makeCylinder(0.7, 4, V(2, 1.5, -2))).Faces[0]
    data, us, vs, inside = _check_face(face, False, 2, np.random.default_rng(2))
    # on a plane the parameter area is the real area
    assert signed_area(data.loops[0]) + signed_area(data.loops[1]) == pytest.approx(face.Area, rel=1e-4)
    assert not data.contains(*_plane_params(face, V(2, 1.5, 0)))


def _plane_params(face, point):
    return face.Surface.parameter(point)


def test_bspline_face_cut_by_cylinder():
    """The bicubic sample face pierced by a vertical cylinder: an outer loop and a hole."""
    bicubic = sample_face("bicubic")
    centre = bicubic.Surface.value(0.5, 0.5)
    face = bicubic.cut(Part.makeCylinder(0.3, 200, V(centre.x, centre.y, -100))).Faces[0]
    data, us, vs, inside = _check_face(face, False, 2, np.random.default_rng(3))
    assert not data.contains(0.5, 0.5) and data.contains(0.02, 0.98)
    # contains() against Face.isInside on the 3D points
    pts = data.surface.evaluate(us, vs)
    occ = np.array([face.isInside(V(*p), 1e-7, True) for p in pts])
    assert np.array_equal(inside, occ)


def test_face_data_rejects_non_faces():
    with pytest.raises(InputError, match="Part.Face"):
        face_data(Part.makeBox(1, 1, 1))
