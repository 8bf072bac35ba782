"""Offsets read from the true curve (issue 12), against closed forms.

* The parabolic cylinder ``z = y - x^2`` (one Bezier patch, exact) cut by ``z = 0`` is the
  parabola ``y = x^2``: its smallest radius of curvature is 1/2, at its vertex ``x = 0``.
  The offset of the section's sketch reads the section's true curve (exact points,
  normals and curvatures), not the sketch's spans: the cusp distance is 1/2 within 1e-9
  and lies at x = 0 within 1e-6, through ``make_offset`` and through the CLI's path
  (``sources.section_pieces`` of a computed section).
* An ellipse with semi-axes a > b (a sketch ``Part.Ellipse``, exact) has its cusp
  distance b^2 / a on its inside; below it its offsets are not cut, and have the lengths
  L -+ 2 pi d of a convex closed curve's offsets.
* A sketch that was edited after the section wrote it is read as it is.
* A section of OCCT's hammer whose faces meet only within the model's tolerance is one closed
  wire, and its offset one closed curve at distance d from it (OCC's distances).
"""
import pytest

import FreeCAD
import Part

from freecad_cagd.app import make_offset, make_section, owned_sketches
from freecad_cagd.app.section_compute import compute_sections
from freecad_cagd.app.sources import object_source, section_pieces
from freecad_cagd.core.offsets.critical import cusp_distance
from freecad_cagd.core.offsets.pieces import chain_pieces
from real_models import gaps_to, section_sketch


def parabolic_cylinder():
    xs, sq, ys = [-1.0, 0.0, 1.0], [1.0, -1.0, 1.0], [-1.0, 2.0]
    poles = [[FreeCAD.Vector(xs[i], ys[j], ys[j] - sq[i]) for j in range(2)] for i in range(3)]
    surface = Part.BSplineSurface()
    surface.buildFromPolesMultsKnots(poles, [3, 3], [2, 2], [0, 1], [0, 1], False, False, 2, 1)
    return surface.toShape()


def _cusp(pieces, tol):
    """(cusp distance, point) on the side where the curve bends in."""
    found = [cusp_distance(chain_pieces(pieces, 1e-7), side, tol) for side in (1, -1)]
    return [f for f in found if f[0] is not None]


@pytest.mark.parametrize("certify", [False, True])  # certified: the sketch holds the chain itself
def test_parabola_section_cusp_is_one_half_at_its_vertex(doc, certify):
    obj = doc.addObject("Part::Feature", "ParabolicCylinder")
    obj.Shape = parabolic_cylinder()
    section = make_section(obj, (0, 0, 1), levels=[0.0], doc=doc, certify=certify)
    (sketch,) = owned_sketches(section)
    (found,) = _cusp(*object_source(sketch)[1:])
    assert abs(found[0] - 0.5) <= 1e-9 and abs(found[1][0]) <= 1e-6 and abs(found[1][1]) <= 1e-6
    offset = make_offset(sketch, 0.1, side="both", doc=doc)
    assert sorted(offset.FirstCritical)[-1] == pytest.approx(0.5, abs=1e-9)
    # the same from a computed section (the command line's offset of a model at a level)
    (sec,) = compute_sections(obj.Shape, (0, 0, 1), [0.0])
    (found,) = _cusp(section_pieces(sec, 1e-7)[1], 1e-7)
    assert abs(found[0] - 0.5) <= 1e-9 and abs(found[1][0]) <= 1e-6


def test_edited_section_sketch_is_read_as_it_is(doc):
    obj = doc.addObject("Part::Feature", "ParabolicCylinder")
    obj.Shape = parabolic_cylinder()
    section = make_section(obj, (0, 0, 1), levels=[0.0], doc=doc)
    (sketch,) = owned_sketches(section)
    sketch.addGeometry(Part.LineSegment(FreeCAD.Vector(3, 0, 0), FreeCAD.Vector(4, 1, 0)))
    doc.recompute()
    _, pieces, _ = object_source(sketch)
    assert len(pieces) == 2  # the section's curve and the user's line, from the sketch itself


