"""Sections where marching methods fail or the geometry is special, with closed-form truths.

* bump z = 4 s(1-s) t(1-t) (biquadratic Bezier, x = 10 s, y = 10 t): the plane z = 1/4
  touches it at (5, 5, 1/4) only; Shape.slice returns nothing there;
* saddle z = (s-1/2)^2 - (t-1/2)^2: z = 0 is two lines crossing at (5, 5, 0);
* planes containing a face edge (the bump's whole boundary lies in z = 0) or an
  interior patch boundary (x linear in u, knots at 1/3, 2/3: the plane x = 10/3);
* a plane missing the shape; trimmed faces (a hole, and the same face through a
  STEP file): nothing outside the face.
"""
import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.app.section_compute import compute_sections
from freecad_cagd.core.errors import InputError
from section_cases import bspline_face


def bump_face():
    return bspline_face([[(5.0 * i, 5.0 * j, 1.0 if i == j == 1 else 0.0) for j in range(3)] for i in range(3)],
                        None, 2, 2, [0.0, 1.0], [0.0, 1.0])


def saddle_face():
    a = [0.25, -0.25, 0.25]
    return bspline_face([[(5.0 * i, 5.0 * j, a[i] - a[j]) for j in range(3)] for i in range(3)],
                        None, 2, 2, [0.0, 1.0], [0.0, 1.0])


def test_tangent_plane_at_the_maximum_gives_one_isolated_point():
    face = bump_face()
    sec = compute_sections(face, (0, 0, 1), [0.25])[0]
    assert [c.kind for c in sec.components] == ["point"]
    assert np.allclose(sec.components[0].points[0], (5.0, 5.0, 0.25), atol=1e-12)
    assert sec.singular_points == []
    assert face.slice(FreeCAD.Vector(0, 0, 1), 0.25) == []  # what marching gives
    below = compute_sections(face, (0, 0, 1), [0.25 - 1e-4])[0]  # a small loop just below
    assert [c.kind for c in below.components] == ["closed"]
    radius = np.linalg.norm(below.components[0].points[:, :2] - (5, 5), axis=1)
    # 4 s(1-s) t(1-t) = 1/4 - e  ~  (1/4) - (s-1/2)^2 - (t-1/2)^2 near the top: radius 10 sqrt(e)
    assert np.allclose(radius, 10 * np.sqrt(1e-4), rtol=2e-2)


def test_plane_through_a_saddle_gives_four_branches_at_one_singular_point():
    sec = compute_sections(saddle_face(), (0, 0, 1), [0.0])[0]
    assert len(sec.singular_points) == 1
    assert np.allclose(sec.singular_points[0], (5.0, 5.0, 0.0), atol=1e-9)
    assert [c.kind for c in sec.components] == ["open"] * 4
    ends = []
    for c in sec.components:
        a, b = c.points[0], c.points[-1]
        centre, corner = (a, b) if np.linalg.norm(a[:2] - 5) < 1e-9 else (b, a)
        assert np.allclose(centre, (5, 5, 0), atol=1e-9)
        ends.append(tuple(np.round(corner[:2], 9)))
        # the branches are the diagonals |x - 5| = |y - 5|
        assert np.allclose(np.abs(c.points[:, 0] - 5), np.abs(c.points[:, 1] - 5), atol=1e-6)
    assert sorted(ends) == [(0, 0), (0, 10), (10, 0), (10, 10)]


def test_plane_containing_the_face_boundary():
    sec = compute_sections(bump_face(), (0, 0, 1), [0.0])[0]
    assert [c.kind for c in sec.components] == ["closed"]
    pts = sec.components[0].points
    on_edge = np.minimum(np.minimum(np.abs(pts[:, 0]), np.abs(pts[:, 0] - 10)),
                         np.minimum(np.abs(pts[:, 1]), np.abs(pts[:, 1] - 10)))
    assert np.max(on_edge) < 1e-12 and np.max(np.abs(pts[:, 2])) < 1e-12
    assert sec.components[0].length == pytest.approx(40.0, rel=1e-9)


