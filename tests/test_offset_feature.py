"""The "CAGD Offset" feature in a real FreeCAD document, checked with OpenCASCADE distances.

* the notes' die surface, plane x = -100: FreeCAD's ``Wire.makeOffset2D`` fails on
  the open section wire; ours succeeds and every output point is at distance d
  (OpenCASCADE ``distToShape``), no source point closer than d - tol;
* closed sections (sphere), several components (torus) that merge once 2d exceeds
  their gap, a component too small for d (its inside vanishes, with a message);
* recompute on source/distance changes, save and reload, bad input leaves the
  document unchanged.
"""
import math

import pytest

import FreeCAD
import Part

from freecad_cagd.app.offset_feature import make_offset
from freecad_cagd.app.ownership import owned_sketches
from freecad_cagd.app.samples import sample_face
from freecad_cagd.core.errors import InputError
from real_models import gaps_to, section_sketch


def _feature(doc, shape, name="Src"):
    obj = doc.addObject("Part::Feature", name)
    obj.Shape = shape
    doc.recompute()
    return obj


def _output_points(obj, per_edge=60):
    pts = []
    for e in obj.Shape.Edges:
        pts.extend(e.discretize(per_edge))
    return pts


def _distances(points, shape):
    return [shape.distToShape(Part.Vertex(p))[0] for p in points]


def assert_at_distance(offset, source_shape, d, tol):
    out = _distances(_output_points(offset), source_shape)
    assert max(abs(v - d) for v in out) <= tol, max(abs(v - d) for v in out)
    src_pts = [p for e in source_shape.Edges for p in e.discretize(200)]
    back = _distances(src_pts, offset.Shape)
    assert min(back) >= d - tol, min(back)


def die_section_wire():
    wires = sample_face("die").slice(FreeCAD.Vector(1, 0, 0), -100.0)
    assert len(wires) == 1 and not wires[0].isClosed()
    return wires[0]


def test_makeoffset2d_fails_on_the_die_section_and_ours_succeeds(doc):
    wire = die_section_wire()
    for d in (1.0, 5.0, 20.0):
        for join in (0, 2):  # arc, intersection
            with pytest.raises(Exception) as err:
                wire.makeOffset2D(d, join, False, True)
            assert "null" in str(err.value)
    src = _feature(doc, wire)
    tol = 1e-4
    off = make_offset(src, 5.0, side="both", join="round", tol=tol)
    assert off.isValid() and off.Shape.Edges
    sketch = owned_sketches(off)[0]
    assert len(sketch.Geometry) >= 1
    assert len(off.FirstCritical) == 2
    assert_at_distance(off, wire, 5.0, tol)
    one_side = make_offset(src, 5.0, side="left", join="round", tol=tol)
    assert_at_distance(one_side, wire, 5.0, tol)


def test_closed_sphere_section_and_vanishing_inside(doc):
    sphere = Part.makeSphere(10.0)
    wires = sphere.slice(FreeCAD.Vector(0, 0, 1), 3.0)
    src = _feature(doc, Part.Compound(wires))
    r = math.sqrt(91.0)
    off = make_offset(src, 2.0, side="both", join="round", tol=1e-6)
    sketch = owned_sketches(off)[0]
    radii = sorted(g.Radius for g in sketch.Geometry if hasattr(g, "Radius"))
    assert len(radii) == 2 and abs(radii[0] - (r - 2)) < 1e-6 and abs(radii[1] - (r + 2)) < 1e-6
    assert abs(sketch.Placement.Base.z - 3.0) < 1e-9 or abs(sketch.Placement.Base.z + 3.0) < 1e-9
    assert "left: cusps from d = %.9g" % r in off.CriticalDistances[0]
    off.Distance = 12.0
    doc.recompute()
    assert off.isValid()
    assert any("vanishes" in line for line in off.Report)
    radii = [g.Radius for g in sketch.Geometry if hasattr(g, "Radius")]
    assert len(radii) == 1 and abs(radii[0] - (r + 12)) < 1e-6