@pytest.mark.parametrize("a, b", [(2.0, 1.0), (3.0, 1.2)])
def test_ellipse_cusp_is_b_squared_over_a(doc, a, b):
    sketch = doc.addObject("Sketcher::SketchObject", "Ellipse")
    sketch.addGeometry(Part.Ellipse(FreeCAD.Vector(0, 0, 0), a, b))
    doc.recompute()
    (found,) = _cusp(*object_source(sketch)[1:])
    assert abs(found[0] - b * b / a) <= 1e-9
    assert abs(abs(found[1][0]) - a) <= 1e-6 and abs(found[1][1]) <= 1e-6
    offset = make_offset(sketch, 0.1, side="both", doc=doc)
    assert max(offset.FirstCritical) == pytest.approx(b * b / a, abs=1e-9)


def test_ellipse_offsets_below_the_first_critical_distance_are_not_cut_and_exact(doc):
    """An ellipse (2, 1) offset by 0.3 on both sides: below its cusp distance b^2 / a = 0.5 on
    the inside (and with none outside), the raw offsets are the trimmed ones and the report
    says they were not cut. A convex closed curve turns by 2 pi, so its offsets at d have the
    lengths L -+ 2 pi d (L: the ellipse's, by quadrature), and every point is at d from OCC's
    ellipse. At 0.6 the inside is trimmed (two cusps), not taken as it is."""
    import math
    import numpy as np
    a, b, d = 2.0, 1.0, 0.3
    ellipse = Part.Ellipse(FreeCAD.Vector(0, 0, 0), a, b)
    sketch = doc.addObject("Sketcher::SketchObject", "Ellipse")
    sketch.addGeometry(ellipse)
    doc.recompute()
    offset = make_offset(sketch, d, side="both", doc=doc)
    assert any("the raw offset is the trimmed one, not cut" in line for line in offset.Report)
    t = np.linspace(0.0, 2 * math.pi, 400001)
    L = float(np.trapz(np.hypot(a * np.sin(t), b * np.cos(t)), t))
    (out,) = owned_sketches(offset)
    wires = sorted(out.Shape.Wires, key=lambda w: w.Length)
    assert len(wires) == 2 and all(w.isClosed() for w in wires)
    for wire, want in zip(wires, (L - 2 * math.pi * d, L + 2 * math.pi * d)):
        assert abs(wire.Length - want) <= 1e-6 * want
    edge = ellipse.toShape()
    for e in out.Shape.Edges:
        for p in e.discretize(60):
            assert abs(Part.Vertex(p).distToShape(edge)[0] - d) <= 1e-6
    inside = make_offset(sketch, 0.6, side="left", doc=doc)
    assert not any("not cut" in line for line in inside.Report)


def test_offset_of_a_real_model_section_is_at_distance_d():
    """OCCT's hammer (45 B-spline faces) cut at z = 0: its section chain once ended in a
    sliver span of zero length (a cut on the seam), which made the offset refuse the curve
    as singular. Now the offset exists, and its points are at distance d from OCC's own
    section of the model (``Shape.slice``)."""
    import os
    shape = Part.Shape()
    shape.read(os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "hammer.brep"))
    (sec,) = compute_sections(shape, (0, 0, 1), [0.0])
    tol = 1e-7 * shape.BoundBox.DiagonalLength
    from freecad_cagd.app.offset_feature import offset_pieces
    d = 50.0
    result, _ = offset_pieces(section_pieces(sec, tol)[1], d, "both", "round", tol)
    assert result.chains
    occ = Part.Compound(shape.slice(FreeCAD.Vector(0, 0, 1), 0.0))
    for chain in result.chains:
        P = chain.points()
        for p in P[:: max(1, len(P) // 40)]:
            gap = Part.Vertex(FreeCAD.Vector(p[0], p[1], 0.0)).distToShape(occ)[0]
            assert abs(gap - d) <= 1e-6 * d, gap


def test_circle_and_arc_offset_to_circles_and_arcs(doc):
    sketch = doc.addObject("Sketcher::SketchObject", "Round")
    sketch.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), 10))
    sketch.addGeometry(Part.ArcOfCircle(Part.Circle(FreeCAD.Vector(30, 0, 0), FreeCAD.Vector(0, 0, 1), 5), 0, 2))
    doc.recompute()
    (out,) = owned_sketches(make_offset(sketch, 1.0, side="both", doc=doc))
    found = sorted((type(g).__name__, g.Radius, (g.Center.x, g.Center.y)) for g in out.Geometry)
    want = [("ArcOfCircle", 4.0, (30, 0)), ("ArcOfCircle", 6.0, (30, 0)), ("Circle", 9.0, (0, 0)),
            ("Circle", 11.0, (0, 0))]
    assert [f[0] for f in found] == [w[0] for w in want]
    for (_, r, c), (_, r0, c0) in zip(found, want):
        assert abs(r - r0) <= 1e-7 and abs(c[0] - c0[0]) <= 1e-7 and abs(c[1] - c0[1]) <= 1e-7


