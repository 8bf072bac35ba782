"""Section sketches written straight from the chains, checked against OCC (real FreeCAD)."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import freecad_cagd.app as cagd
from freecad_cagd.core.curves.build import CHAIN_SHARE
import FreeCAD
import Part

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "benchmarks"))


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("chains")
    yield d
    FreeCAD.closeDocument(d.Name)


def _sketch_points(sketch, k=60):
    """k points of every curve geometry, in 3-D (the sketch placement applied)."""
    out = []
    for g in sketch.Geometry:
        if isinstance(g, Part.Point):
            continue
        edge = g.toShape()
        edge.Placement = sketch.Placement
        out.append(edge.discretize(k))
    return out


@pytest.mark.parametrize("case", ["die", "bicubic3x3", "hammer_face"])
def test_sketch_curves_lie_on_the_face_and_the_plane(doc, case):
    from bench_section_e2e import NORMAL, face_of, levels_across
    from freecad_cagd.app import make_section
    from freecad_cagd.app.section_compute import default_tolerance
    face = face_of(case)
    src = doc.addObject("Part::Feature", "Face")
    src.Shape = face
    levels = levels_across(face, NORMAL, 3)
    tol = default_tolerance([face])
    brep_tol = face.getTolerance(1)
    feature = make_section(src, NORMAL, levels, doc=doc)
    n = np.array(NORMAL) / np.linalg.norm(NORMAL)
    checked = 0
    for sketch, level in zip(cagd.owned_sketches(feature), levels):
        for pts in _sketch_points(sketch):
            assert len(pts) >= 50
            xyz = np.array([[p.x, p.y, p.z] for p in pts])
            assert np.abs(xyz @ n - level).max() <= tol
            for p in pts:
                v = Part.Vertex(p)
                gap = v.distToShape(face)[0]
                # the B-rep's own edges are only within their tolerance of the surface
                # (hammer: edges 0.06, vertices 0.2): near them allow that, elsewhere tol
                assert gap <= tol or (gap <= brep_tol and v.distToShape(face.OuterWire)[0] <= brep_tol), gap
            checked += 1
    assert checked >= 3


@pytest.mark.parametrize("case", ["die", "hammer_face", "poles13x13"])
def test_sketch_bsplines_need_at_most_half_again_occs_poles(doc, case):
    """Every B-spline of the middle plane's sketch against what OCC's approximate (degree 3..5,
    C2, the same tolerance) needs for the same curve (the benchmark's comparison). Curves of
    more than 200 poles (chains longer than ``compact.MAX_SPANS``, written as they are) are
    left to the benchmark: OCC's approximation of them takes a minute (and needs more poles)."""
    from bench_section_e2e import NORMAL, _occ_poles, face_of, levels_across
    from freecad_cagd.app import make_section
    from freecad_cagd.app.section_compute import default_tolerance
    face = face_of(case)
    src = doc.addObject("Part::Feature", "Face")
    src.Shape = face
    level = levels_across(face, NORMAL, 3)[1]
    tol = default_tolerance([face])
    sketch = cagd.owned_sketches(make_section(src, NORMAL, [level], doc=doc))[0]
    curves = [g for g in sketch.Geometry if isinstance(g, Part.BSplineCurve) and g.NbPoles <= 200]
    assert curves
    for g in curves:
        occ = _occ_poles(g.toShape(), tol)
        assert g.NbPoles <= 1.5 * occ, (g.NbPoles, occ)


def test_box_section_is_four_lines_and_its_offsets_have_the_closed_forms(doc):
    from freecad_cagd.app import make_offset, make_section
    a, d = 2.5, 0.5
    box = doc.addObject("Part::Box", "Box")
    box.Length = box.Width = box.Height = a
    doc.recompute()
    sec = make_section(box, (1, 0, 0), [a / 2], doc=doc)
    sketch = cagd.owned_sketches(sec)[0]
    assert [type(g).__name__ for g in sketch.Geometry] == ["LineSegment"] * 4  # a corner starts a geometry
    assert sketch.Shape.Length == pytest.approx(4 * a, abs=1e-9)
    lengths = {}
    for join in ("sharp", "round"):
        before = {o.Name for o in doc.Objects}
        off = make_offset(sketch, d, side="both", join=join, doc=doc)
        out = [o for o in doc.Objects if o.TypeId == "Sketcher::SketchObject" and o.Name not in before]
        wires = sorted(w.Length for o in out for w in o.Shape.Wires)
        lengths[join] = wires
        assert "cusps from d = none" in off.CriticalDistances[0]  # a square has no cusp distance
        assert "collisions from d = %g" % (a / 2) in " ".join(off.CriticalDistances)  # collapses at a/2
    assert lengths["sharp"] == pytest.approx([4 * (a - 2 * d), 4 * (a + 2 * d)], abs=1e-7)
    assert lengths["round"] == pytest.approx([4 * (a - 2 * d), 4 * a + 2 * math.pi * d], abs=1e-7)


def test_json_gives_the_bspline_and_points_at_points_tol(tmp_path):
    from freecad_cagd.core import BSplineCurve
    proc = subprocess.run([sys.executable, "-m", "freecad_cagd", "section", "sample:bicubic", "--normal", "0", "0",
                           "1", "--offset", "0.3", "--json"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    dense = subprocess.run([sys.executable, "-m", "freecad_cagd", "section", "sample:bicubic", "--normal", "0", "0",
                            "1", "--offset", "0.3", "--points-tol", "0", "--json"], cwd=ROOT, capture_output=True,
                           text=True, timeout=120)
    comps = json.loads(proc.stdout)["planes"][0]["components"]
    dense_comps = json.loads(dense.stdout)["planes"][0]["components"]
    assert comps and all(c["kind"] != "point" for c in comps)
    from freecad_cagd.app.samples import sample_face
    face = sample_face("bicubic")
    tol = 1e-7 * face.BoundBox.DiagonalLength
    for c, cd in zip(comps, dense_comps):
        assert len(c["points"]) < len(cd["points"])
        s = c["bspline"]
        curve = BSplineCurve(s["degree"], np.repeat(s["knots"], s["mults"]), np.array(s["poles"]),
                             np.array(s["weights"]))
        u = np.linspace(s["knots"][0], s["knots"][-1], 60)
        pts = np.array([curve.evaluate(float(x)) for x in u])
        assert np.abs(pts[:, 2] - 0.3).max() <= tol
        assert max(Part.Vertex(FreeCAD.Vector(*p)).distToShape(face)[0] for p in pts) <= tol
        # how the curve was checked is said, and it is not claimed certified
        assert c["check"]["certified"] is False and c["check"]["points_per_span"] >= 5
        assert c["check"]["max_error"] <= CHAIN_SHARE * tol
        for p in cd["points"][::50]:  # --points-tol 0: on the surface within --tol
            assert Part.Vertex(FreeCAD.Vector(*p)).distToShape(face)[0] <= tol


@pytest.mark.parametrize("height", [0.3, 0.55, 0.8])
def test_closed_components_are_closed_bsplines_in_the_json(height):
    """``tests/data/spline.brep`` cut at three heights: its closed components' B-splines, built
    in FreeCAD from the JSON, are closed (OCC ``isClosed``: their ends within 1e-7; the last pole is
    the first) and lie on OCC's own section within the tolerance."""
    path = os.path.join(ROOT, "tests", "data", "spline.brep")
    shape = Part.read(path)
    level = shape.BoundBox.ZMin + height * shape.BoundBox.ZLength
    proc = subprocess.run([sys.executable, "-m", "freecad_cagd", "section", path, "--normal", "0", "0", "1",
                           "--level", repr(level), "--json"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    res = json.loads(proc.stdout)
    closed = [c for c in res["planes"][0]["components"] if c["kind"] == "closed"]
    assert closed
    occ = Part.Compound(shape.slice(FreeCAD.Vector(0, 0, 1), level))
    for c in closed:
        s = c["bspline"]
        assert s["poles"][0] == s["poles"][-1]
        curve = Part.BSplineCurve()
        curve.buildFromPolesMultsKnots([FreeCAD.Vector(*p) for p in s["poles"]], s["mults"], s["knots"], False,
                                       s["degree"], s["weights"])
        edge = curve.toShape()
        assert edge.isClosed()
        assert max(occ.distToShape(Part.Vertex(p))[0] for p in edge.discretize(80)) <= res["tolerance"]


@pytest.mark.parametrize("normal, level", [((0, 0, 1), 7.28675), ((1, 0.3, 0.2), 7.66869)])
def test_a_closed_section_sketch_is_one_closed_wire(doc, normal, level):
    """``tests/data/spline.brep``: where the B-spline face meets the planes at an angle, the
    section's branches end at the corner computed on each side (the tracer's point and the
    closed form's), 4e-7 apart, more than OpenCASCADE's 1e-7; the sketch's curves meet there
    exactly, so its one closed component is one closed wire, each curve still within the
    tolerance of the model (OCC ``distToShape``)."""
    src = doc.addObject("Part::Feature", "Spline")
    src.Shape = Part.read(os.path.join(ROOT, "tests", "data", "spline.brep"))
    doc.recompute()
    n = np.array(normal, float) / np.linalg.norm(normal)
    section = cagd.make_section(src, tuple(n), [level], doc=doc)
    assert "1 curves (1 closed)" in section.Report[0]
    sketch = cagd.owned_sketches(section)[0]
    wires = sketch.Shape.Wires
    assert len(wires) == 1 and wires[0].isClosed()
    tol = 1e-7 * src.Shape.BoundBox.DiagonalLength
    for e in sketch.Shape.Edges:
        assert max(src.Shape.distToShape(Part.Vertex(p))[0] for p in e.discretize(50)) <= tol


def test_a_closed_branch_written_as_one_compact_bspline_ends_where_it_starts(doc):
    """``sample:revolution`` cut by oblique planes: closed components without corners are one
    compact quintic B-spline each, fitted with its first point as its last too, so it is closed
    exactly (its end points equal, not only within rounding)."""
    src = cagd.make_sample("revolution", doc)
    n = np.array((1.0, 0.0, 0.3)) / np.linalg.norm((1.0, 0.0, 0.3))
    box = src.Shape.BoundBox
    c = np.array([[x, y, z] for x in (box.XMin, box.XMax) for y in (box.YMin, box.YMax)
                  for z in (box.ZMin, box.ZMax)]) @ n
    section = cagd.make_section(src, tuple(n), [float(v) for v in np.linspace(c.min(), c.max(), 12)[1:-1]], doc=doc)
    loops = [g for sk in cagd.owned_sketches(section) for g in sk.Geometry
             if isinstance(g, Part.BSplineCurve) and (g.StartPoint - g.EndPoint).Length < 1e-6]
    assert loops
    assert all(g.StartPoint == g.EndPoint for g in loops)


def test_meet_ends_closes_small_gaps_at_the_exact_end_and_leaves_large_ones():
    """A segment 3e-7 short of an arc's end moves onto it (the arc stays on its circle); a
    B-spline's end pole moves onto a segment's end; a gap above the limit and a whole circle
    are left as they are."""
    from freecad_cagd.app.chain_sketch import meet_ends
    V = FreeCAD.Vector
    arc = Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 1.0), 0.0, math.pi / 2)  # (1, 0) -> (0, 1)
    line = Part.LineSegment(V(0, 1 + 3e-7, 0), V(-2, 1, 0))
    spline = Part.BSplineCurve()
    spline.buildFromPolesMultsKnots([V(-2, 1 + 2e-7, 0), V(-3, 0, 0), V(-2, -1, 0)], [3, 3], [0, 1], False, 2)
    far = Part.LineSegment(V(-2, -1.5, 0), V(1, 2e-7, 0))  # 0.5 from the spline's end, 2e-7 from the arc's start
    geos = meet_ends([arc, line, spline, far], True, 1e-6)
    assert geos[1].StartPoint == arc.EndPoint and abs(arc.EndPoint.Length - 1.0) < 1e-15
    assert geos[2].StartPoint == geos[1].EndPoint == V(-2, 1, 0)
    assert (geos[3].StartPoint - geos[2].EndPoint).Length > 0.4  # too far: left
    assert geos[3].EndPoint == arc.StartPoint  # the closing junction, an arc's end
    circle = Part.Circle(V(5, 0, 0), V(0, 0, 1), 1.0)
    assert meet_ends([circle, Part.LineSegment(V(6, 0, 0), V(7, 0, 0))], True, 1e-6)[0] is circle