def test_several_components_merge_when_2d_exceeds_their_gap(doc):
    torus = Part.makeTorus(10.0, 2.0)
    wires = torus.slice(FreeCAD.Vector(0, 1, 0), 0.0)
    assert len(wires) == 2
    src = _feature(doc, Part.Compound(wires))
    small = make_offset(src, 1.0, side="right", join="round", tol=1e-6)  # outside each circle
    assert "2 curves (2 closed), 0 corners" in small.Report[0]
    big = make_offset(src, 9.0, side="right", join="round", tol=1e-6)  # gap 16 < 2 * 9
    assert "1 curves (1 closed), 2 corners" in big.Report[0]
    assert_at_distance(big, Part.Compound(wires), 9.0, 1e-5)
    assert "collisions from d = 8" in big.CriticalDistances[-1]


def test_recompute_on_source_change_and_save_reload(tmp_path):
    doc = FreeCAD.newDocument("OffsetSave")
    try:
        src = _feature(doc, Part.Wire(Part.makeCircle(5.0)))
        off = make_offset(src, 1.0, side="right", tol=1e-6)
        sketch = owned_sketches(off)[0]
        assert abs(sketch.Geometry[0].Radius - 6.0) < 1e-9
        src.Shape = Part.Wire(Part.makeCircle(7.0))
        doc.recompute()
        assert abs(sketch.Geometry[0].Radius - 8.0) < 1e-9
        path = str(tmp_path / "offset.FCStd")
        doc.saveAs(path)
    finally:
        FreeCAD.closeDocument(doc.Name)
    again = FreeCAD.openDocument(path)
    try:
        feat = again.getObject("CAGDOffset")
        assert feat.Proxy is not None
        feat.Distance = 2.0
        again.recompute()
        assert feat.isValid()
        assert abs(owned_sketches(feat)[0].Geometry[0].Radius - 9.0) < 1e-9
    finally:
        FreeCAD.closeDocument(again.Name)


def test_bad_input_leaves_the_document_unchanged(doc):
    src = _feature(doc, Part.Wire(Part.makeCircle(5.0)))
    helix = _feature(doc, Part.makeHelix(2.0, 6.0, 3.0), "Helix")
    empty = doc.addObject("Sketcher::SketchObject", "Empty")
    doc.recompute()
    before = [o.Name for o in doc.Objects]
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(InputError):
            make_offset(src, bad)
    with pytest.raises(InputError, match="not planar"):
        make_offset(helix, 1.0)
    with pytest.raises(InputError, match="empty"):
        make_offset(empty, 1.0)
    with pytest.raises(InputError):
        make_offset(src, 1.0, side="up")
    assert [o.Name for o in doc.Objects] == before