def test_offset_across_a_small_fillet_follows_the_true_offset(doc):
    """16 faces of OCCT's ``bottle.brep`` (``tests/data/bottle_cut16.brep``: planes, cylinders
    and tori) cut by an oblique plane give a closed curve whose straight stretches meet at
    fillets of radius 1.97 turning by 0.013 rad. Offset inwards by 1.7647 (``1 - d k = 0.1``
    there) the offset turns sharply at each fillet, where the parameter guesses of a span's
    check points crowded at its end (``dt/du`` ten times larger at one node than at the other):
    the checks missed the fillet and its span stayed 2.5e-3 nearer than ``d``, or its
    refinement cut one sample off a level and ran out of levels (the report said 1.3e-4
    against a tolerance of 4.4e-6). Now the report's largest error is within its tolerance,
    and every point of the offset sketch is at distance ``d`` from OCC's own section of the
    faces within twice the tolerance: the offset is within it of the section's true curve,
    and OCC's slice of the tori (an approximation itself) lies up to 6.8e-6 from ours."""
    import re
    shape, normal, sketch = section_sketch(doc, "bottle_cut16.brep", (1, 0.3, 0.2), -15.9923)
    d = 1.7647308545
    offset = make_offset(sketch, d, side="left", doc=doc)
    tol = object_source(sketch)[2]
    largest, within = map(float, re.search(r"largest error ([^,]+), within ([^;]+);", offset.Report[1]).groups())
    assert largest <= within
    (out,) = owned_sketches(offset)
    assert len(out.Shape.Edges) >= 3
    assert max(map(abs, gaps_to(Part.Compound(shape.slice(normal, -15.9923)), out, d, 60))) <= 2 * tol


def test_a_section_cut_inside_a_span_starts_its_offset_at_the_cut(doc):
    """39 faces of OCCT's ``bottle.brep`` (``tests/data/bottle_cut_oblique.brep``, two of them
    B-spline surfaces) cut by the plane ``(0.2, 1, 0.1) . x = -2.147 |(0.2, 1, 0.1)|``: a face boundary
    cuts a section chain inside a span. The cut chain's parameter image there was cut by de
    Casteljau at the same ``w`` as its points, and its true point lay 1e-4 along the curve from
    the cut point (tolerance 8.8e-6): the offset's round join about that end and a 1e-4 bridge
    came up to 1e-4 nearer than ``d``. Now each exact piece evaluates its ends within the
    tolerance of the chain's own end points, and every point of the offset is at ``d`` from the
    section sketch (OCC's distance) within twice the tolerance: the offset is within it of the
    true offset of the section's true curve, and the sketch within it of that curve."""
    _, _, sketch = section_sketch(doc, "bottle_cut_oblique.brep", (0.2, 1, 0.1), -2.1469801605)
    tol, d = 8.7807e-6, 0.439035009
    for piece in object_source(sketch, tol)[1]:
        for end, known in ((piece.domain[0], piece.start()), (piece.domain[1], piece.end())):
            assert abs(piece.point(end) - known).max() <= tol
    (out,) = owned_sketches(make_offset(sketch, d, side="right", join="round", doc=doc, tol=tol))
    assert max(map(abs, gaps_to(sketch.Shape, out, d))) <= 2 * tol


