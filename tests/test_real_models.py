"""Sections of real multi-face models (issue 11): analytic cases in closed form, and the
real-model suite against Shape.slice, with dense sampling of the faces as the judge.

Independent truths used here:
* closed forms (the cone's tangent generator, the torus's circles, node and isolated
  point, the cylinder's generator, the sphere's pole);
* ``Shape.slice`` of the model's faces (a compound: each face sliced by OCC), its edges
  grouped into chains by ``Part.sortEdges``: the numbers of closed and open curves and
  the total length;
* dense sampling of the faces: OCC's triangulation of every face (deflection 2e-3 of
  the model size) cut by the plane; every such mesh segment, away from tangency, must
  lie near one of our curves (nothing missing), and a subsample of our points must lie
  on the shape and the plane (nothing invented);
* where slice and sampling disagree, the verdict is asserted as such.
"""
import math

import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.app.section_compute import compute_sections, default_tolerance

import real_models

PLANES_PER_DIRECTION = 3


def _slice_topology(shape, n, d):
    """(closed, open, total length) of Shape.slice on the compound of ``shape``'s faces."""
    nv = FreeCAD.Vector(*n).normalize()
    edges = [e for w in Part.Compound(shape.Faces).slice(nv, d) for e in w.Edges]
    size = shape.BoundBox.DiagonalLength
    closed = 0
    groups = Part.sortEdges(edges) if edges else []
    for g in groups:
        a = g[0].Vertexes[0 if g[0].Orientation == "Forward" else -1].Point
        b = g[-1].Vertexes[-1 if g[-1].Orientation == "Forward" else 0].Point
        closed += (a - b).Length < 1e-6 * size
    return closed, len(groups) - closed, sum(e.Length for e in edges)


def _mesh_section_points(shape, n, d, deflection):
    """Midpoints of the segments where the plane cuts the faces' triangulations, skipping
    triangles within 10 degrees of the plane (tangency: a mesh is no judge there)."""
    out = []
    for face in shape.Faces:
        verts, tris = face.tessellate(deflection)
        if not tris:
            continue
        P = np.array([(v.x, v.y, v.z) for v in verts])
        T = P[np.array(tris)]
        h = T @ n - d
        cut = (h.min(axis=1) < 0) & (h.max(axis=1) > 0)
        normals = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
        norm = np.linalg.norm(normals, axis=1)
        steep = np.abs(normals @ n) < np.cos(np.radians(10)) * np.where(norm > 0, norm, 1)
        for tri, hh in zip(T[cut & steep], h[cut & steep]):
            pts = []
            for i, j in ((0, 1), (1, 2), (2, 0)):
                if (hh[i] < 0) != (hh[j] < 0):
                    w = hh[i] / (hh[i] - hh[j])
                    pts.append(tri[i] + w * (tri[j] - tri[i]))
            if len(pts) == 2:
                out.append(0.5 * (pts[0] + pts[1]))
    return np.array(out).reshape(-1, 3)


def _distance_to_curves(points, components):
    segs = [c.points for c in components if len(c.points) >= 2]
    if not segs:
        return np.full(len(points), np.inf)
    a = np.vstack([s[:-1] for s in segs])
    ab = np.vstack([s[1:] for s in segs]) - a
    L2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    out = np.empty(len(points))
    for k, p in enumerate(points):
        w = np.clip(((p - a) @ np.eye(3) * ab).sum(axis=1) / L2, 0, 1)
        out[k] = np.min(np.linalg.norm(a + w[:, None] * ab - p, axis=1))
    return out