def test_cancel_through_the_progress_hook_leaves_nothing(doc):
    """The GUI's progress hook (here a factory whose step answers Cancel at the second report)
    cancels the offset of two chains and the offset-surface section of two faces: the
    ``make_*`` call raises ``OffsetCancelled`` and the document is as before."""
    from freecad_cagd.app import progress
    from freecad_cagd.app.offset_feature import OffsetCancelled, offset_pieces
    from freecad_cagd.app.offset_surface_section import make_offset_surface_section
    from freecad_cagd.app.sources import object_source
    torus = Part.makeTorus(10.0, 2.0)
    src = _feature(doc, Part.Compound(torus.slice(FreeCAD.Vector(0, 1, 0), 0.0)))
    faces = doc.addObject("Part::Feature", "Box")
    faces.Shape = Part.makeBox(10, 10, 10)
    doc.recompute()
    before = [o.Name for o in doc.Objects]
    calls = []

    def factory(title, total):
        def step(done, _total):
            calls.append((title, done, total))
            return len(calls) < 2
        return step, lambda: calls.append("stopped")

    progress.PROGRESS_FACTORY = factory
    try:
        with pytest.raises(OffsetCancelled):
            make_offset(src, 1.0, side="right", join="round", tol=1e-6)
        assert calls == [("CAGD offset", 1, 4), ("CAGD offset", 2, 4), "stopped"]
        assert [o.Name for o in doc.Objects] == before
        del calls[:]
        with pytest.raises(OffsetCancelled):
            make_offset_surface_section([(faces, "Face1"), (faces, "Face2")], (1, 0, 0), 5.0, 1.0)
        assert calls == [("CAGD offset-surface section", 1, 2), ("CAGD offset-surface section", 2, 2),
                         "stopped"]
        assert [o.Name for o in doc.Objects] == before
    finally:
        progress.PROGRESS_FACTORY = None
    # a caller's own callback takes precedence and cancels the same way
    placement, pieces, tol = object_source(src, 1e-6)
    seen = []
    with pytest.raises(OffsetCancelled):
        offset_pieces(pieces, 1.0, "right", "round", tol, progress=lambda done, total: seen.append(done) or False)
    assert seen == [1]
    result, critical = offset_pieces(pieces, 1.0, "right", "round", tol, progress=lambda done, total: seen.append(done))
    assert seen == [1, 1, 2, 3, 4] and len(result.chains) == 2


def test_a_closed_bspline_trimmed_across_its_seam(doc):
    """A periodic B-spline peanut ``r = 2 + 1.2 cos 2 theta`` whose seam (theta = 0) lies on a
    convex end, offset outwards by 1: the waists (radius of curvature below 1) are trimmed, so
    the kept offset runs across the seam. Every output point is at distance 1 from the curve and
    no curve point is nearer than 1 to the offset (OCC ``distToShape``); two corners."""
    import numpy as np
    th = np.linspace(0.0, 2 * np.pi, 41)[:-1]
    r = 2 + 1.2 * np.cos(2 * th)
    curve = Part.BSplineCurve()
    curve.interpolate([FreeCAD.Vector(float(a * math.cos(t)), float(a * math.sin(t)), 0) for a, t in zip(r, th)],
                      PeriodicFlag=True)
    src = _feature(doc, Part.Wire(curve.toShape()))
    off = make_offset(src, 1.0, side="right", tol=1e-6)
    assert "1 curves (1 closed), 2 corners" in off.Report[0]
    assert_at_distance(off, src.Shape, 1.0, 1e-6)


def test_a_source_changed_but_not_yet_recomputed_is_offset_as_it_becomes(doc):
    """``make_offset`` validates its source before the recompute that makes the feature; its first
    recompute may take that validated source only when the source is up to date. Here the
    source is a mirror of a circle whose radius just changed: the mirror's Shape is still the
    old circle until the recompute inside ``make_offset`` runs it."""
    base = _feature(doc, Part.Wire(Part.makeCircle(5.0)), "Base")
    mirror = doc.addObject("Part::Mirroring", "Mirror")
    mirror.Source, mirror.Normal = base, FreeCAD.Vector(1, 0, 0)
    doc.recompute()
    base.Shape = Part.Wire(Part.makeCircle(7.0))
    assert abs(mirror.Shape.Edges[0].Curve.Radius - 5.0) < 1e-12  # not recomputed yet
    off = make_offset(mirror, 1.0, side="right")
    assert abs(owned_sketches(off)[0].Geometry[0].Radius - 8.0) < 1e-9
    base.Shape = Part.Wire(Part.makeCircle(9.0))
    doc.recompute()
    assert abs(owned_sketches(off)[0].Geometry[0].Radius - 10.0) < 1e-9