def test_a_piece_that_leaves_the_near_set_without_a_cut_is_cut_where_it_does(doc):
    """The faces of ``tests/data/bottle_cut_oblique.brep`` cut by ``(0.2, 1, 0.1) . x = 7.5144
    |(0.2, 1, 0.1)|`` (five open curves, their ends near each other), offset to the left by 8.745
    with sharp joins: a piece of the raw offset between two cuts entered the near set without
    crossing any raw path (its probes disagreed), the median of its probes kept it whole and a
    miter leg 0.62 nearer than ``d`` stayed. Now such a piece is cut where its distance passes
    ``d``: no point of the offset is nearer than ``d`` to the section sketch (OCC's distance) by
    more than twice the tolerance."""
    _, _, sketch = section_sketch(doc, "bottle_cut_oblique.brep", (0.2, 1, 0.1), 7.5144305617)
    tol, d = 8.745368e-6, 8.74536816627
    (out,) = owned_sketches(make_offset(sketch, d, side="left", join="sharp", doc=doc, tol=tol))
    assert min(gaps_to(sketch.Shape, out, d)) >= -2 * tol


def test_a_miter_cut_where_the_near_set_dips_keeps_its_two_legs(doc):
    """The faces of ``tests/data/bottle_cut_oblique.brep`` cut by ``(1, 0.3, 0.2) . x = 13.64
    |(1, 0.3, 0.2)|``, offset to the left by 6.487 with sharp joins: a piece of a miter that the
    near set dips into is cut, with the points inserted along its legs to find where, and then
    has more than its three points. It was written as one straight line from its first point to
    its last, across the miter point and 0.095 nearer than ``d``; now each leg is a line of its
    own: no point is nearer than ``d`` to the section sketch by more than twice the tolerance."""
    _, _, sketch = section_sketch(doc, "bottle_cut_oblique.brep", (1, 0.3, 0.2), 13.6404525916)
    tol, d = 6.4873e-6, 6.48730739
    (out,) = owned_sketches(make_offset(sketch, d, side="left", join="sharp", doc=doc, tol=tol))
    assert min(gaps_to(sketch.Shape, out, d)) >= -2 * tol


def test_section_with_gaps_between_faces_is_one_closed_wire_and_offsets_to_one(doc):
    """OCCT's hammer cut at x = -8303.51: one closed curve over four faces, whose B-spline faces
    meet the planar ones only within the model's edge tolerances (0.06): the true curves of
    neighbouring faces end 0.0073 and 0.018 apart, above the section's tolerance 0.0041 and
    within its join tolerance. The sketch closed only gaps within the tolerance, so it was two
    open wires; its offset, read on the true curves, was four open curves with end caps (and,
    chained across the gaps, six: its join arcs came nearer than d to the other side's true
    curve). Now the sketch is one closed wire that OCC accepts, within those gaps of OCC's own
    section, the report says where the model's tolerance was used; the offset is one closed
    curve at distance d from the sketch (OCC's distances), and its report says which curves
    were read from their sketch curves."""
    shape, n, sketch = section_sketch(doc, "hammer.brep", (1, 0, 0), -8303.51)
    (section,) = [o for o in doc.Objects if "Levels" in o.PropertiesList and "Report" in o.PropertiesList]
    wires = sketch.Shape.Wires
    assert len(wires) == 1 and wires[0].isClosed() and len(sketch.Geometry) == 4
    occ = Part.Compound(shape.slice(n, -8303.51))
    assert max(gaps_to(occ, sketch, 0.0, 12)) <= 0.02  # the model's gaps, no more
    report = " ".join(section.Report)
    assert "model tolerance used at 2 edge crossing(s)" in report
    size = sketch.Shape.BoundBox.DiagonalLength
    d = 0.005 * size
    offset = make_offset(sketch, d, side="right", join="round", doc=doc)
    (out,) = owned_sketches(offset)
    assert offset.Report[0].endswith("1 curves (1 closed), 0 corners")
    assert len(out.Shape.Wires) == 1 and out.Shape.Wires[0].isClosed()
    assert max(abs(g) for g in gaps_to(sketch.Shape, out, d, 24)) <= 1e-6 * size
    assert sum("read from their sketch curves" in line for line in offset.Report) == 1