def test_plane_containing_an_interior_patch_boundary_gives_it_once():
    poles = [[(10.0 * i / 3, 5.0 * j, float(np.sin(i + j))) for j in range(3)] for i in range(4)]
    face = bspline_face(poles, None, 1, 2, [0.0, 1 / 3, 2 / 3, 1.0], [0.0, 1.0])
    sec = compute_sections(face, (1, 0, 0), [10.0 / 3])[0]
    assert [c.kind for c in sec.components] == ["open"]
    pts = sec.components[0].points
    assert np.max(np.abs(pts[:, 0] - 10 / 3)) < 1e-12
    assert sorted([pts[0][1], pts[-1][1]]) == pytest.approx([0.0, 10.0])
    assert np.all(np.diff(pts[:, 1]) > 0) or np.all(np.diff(pts[:, 1]) < 0)  # no doubling back
    assert len(face.slice(FreeCAD.Vector(1, 0, 0), 10.0 / 3)) == 1


def test_plane_missing_the_shape_is_a_message_not_an_error():
    sec = compute_sections(bump_face(), (0, 0, 1), [3.0])[0]
    assert sec.components == [] and sec.singular_points == []
    assert sec.messages == ["plane misses the shape"]
    assert sec.to_dict()["counts"]["curves"] == 0


def _holed_face():
    poles = [[(2.5 * i, 2.5 * j, 0.5 * np.sin(i) * np.cos(j)) for j in range(5)] for i in range(5)]
    face = bspline_face(poles, None, 3, 3, [0.0, 0.5, 1.0], [0.0, 0.5, 1.0])
    return face.cut(Part.makeCylinder(2.0, 20.0, FreeCAD.Vector(5, 5, -10))).Faces[0]


def _assert_outside_hole_and_on_face(face, sections, tol):
    for sec in sections:
        for c in sec.components:
            r = np.hypot(c.points[:, 0] - 5, c.points[:, 1] - 5)
            assert r.min() >= 2.0 - tol
            for p in c.points[::25].tolist() + [c.points[0].tolist(), c.points[-1].tolist()]:
                assert Part.Vertex(FreeCAD.Vector(*p)).distToShape(face)[0] <= tol


def test_trimmed_face_with_a_hole_and_through_step(tmp_path):
    from freecad_cagd.app.section_compute import default_tolerance
    from freecad_cagd.app.sources import load_shape
    face = _holed_face()
    assert len(face.Wires) == 2
    tol = default_tolerance([face])
    secs = compute_sections(face, (0, 1, 0), [5.0, 4.0, 2.0])
    assert [len(s.components) for s in secs] == [2, 2, 1]
    assert [len(face.slice(FreeCAD.Vector(0, 1, 0), d)) for d in (5.0, 4.0, 2.0)] == [2, 2, 1]
    ends = sorted(p[0] for c in secs[0].components for p in (c.points[0], c.points[-1]))
    assert ends == pytest.approx([0.0, 3.0, 7.0, 10.0], abs=2e-9)  # the edge snap stops at 1e-3 tol
    _assert_outside_hole_and_on_face(face, secs, tol)
    path = str(tmp_path / "holed.step")
    face.exportStep(path)
    shape = load_shape(path)
    secs2 = compute_sections(shape, (0, 1, 0), [5.0, 4.0])
    assert [len(s.components) for s in secs2] == [2, 2]
    _assert_outside_hole_and_on_face(shape.Faces[0], secs2, tol)


@pytest.mark.parametrize("kwargs,text", [
    ({"normal": (0, 0, 0)}, "zero vector"),
    ({"offsets": [float("nan")]}, "finite"),
    ({"offsets": [float("inf")]}, "finite"),
    ({"offsets": []}, "no plane levels"),
    ({"tol": 0.0}, "> 0"),
    ({"tol": -1.0}, "> 0"),
    ({"method": "magic"}, "unknown section method"),
])
def test_bad_input_is_a_clear_input_error(kwargs, text):
    args = {"normal": (0, 0, 1), "offsets": [0.1]}
    args.update(kwargs)
    with pytest.raises(InputError, match=text):
        compute_sections(bump_face(), **args)