def test_sketch_lines_and_arcs_offset_to_lines_and_arcs(doc):
    """A rectangle 40 x 20 with corners rounded to radius 3 (lines and circle arcs: exact arc
    pieces, no spline) offset outwards by 2: four lines and four arcs of radius 5 about the
    same centres, of total length 2 (40 - 6) + 2 (20 - 6) + 2 pi 5."""
    V = FreeCAD.Vector
    r, w, h = 3.0, 40.0, 20.0
    sketch = doc.addObject("Sketcher::SketchObject", "Rounded")
    centres = [(w - r, r), (w - r, h - r), (r, h - r), (r, r)]
    lines = [((r, 0), (w - r, 0)), ((w, r), (w, h - r)), ((w - r, h), (r, h)), ((0, h - r), (0, r))]
    for k, ((a, b), (cx, cy)) in enumerate(zip(lines, centres)):
        sketch.addGeometry(Part.LineSegment(V(*a, 0), V(*b, 0)))
        start = -math.pi / 2 + k * math.pi / 2
        sketch.addGeometry(Part.ArcOfCircle(Part.Circle(V(cx, cy, 0), V(0, 0, 1), r), start, start + math.pi / 2))
    doc.recompute()
    off = make_offset(sketch, 2.0, side="right")
    geos = owned_sketches(off)[0].Geometry
    kinds = sorted(type(g).__name__ for g in geos)
    assert kinds == ["ArcOfCircle"] * 4 + ["LineSegment"] * 4
    arcs = [g for g in geos if isinstance(g, Part.ArcOfCircle)]
    assert all(abs(g.Radius - 5.0) < 1e-9 for g in arcs)
    assert sorted((round(g.Center.x, 9), round(g.Center.y, 9)) for g in arcs) == sorted(centres)
    assert abs(sum(g.length() for g in geos) - (2 * (w - 2 * r) + 2 * (h - 2 * r) + 10 * math.pi)) < 1e-8


def test_arcs_offset_to_arcs_about_the_same_centre_exactly(doc):
    """An arc's offset is the arc of radius r -+ d about its centre: written from the arc itself
    (not fitted to samples), so centre and radius are exact to rounding; an S of two arcs, one
    counter-clockwise and one clockwise, on its two sides."""
    V = FreeCAD.Vector
    sketch = doc.addObject("Sketcher::SketchObject", "S")
    sketch.addGeometry(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 2.0), 0.0, math.pi))
    sketch.addGeometry(Part.ArcOfCircle(Part.Circle(V(-4, 0, 0), V(0, 0, 1), 2.0), math.pi, 2 * math.pi))
    doc.recompute()
    for side in ("left", "right"):
        geos = owned_sketches(make_offset(sketch, 0.5, side=side, join="round", doc=doc))[0].Geometry
        arcs = [g for g in geos if isinstance(g, Part.ArcOfCircle) and abs(g.Radius - 0.5) > 1e-6]
        assert len(arcs) == 2 and not [g for g in geos if isinstance(g, Part.BSplineCurve)]
        for g in arcs:
            centre = (g.Center.x, g.Center.y)
            assert min(math.dist(centre, c) for c in ((0, 0), (-4, 0))) <= 1e-13
            assert min(abs(g.Radius - r) for r in (1.5, 2.5)) <= 1e-13
        assert sorted(round(g.Radius, 6) for g in arcs) == [1.5, 2.5]


def test_no_degenerate_edge_where_a_concave_corner_is_trimmed(doc):
    """The section of ``tests/data/spline.brep`` by an oblique plane has concave corners; the
    right-side round offset trims their bridges down to slivers of 2e-8 (below OpenCASCADE's
    1e-7, where an edge cannot even be discretised). None is written: every edge of the sketch
    is longer than 1e-7 and discretises, its wires stay closed, and every point is at d."""
    import os
    import numpy as np
    from freecad_cagd.app.section_feature import make_section
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "spline.brep")
    src = _feature(doc, Part.read(path), "Spline")
    n = np.array((1.0, 0.3, 0.2)) / np.linalg.norm((1.0, 0.3, 0.2))
    box = src.Shape.BoundBox
    corners = np.array([[x, y, z] for x in (box.XMin, box.XMax) for y in (box.YMin, box.YMax)
                        for z in (box.ZMin, box.ZMax)]) @ n
    level = corners.min() + 0.25 * (corners.max() - corners.min())
    sketch = owned_sketches(make_section(src, tuple(n), [float(level)], doc=doc))[0]
    d = 0.03 * sketch.Shape.BoundBox.DiagonalLength
    off = make_offset(sketch, d, side="right", join="round")
    edges = owned_sketches(off)[0].Shape.Edges
    assert min(e.Length for e in edges) > 1e-7
    assert all(len(e.discretize(5)) == 5 for e in edges)
    assert all(w.isClosed() for w in owned_sketches(off)[0].Shape.Wires)
    assert_at_distance(off, sketch.Shape, d, 1e-5)