def _check_plane(shape, n, d, tol, size):
    """Assert the section of one plane against slice and dense sampling."""
    n = np.asarray(n, float) / np.linalg.norm(n)
    sec = compute_sections(shape, n, [d])[0]
    ours = (sec.count("closed"), sec.count("open"))
    length = sum(c.length for c in sec.components)
    closed, opened, slice_length = _slice_topology(shape, n, d)
    assert ours == (closed, opened), (d, ours, (closed, opened), sec.messages)
    assert length == pytest.approx(slice_length, rel=1e-5, abs=1e-6 * size)
    # nothing invented: points on the plane and on the shape (within the model's tolerance)
    model_tol = max([tol] + [e.Tolerance for e in shape.Edges])
    for c in sec.components:
        assert np.max(np.abs(c.points @ n - d)) <= tol
        for p in c.points[:: max(1, len(c.points) // 6)]:
            assert Part.Vertex(FreeCAD.Vector(*p)).distToShape(shape)[0] <= max(tol, model_tol)
    # nothing missing: the faces' triangulation cut by the plane lies along our curves
    deflection = 2e-3 * size
    mesh = _mesh_section_points(shape, n, d, deflection)
    if len(mesh):
        mesh = mesh[:: max(1, len(mesh) // 150)]
        assert np.max(_distance_to_curves(mesh, sec.components)) <= 3 * deflection
    return sec


@pytest.fixture(scope="module", params=sorted(real_models.MODELS))
def model(request):
    shape = real_models.MODELS[request.param]()
    return request.param, shape


def test_model_sections_agree_with_slice_and_sampling(model):
    name, shape = model
    size = shape.BoundBox.DiagonalLength
    tol = default_tolerance(shape.Faces)
    for n in real_models.DIRECTIONS:
        for d in real_models.planes(shape, n, PLANES_PER_DIRECTION):
            _check_plane(shape, n, d, tol, size)


def test_shared_edges_join_closed_loops_across_faces():
    """Y_Rod_Mount at z = 4.6084: two closed loops through dozens of faces, joined by the
    shared edges' crossings (no open end, no message about gaps)."""
    shape = real_models.MODELS["Y_Rod_Mount"]()
    sec = compute_sections(shape, (0, 0, 1), [4.6084])[0]
    assert [c.kind for c in sec.components] == ["closed", "closed"]
    assert sec.open_ends == []
    assert sum(c.length for c in sec.components) == pytest.approx(_slice_topology(shape, (0, 0, 1), 4.6084)[2],
                                                                  rel=1e-6)


def test_free_edges_are_reported():
    """A lone cylinder face (no caps): its section by x = 0.5 is two generators that stop
    at the free circle edges, and the message names them."""
    face = Part.makeCylinder(1, 2).Faces[0]
    sec = compute_sections(face, (1, 0, 0), [0.5])[0]
    assert [c.kind for c in sec.components] == ["open", "open"]
    assert all(c.length == pytest.approx(2.0, abs=1e-12) for c in sec.components)
    assert any(m.startswith("open curves end at free edges") for m in sec.messages)


# -- analytic faces: exact, against slice of the faces or shell -------------------------------------

def _faces_slice(shape, n, d):
    return Part.Compound(shape.Faces).slice(FreeCAD.Vector(*n).normalize(), d)


def test_cone_tangent_plane_gives_the_generator():
    cone = Part.makeCone(0, 2, 2)
    sec = compute_sections(cone, (1, 0, -1), [0.0])[0]
    assert [c.kind for c in sec.components] == ["open"]
    assert sec.components[0].length == pytest.approx(2 * math.sqrt(2), abs=1e-12)
    assert np.allclose(sec.components[0].points[:, 1], 0.0, atol=1e-12)
    assert np.allclose(sec.components[0].points[:, 0], sec.components[0].points[:, 2], atol=1e-12)
    # slice of the faces finds the same generator
    assert sum(e.Length for w in _faces_slice(cone, (1, 0, -1), 0.0) for e in w.Edges) == pytest.approx(
        2 * math.sqrt(2), rel=1e-6)


def test_torus_tangent_along_its_top_circle_gives_one_circle():
    torus = Part.makeTorus(3, 1)
    sec = compute_sections(torus, (0, 0, 1), [1.0])[0]
    assert [c.kind for c in sec.components] == ["closed"]
    pts = sec.components[0].points
    assert np.allclose(np.hypot(pts[:, 0], pts[:, 1]), 3.0, atol=1e-12)     # an exact circle
    tol = default_tolerance(torus.Faces)
    assert sec.components[0].length == pytest.approx(6 * math.pi, abs=10 * tol)   # chords within tol
    faces = _faces_slice(torus, (0, 0, 1), 1.0)
    assert sum(w.Length for w in faces) == pytest.approx(6 * math.pi, rel=1e-6)
    # the solid's slice misses it: dense sampling (points of the torus at z = 1) shows the circle
    assert torus.slice(FreeCAD.Vector(0, 0, 1), 1.0) == []
    u = np.linspace(0, 2 * math.pi, 50)
    ring = np.stack([3 * np.cos(u), 3 * np.sin(u), np.ones_like(u)], axis=1)
    assert max(Part.Vertex(FreeCAD.Vector(*p)).distToShape(torus)[0] for p in ring[::7]) < 1e-9


def test_torus_plane_through_inner_equator_gives_a_figure_eight():
    torus = Part.makeTorus(3, 1)
    sec = compute_sections(torus, (1, 0, 0), [2.0])[0]
    assert [c.kind for c in sec.components] == ["closed", "closed"]
    assert len(sec.singular_points) == 1
    assert np.allclose(sec.singular_points[0], (2, 0, 0), atol=1e-12)
    for c in sec.components:   # each lobe leaves and returns to the node
        assert np.allclose(c.points[0], (2, 0, 0), atol=1e-12) and np.allclose(c.points[-1], (2, 0, 0), atol=1e-12)
        p = c.points
        # on the torus: (sqrt(x^2+y^2) - 3)^2 + z^2 = 1
        assert np.allclose((np.hypot(p[:, 0], p[:, 1]) - 3) ** 2 + p[:, 2] ** 2, 1.0, atol=1e-9)
    total = sum(c.length for c in sec.components)
    assert total == pytest.approx(sum(w.Length for w in _faces_slice(torus, (1, 0, 0), 2.0)), rel=1e-6)


def test_torus_plane_tangent_at_outer_equator_gives_an_isolated_point():
    sec = compute_sections(Part.makeTorus(3, 1), (1, 0, 0), [4.0])[0]
    assert [c.kind for c in sec.components] == ["point"]
    assert np.allclose(sec.components[0].points[0], (4, 0, 0), atol=1e-12)


def test_cylinder_tangent_plane_gives_its_generator():
    cyl = Part.makeCylinder(1, 2, FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1))
    sec = compute_sections(cyl, (0, 1, 0), [1.0])[0]
    assert [c.kind for c in sec.components] == ["open"]
    pts = sec.components[0].points
    assert np.allclose(pts[:, :2], (0, 1), atol=1e-12)
    assert sec.components[0].length == pytest.approx(2.0, abs=1e-12)


def test_sphere_tangent_plane_at_the_pole_gives_an_isolated_point():
    sec = compute_sections(Part.makeSphere(1.5), (0, 0, 1), [1.5])[0]
    assert [c.kind for c in sec.components] == ["point"]
    assert np.allclose(sec.components[0].points[0], (0, 0, 1.5), atol=1e-12)


def test_a_plane_through_a_face_gives_its_loops_edge_by_edge():
    """OCCT's ``face2.brep``: one planar face at z = 56 with seven loops, most of its edges
    reversed and listing their vertices against their parameter's order. Cut by its own plane,
    the section is its seven loops: each a closed curve of its wire's length, every edge
    (sampled by OCC) on the curves. Before, an edge's points were tagged with the vertices the
    other way round, so the loops were joined across chords (the outer one lost three lines
    and gained two chords of 60.7 and 48.4)."""
    import os
    shape = Part.read(os.path.join(os.path.dirname(__file__), "data", "face2.brep"))
    sec = compute_sections(shape, (0, 0, 1), [56.0])[0]
    assert [c.kind for c in sec.components] == ["closed"] * 7
    assert sorted(c.length for c in sec.components) == pytest.approx(sorted(w.Length for w in shape.Wires),
                                                                     rel=1e-5)  # curved edges: chords
    points = np.array([[p.x, p.y, p.z] for e in shape.Edges for p in e.discretize(20)])
    tol = default_tolerance(shape.Faces)
    assert np.max(_distance_to_curves(points, sec.components)) <= 10 * tol


def test_the_sketch_of_a_face_lying_in_the_plane_follows_its_edges(doc):
    """``face2.brep`` cut by its own plane, as a sketch: its two loops with lines, arcs and
    B-splines of very different point spacings (steps 6e-4 to 189) were each ONE B-spline
    interpolated through all their points (no approximation passed its check), which swung
    out between them: 48 from the face's edges; the check of the fits let a B-spline swing
    out by a quarter of a long line step next to a dense arc (its allowance for the chords'
    sag came from second differences). Now such a loop is cut at its corners (and where its
    step changes 50 times) and each part fitted on its own, checked with the sag its curvature gives: 60 points of every sketch
    curve lie within 10 tolerances of the face's edges (OCC's distances), and the lines
    between two corners are lines."""
    import os
    from freecad_cagd.app import make_section, owned_sketches
    shape = Part.read(os.path.join(os.path.dirname(__file__), "data", "face2.brep"))
    src = doc.addObject("Part::Feature", "Face2")
    src.Shape = shape
    tol = default_tolerance(shape.Faces)
    (sketch,) = owned_sketches(make_section(src, (0, 0, 1), [56.0], doc=doc))
    edges = Part.Compound(shape.Edges)
    for edge in sketch.Shape.Edges:
        for p in edge.discretize(60):
            assert Part.Vertex(p).distToShape(edges)[0] <= 10 * tol
    assert any(isinstance(g, Part.LineSegment) for g in sketch.Geometry)


@pytest.mark.parametrize("name", ["pump_nut_faces.brep", "axis_bearing_faces5.brep"])
def test_a_section_through_edges_in_the_plane_is_sketched_on_the_shape(doc, name):
    """The middle horizontal plane of two models where it holds edges of the model (written
    from their points, not from chains): the sketch was off the shape by 0.74 and 1.44 (one
    B-spline through a loop of lines and arcs swung out along the lines) and longer than
    OCC's slice (46.632 against 46.288, 195.213 against 193.536). Now its length is OCC's
    and 40 points of every curve lie within 10 tolerances of the shape (OCC's distances)."""
    import os
    from freecad_cagd.app import make_section, owned_sketches
    shape = Part.Shape()
    shape.read(os.path.join(os.path.dirname(__file__), "data", name))
    bb = shape.BoundBox
    z = bb.ZMin + 0.5 * (bb.ZMax - bb.ZMin)
    src = doc.addObject("Part::Feature", "Model")
    src.Shape = shape
    tol = default_tolerance(shape.Faces)
    (sketch,) = owned_sketches(make_section(src, (0, 0, 1), [z], doc=doc))
    occ = sum(w.Length for w in shape.slice(FreeCAD.Vector(0, 0, 1), z))
    assert sketch.Shape.Length == pytest.approx(occ, rel=1e-6)
    for edge in sketch.Shape.Edges:
        for p in edge.discretize(40):
            assert Part.Vertex(p).distToShape(shape)[0] <= 10 * tol


def test_a_curve_on_a_degenerate_part_of_a_surface_is_refined_within_bounds():
    """A face of OCCT's ``linkrods.step`` (``tests/data/linkrods_face35.brep``): the plane misses
    the face but cuts its untrimmed surface where the projections of check points fail. The
    spans there are not split any further (their error is kept), so the section ends and
    agrees with OCC: nothing on the face. Before, each level of refinement split those spans
    again, doubling them, and the section never returned."""
    import os
    face = Part.read(os.path.join(os.path.dirname(__file__), "data", "linkrods_face35.brep")).Faces[0]
    n = np.array([0.3, 0.5, 0.8]) / np.linalg.norm([0.3, 0.5, 0.8])
    assert not face.slice(FreeCAD.Vector(*n), 3.6773)
    sec = compute_sections(face, n, [3.6773])[0]
    assert sec.components == [] and sec.messages == ["plane misses the shape"]
    low = compute_sections(face, n, [3.75])[0]  # a plane across the face: OCC's slice, but for
    assert [c.kind for c in low.components] == ["open"]  # its ends, each within an edge's tolerance
    slice_length = sum(e.Length for w in face.slice(FreeCAD.Vector(*n), 3.75) for e in w.Edges)
    assert low.components[0].length == pytest.approx(slice_length, abs=2 * max(e.Tolerance for e in face.Edges))


def test_a_face_running_twice_round_its_cylinder_keeps_both_turns():
    """The root face of the thread of OCCT's bottle (face 5 of ``tests/data/bottle_cut_oblique.brep``)
    is a helical strip on a cylinder whose parameter range in u is 12.32, almost two periods: the
    plane ``(0.2, 1, 0.1) . x = -2.147 |(0.2, 1, 0.1)|`` crosses it four times. A query of its
    trimming loops was moved into the first period only, so the two pieces on the second turn were
    judged outside and lost. Now the section has OCC's four pieces, of OCC's lengths."""
    import os
    shape = Part.Shape()
    shape.read(os.path.join(os.path.dirname(__file__), "data", "bottle_cut_oblique.brep"))
    face = shape.Faces[5]
    u0, u1, _, _ = face.ParameterRange
    assert isinstance(face.Surface, Part.Cylinder) and u1 - u0 > 1.9 * math.pi
    n = np.array([0.2, 1.0, 0.1]) / np.linalg.norm([0.2, 1.0, 0.1])
    occ = face.slice(FreeCAD.Vector(*n), -2.1469801605)
    (sec,) = compute_sections(face, n, [-2.1469801605])
    assert len(occ) == 4 and [c.kind for c in sec.components] == ["open"] * 4
    assert sorted(c.length for c in sec.components) == pytest.approx(sorted(w.Length for w in occ), abs=1e-7)


def test_a_loop_of_no_size_at_a_singular_point_does_not_fail_the_plane(doc):
    """Ten faces of OCCT's ``Pump_Nut`` (``tests/data/pump_nut_faces.brep``: planes, cones, two
    tori) cut by x = 65.3625, where the plane touches a torus face at a point on its boundary: two
    pieces of no length between two edge crossings were joined into a closed curve of equal
    points, which no curve fits, and the whole plane failed ("a curve needs at least two distinct
    points"). Whether those pieces arise depends on the last bits of the torus's arithmetic (on an
    AMD EPYC with AVX-512 they do not); where they do, the curve is dropped at the singular point
    that stands for it, with a message (the rule itself is tested in ``tests/core``). Either way
    the plane does not fail, no curve of no length is written, and the sketch's curves have OCC's
    length (``Shape.slice``) and lie on OCC's slice."""
    import os
    from freecad_cagd.app import make_section, owned_sketches
    shape = Part.Shape()
    shape.read(os.path.join(os.path.dirname(__file__), "data", "pump_nut_faces.brep"))
    obj = doc.addObject("Part::Feature", "Nut")
    obj.Shape = shape
    doc.recompute()
    section = make_section(obj, (1, 0, 0), [65.36249894523627], doc=doc)
    assert section.Report[0].startswith("level = 65.3624989: 1 curves (1 closed)")
    if "curve of extent" in section.Report[0]:  # the pieces of no length arose, joined
        assert "is dropped at the singular point" in section.Report[0]
    (sketch,) = owned_sketches(section)
    occ = Part.Compound(shape.slice(FreeCAD.Vector(1, 0, 0), 65.36249894523627))
    tol = 1e-7 * shape.BoundBox.DiagonalLength  # the default tolerance
    curves = sketch.Shape.Edges
    assert min(e.Length for e in curves) > 10 * tol
    assert sum(e.Length for e in curves) == pytest.approx(occ.Length, abs=1e-4 * occ.Length)
    assert max(Part.Vertex(p).distToShape(occ)[0] for e in curves for p in e.discretize(20)) <= 2 * tol