def test_no_faces_is_an_input_error():
    with pytest.raises(InputError, match="no faces"):
        compute_sections(Part.makeLine(FreeCAD.Vector(), FreeCAD.Vector(1, 0, 0)), (0, 0, 1), [0.0])


def test_progress_is_reported_and_cancel_stops():
    from freecad_cagd.app.section_compute import SectionCancelled
    seen = []
    compute_sections(bump_face(), (0, 0, 1), np.linspace(0.01, 0.2, 25),
                     progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (26, 26) and len(seen) == 26  # one face, 25 planes
    with pytest.raises(SectionCancelled):
        compute_sections(bump_face(), (0, 0, 1), np.linspace(0.01, 0.2, 25),
                         progress=lambda done, total: done < 10)


def test_wires_join_across_faces_sharing_an_edge():
    from freecad_cagd.app.samples import sample_face
    whole = sample_face("bicubic")
    surf = whole.Surface
    shell = Part.makeShell([surf.toShape(0.0, 0.5, 0.0, 1.0), surf.toShape(0.5, 1.0, 0.0, 1.0)])
    for d in (0.1, 0.3):
        two = compute_sections(shell, (0, 0, 1), [d])[0]
        one = compute_sections(whole, (0, 0, 1), [d])[0]
        assert len(two.components) == len(one.components) == len(shell.slice(FreeCAD.Vector(0, 0, 1), d))
        assert sorted(round(c.length, 6) for c in two.components) == sorted(round(c.length, 6) for c in one.components)
        for c in two.components:  # no duplicate point where the wire crosses the shared edge
            assert np.min(np.linalg.norm(np.diff(c.points, axis=0), axis=1)) > 0.0


def test_circles_close_across_the_seam_of_the_surface_of_revolution():
    from freecad_cagd.app.samples import sample_face
    face = sample_face("revolution")
    for sec in compute_sections(face, (0, 0, 1), [0.6, 1.2]):
        assert [c.kind for c in sec.components] == ["closed"]
        pts = sec.components[0].points
        r = np.hypot(pts[:, 0], pts[:, 1])
        assert np.ptp(r) < 1e-6  # a circle about the z axis
        assert sec.components[0].length == pytest.approx(2 * np.pi * r.mean(), rel=1e-6)


def test_plane_touching_a_corner_or_an_edge_only_gives_an_isolated_point():
    corner = bspline_face([[(5.0 * i, 5.0 * j, -(i + j) * 1.0) for j in range(3)] for i in range(3)],
                          None, 2, 2, [0.0, 1.0], [0.0, 1.0])
    sec = compute_sections(corner, (0, 0, 1), [0.0])[0]
    assert [c.kind for c in sec.components] == ["point"]
    assert np.allclose(sec.components[0].points[0], (0, 0, 0))
    a, b = [0.0, 2.0, 0.0], [1.0, 0.0]  # z = 4 s (1 - s) (1 - t): top on the edge t = 0 at s = 1/2
    ridge = bspline_face([[(5.0 * i, 10.0 * j, a[i] * b[j]) for j in range(2)] for i in range(3)],
                         None, 2, 1, [0.0, 1.0], [0.0, 1.0])
    sec = compute_sections(ridge, (0, 0, 1), [1.0])[0]
    assert [c.kind for c in sec.components] == ["point"]
    assert np.allclose(sec.components[0].points[0], (5.0, 0.0, 1.0), atol=1e-7)


def test_a_patch_lying_in_the_plane_is_reported():
    flat = bspline_face([[(5.0 * i, 5.0 * j, 0.0) for j in range(2)] for i in range(2)], None, 1, 1,
                        [0.0, 1.0], [0.0, 1.0])
    sec = compute_sections(flat, (0, 0, 1), [0.0])[0]
    # the region's boundary is drawn, as Shape.slice draws it (its edges lie in the plane)
    assert [c.kind for c in sec.components] == ["closed"]
    assert sec.components[0].length == pytest.approx(20.0, rel=1e-12)
    assert [w.Length for w in flat.slice(FreeCAD.Vector(0, 0, 1), 0.0)] == pytest.approx([20.0])
    assert "a patch lies in the plane (its section is a region; not drawn)" in sec.messages


@pytest.mark.parametrize("name", ["sphere", "cylinder", "box+sphere"])
def test_solids_give_closed_wires_across_their_faces(name):
    from freecad_cagd.app.section_compute import default_tolerance
    shape = {"sphere": lambda: Part.makeSphere(5),
             "cylinder": lambda: Part.makeCylinder(2, 5),
             "box+sphere": lambda: Part.makeBox(2, 3, 4).fuse(Part.makeSphere(1.5, FreeCAD.Vector(2, 3, 4)))}[name]()
    n = np.array([0.3, 0.2, 1.0]) / np.linalg.norm([0.3, 0.2, 1.0])
    tol = default_tolerance(shape.Faces)
    heights = np.array([[v.X, v.Y, v.Z] for v in shape.Vertexes] + [[0, 0, 0]]) @ n
    for d in (0.8, 1.7, 3.1, 4.5):
        wires = shape.slice(FreeCAD.Vector(*n), d)
        sec = compute_sections(shape, n, [d])[0]
        assert [c.kind for c in sec.components] == ["closed"] * len(wires), (d, heights)
        for c in sec.components:
            for p in c.points[::97]:
                assert Part.Vertex(FreeCAD.Vector(*p)).distToShape(shape)[0] <= tol


def test_small_loop_around_a_flat_minimum_is_found():
    # z = 16 ((s-1/2)^4 + (t-1/2)^4) on x = 10 s, y = 10 t: z = 1e-6 is the curve
    # (x-5)^4 + (y-5)^4 = 1e-6 * 10^4 / 16, a closed loop of "radius" 0.158 round (5, 5)
    from fractions import Fraction
    from freecad_cagd.core.poly.basis import power_to_bernstein_2d
    quartic = [[Fraction(0)] * 5 for _ in range(5)]
    for k in range(5):  # (s-1/2)^4 = sum C(4,k) s^k (-1/2)^(4-k)
        c = Fraction([1, 4, 6, 4, 1][k]) * Fraction(-1, 2) ** (4 - k) * 16
        quartic[k][0] += c
        quartic[0][k] += c
    z = power_to_bernstein_2d(quartic)
    face = bspline_face([[(2.5 * i, 2.5 * j, float(z[i][j])) for j in range(5)] for i in range(5)],
                        None, 4, 4, [0.0, 1.0], [0.0, 1.0])
    sec = compute_sections(face, (0, 0, 1), [1e-6])[0]
    assert [c.kind for c in sec.components] == ["closed"]
    pts = sec.components[0].points
    assert np.allclose((pts[:, 0] - 5) ** 4 + (pts[:, 1] - 5) ** 4, 1e-2 / 16, rtol=1e-6)


@pytest.mark.parametrize("name,d", [("bicubic", 0.3), ("bicubic", -0.2), ("revolution", 0.9)])
def test_linear_interpolation_of_the_points_is_within_the_tolerance(name, d):
    # reference: the same section with a 100 times smaller tolerance (its chords are
    # 100 times closer to the curve); every chord midpoint of ours must be within tol
    from freecad_cagd.app.samples import sample_face
    from freecad_cagd.app.section_compute import default_tolerance
    face = sample_face(name)
    tol = default_tolerance([face])
    ours = compute_sections(face, (0, 0, 1), [d])[0]
    fine = compute_sections(face, (0, 0, 1), [d], tol=tol / 100)[0]
    ref = np.vstack([c.points for c in fine.components])
    worst = 0.0
    for c in ours.components:
        for m in 0.5 * (c.points[1:] + c.points[:-1])[::20]:
            k = int(np.argmin(np.einsum("ij,ij->i", ref - m, ref - m)))
            best = np.inf
            for j in (k - 1, k):
                if 0 <= j < len(ref) - 1:
                    a, ab = ref[j], ref[j + 1] - ref[j]
                    w = min(max(float((m - a) @ ab / (ab @ ab)), 0.0), 1.0)
                    best = min(best, float(np.linalg.norm(a + w * ab - m)))
            worst = max(worst, best)
    assert worst <= tol