@pytest.mark.parametrize("model, normal, level, side", [
    ("aox", (0, 0, 1), 6.75, "right"),  # round joins of two corners cross at a shallow angle
    ("spline", (1, 0.3, 0.2), 7.66869, "left"),  # a B-spline and a closed form meet at a corner
])
def test_closed_offsets_are_closed_wires(doc, model, normal, level, side):
    """Every closed curve of the offset is a closed wire of its sketch for OpenCASCADE (ends
    within 1e-7): the ends of consecutive curves, each found on its own side of a corner, are
    made to meet (two arcs at the crossing of their circles), and every point stays at d."""
    import os
    import re
    import numpy as np
    from freecad_cagd.app.section_feature import make_section
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", model + ".brep")
    src = _feature(doc, Part.read(path), model)
    n = np.array(normal, float) / np.linalg.norm(normal)
    sketch = owned_sketches(make_section(src, tuple(n), [level], doc=doc))[0]
    d = 0.05 * sketch.Shape.BoundBox.DiagonalLength
    off = make_offset(sketch, d, side=side, join="round")
    closed = int(re.search(r"\((\d+) closed\)", off.Report[0]).group(1))
    wires = owned_sketches(off)[0].Shape.Wires
    assert closed > 0 and sum(w.isClosed() for w in wires) == closed
    assert_at_distance(off, sketch.Shape, d, 1e-5)


def test_components_sharing_an_edge_are_trimmed_where_their_offsets_coincide(doc):
    """Two rectangles sharing part of an edge (A = [0, 10] x [0, 4], B = [2, 8] x [-3, 0]; sections
    of real models do this where two faces meet in the plane), offset by d = 0.5 outside: their
    offsets of the shared edge coincide, and parallel segments never cross, so B's join arcs at
    (2, 0) and (8, 0) ran into A's side of the edge uncut and were kept (points at distance 0).
    Now no point is nearer than d; with round joins every point is at d, the union's outline is one
    closed curve of length 34 - 4d + 3 pi d (two concave and six convex right angles), and the
    offsets of the shared edge inside A and inside B are its stretches at d: 6 and 6 - 2d long."""
    sketch = doc.addObject("Sketcher::SketchObject", "Shared")
    for loop in ([(0, 0), (10, 0), (10, 4), (0, 4)], [(2, 0), (2, -3), (8, -3), (8, 0)]):
        for a, b in zip(loop, loop[1:] + loop[:1]):
            sketch.addGeometry(Part.LineSegment(FreeCAD.Vector(*a, 0), FreeCAD.Vector(*b, 0)))
    doc.recompute()
    d = 0.5
    for side, join in (("right", "round"), ("both", "round"), ("right", "sharp")):
        (out,) = owned_sketches(make_offset(sketch, d, side=side, join=join, doc=doc))
        gaps = [sketch.Shape.distToShape(Part.Vertex(p))[0] - d for e in out.Shape.Edges for p in e.discretize(50)]
        assert min(gaps) >= -1e-9, (side, join, min(gaps))
        if join == "round":
            assert max(gaps) <= 1e-9
        if side == "right" and join == "round":
            wires = sorted((Part.Wire(es) for es in Part.sortEdges(out.Shape.Edges)), key=lambda w: w.Length)
            assert [w.isClosed() for w in wires] == [False, False, True]
            want = [6 - 2 * d, 6.0, 34 - 4 * d + 3 * math.pi * d]
            assert [w.Length for w in wires] == pytest.approx(want, abs=1e-9)