def test_a_sliver_between_corners_of_a_sketch_curve_is_dropped(doc):
    """The same model cut by an oblique plane: one of its section curves (a cubic of two spans,
    C0 between them) ends in a span 1e-7 long, at coordinates of 1e4. Copied into a plain sketch
    and offset from there, that span was a piece whose frames were rounding (its normal turned by
    4e-4 rad from one sample to the next): its raw offset zigzagged and crossed itself 43 505
    times, and the offset took minutes. Now that span is dropped (its neighbours meet within its
    length), and the offset is one closed curve, no nearer than d to the sketch (OCC's
    distances)."""
    n = FreeCAD.Vector(0.2, 1, 0.1).normalize()
    shape, n, section = section_sketch(doc, "hammer.brep", n, 16192.854188193181)
    plain = doc.addObject("Sketcher::SketchObject", "Plain")
    for g in section.Geometry:
        plain.addGeometry(g.copy())
    doc.recompute()
    tail = [g for g in plain.Geometry if isinstance(g, Part.BSplineCurve) and min(
        (a - b).Length for a, b in zip(g.getPoles()[1:], g.getPoles()[:-1])) < 1e-6]
    assert tail  # the sliver is in the sketch curve
    size = plain.Shape.BoundBox.DiagonalLength
    d = 0.005 * size
    offset = make_offset(plain, d, side="left", join="sharp", doc=doc)
    (out,) = owned_sketches(offset)
    assert offset.Report[0].split(": ")[1].startswith("1 curves (1 closed)")
    assert min(gaps_to(plain.Shape, out, d, 24)) >= -1e-6 * size


def test_offset_of_a_section_across_many_patches_is_as_compact_as_the_section(doc):
    """The benchmark's 13 x 13-pole face (a random bicubic height field of 10 x 10 patches)
    cut by the middle oblique plane, offset to the left by 2 % of its size: the offset's
    curves are B-splines fitted to the true offset's points, with C2 knots where the
    section passes from one patch to the next (its third derivative jumps there). They hold
    no more poles in all than the section's own sketch (the form made from span chains held
    963 against the section's 803), and every point of them is at d from the section's
    curves (OCC's distances; each curve within the tolerance of its true curve)."""
    import os
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "benchmarks"))
    from bench_section_e2e import NORMAL, face_of, levels_across
    from freecad_cagd.app.section_compute import default_tolerance
    face = face_of("poles13x13")
    src = doc.addObject("Part::Feature", "Face")
    src.Shape = face
    tol = default_tolerance([face])
    (sketch,) = owned_sketches(make_section(src, NORMAL, levels_across(face, NORMAL, 1), doc=doc))
    d = 0.02 * face.BoundBox.DiagonalLength
    (out,) = owned_sketches(make_offset(sketch, d, side="left", doc=doc))
    poles = [g.NbPoles for g in out.Geometry if isinstance(g, Part.BSplineCurve)]
    assert poles and sum(poles) <= sum(g.NbPoles for g in sketch.Geometry if isinstance(g, Part.BSplineCurve))
    source = sketch.Shape
    for edge in out.Shape.Edges:
        for p in edge.discretize(60):
            assert abs(Part.Vertex(p).distToShape(source)[0] - d) <= 2 * tol


def test_a_section_sketch_is_read_on_the_true_curve_until_a_curve_of_it_moves(doc):
    """As written, the section's sketch is read on its section's true curve (pieces with exact
    frames); once a pole of its B-spline moves by 1e-6 of the sketch's size, its geometries are
    no longer the section's, and the sketch is read as it is."""
    obj = doc.addObject("Part::Feature", "ParabolicCylinder")
    obj.Shape = parabolic_cylinder()
    (sketch,) = owned_sketches(make_section(obj, (0, 0, 1), levels=[0.0], doc=doc))
    _, pieces, _ = object_source(sketch)
    assert pieces and all(p.exact is not None for p in pieces)
    geos = sketch.Geometry
    k = next(i for i, g in enumerate(geos) if isinstance(g, Part.BSplineCurve))
    spline = geos[k]
    nudge = 1e-6 * sketch.Shape.BoundBox.DiagonalLength
    spline.setPole(2, spline.getPole(2) + FreeCAD.Vector(0, nudge, 0))
    geos[k] = spline
    sketch.Geometry = geos
    doc.recompute()
    _, pieces, _ = object_source(sketch)
    assert pieces and all(p.exact is None for p in pieces)