def test_no_edge_below_occ_resolution_where_two_cuts_meet(doc):
    """Five faces of OCCT's ``Axis_of_bearing.brep`` (``tests/data/axis_bearing_faces5.brep``)
    cut by an oblique plane, offset by 0.44: raw offsets cross at points within rounding of each
    other, and the stretch between two such cuts, projected onto the true offset, was written as
    a B-spline 4e-9 to 8e-8 long, which OCC cannot even discretize. Now no edge of the offset
    sketch is shorter than OCC's confusion (1e-7), every edge discretizes, and no point is nearer
    than ``d`` to the section sketch by more than twice the tolerance (round joins: at ``d``)."""
    _, _, sketch = section_sketch(doc, "axis_bearing_faces5.brep", (1, 0.3, 0.2), -85.41939655)
    d, tol = 0.440385377, 8.8077e-6
    for side, join in (("left", "sharp"), ("right", "round")):
        (out,) = owned_sketches(make_offset(sketch, d, side=side, join=join, doc=doc, tol=tol))
        assert min(e.Length for e in out.Shape.Edges) > 1e-7
        gaps = gaps_to(sketch.Shape, out, d, 12)
        assert min(gaps) >= -2 * tol
        if join == "round":
            assert max(gaps) <= 2 * tol


def test_a_straight_stretch_the_near_set_dips_into_is_cut_there(doc):
    """``tests/data/aox.brep`` cut at z = 4.5, offset inwards (left) by 3 % of the section's size
    with sharp joins: a straight stretch of a raw offset is one segment, and where the near set of
    another part of the section dips into its middle both its ends still lie outside it. Pieces
    whose probes disagree were cut at their vertices only, so such stretches were kept whole,
    0.044 nearer than ``d``. Now they are cut where their distance passes ``d`` (checked on points
    at most ``d / 8`` apart): no point of the offset is nearer than ``d`` to the section sketch
    by more than twice the tolerance."""
    _, _, sketch = section_sketch(doc, "aox.brep", (0, 0, 1), 4.5)
    d = 0.03 * sketch.Shape.BoundBox.DiagonalLength
    tol = 1e-7 * sketch.Shape.BoundBox.DiagonalLength
    (out,) = owned_sketches(make_offset(sketch, d, side="left", join="sharp", doc=doc))
    assert min(gaps_to(sketch.Shape, out, d)) >= -2 * tol


def test_a_piece_whose_end_dips_into_the_near_set_is_cut_there(doc):
    """Six faces of OCCT's ``Motor-c.brep`` (``tests/data/motor_c_faces6.brep``), whose section has
    coincident duplicates (an arc of radius 2722 and a B-spline along it, two overlapping lines),
    offset to the left by 1.086 with sharp joins: a raw offset folds back at a cusp, and a piece's
    last tenth, beyond its probes (10 % to 90 % of it), ran 0.032 into the near set. Now a piece
    with an end clearly inside the near set and a probe outside it is cut where its distance passes
    ``d``, and an arc that folds back to its own start is not written (it was an arc of no angle,
    which OCC refuses). No point is nearer than ``d`` to the section sketch by more than twice the
    tolerance."""
    _, _, sketch = section_sketch(doc, "motor_c_faces6.brep", (0.2, 1, 0.1), 4.11244291)
    d, tol = 1.08576, 2.17e-5
    (out,) = owned_sketches(make_offset(sketch, d, side="left", join="sharp", doc=doc, tol=tol))
    assert min(gaps_to(sketch.Shape, out, d)) >= -2 * tol
