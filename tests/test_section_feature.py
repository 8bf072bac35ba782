"""The "CAGD Section" feature and the ``section`` command line, in real FreeCAD documents."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.core.errors import InputError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _sketch_points_3d(sketch):
    """Points along the sketch's curves, in global coordinates."""
    out = []
    for g in sketch.Geometry:
        if hasattr(g, "discretize"):
            for p in g.toShape().discretize(20) if hasattr(g, "toShape") else g.discretize(20):
                out.append(sketch.Placement.multVec(p))
    return out


def test_make_section_creates_sketches_on_their_planes(doc):
    from freecad_cagd.app import make_sample, make_section
    src = make_sample("die", doc)
    normal = np.array([0.2, 0.1, 1.0]) / np.linalg.norm([0.2, 0.1, 1.0])
    feature = make_section(src, normal=tuple(normal), offsets=[55.0, 60.0, 500.0])
    assert feature.isValid()
    sketches = [doc.getObject(n) for n in feature.SketchNames]
    assert len(sketches) == 3
    face = src.Shape.Faces[0]
    for sk, d in zip(sketches[:2], (55.0, 60.0)):
        z = sk.Placement.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
        assert np.allclose([z.x, z.y, z.z], normal, atol=1e-12)
        assert sk.GeometryCount >= 1
        assert all(c.Type == "Block" for c in sk.Constraints) and len(sk.Constraints) == sk.GeometryCount
        pts = _sketch_points_3d(sk)
        assert pts
        for p in pts[::5]:
            assert abs(normal @ np.array([p.x, p.y, p.z]) - d) < 1e-6
            assert Part.Vertex(p).distToShape(face)[0] < 1e-3
    assert sketches[2].GeometryCount == 0  # plane misses: empty sketch and a message
    assert "misses" in feature.Report[2]
    assert "1 curves" in feature.Report[0]
    assert feature.Shape.Edges


def test_recompute_on_change_and_save_reopen(tmp_path):
    from freecad_cagd.app import make_sample, make_section
    doc = FreeCAD.newDocument("SectionSave")
    src = make_sample("bicubic", doc)
    feature = make_section(src, normal=(0, 0, 1), start=-0.3, step=0.2, count=4)
    assert len(feature.SketchNames) == 4
    feature.Count = 2
    doc.recompute()
    assert len(feature.SketchNames) == 2 and len([o for o in doc.Objects if o.TypeId == "Sketcher::SketchObject"]) == 2
    path = str(tmp_path / "section.FCStd")
    feature_name = feature.Name
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    reopened = FreeCAD.openDocument(path)
    try:
        f = reopened.getObject(feature_name)
        assert f.Proxy is not None and len(f.Report) == 2
        f.OffsetMode = "List"
        f.Offsets = [0.1, 0.2, 0.3]
        reopened.recompute()
        assert f.isValid() and len(f.SketchNames) == 3 and len(f.Report) == 3
        assert all(reopened.getObject(n).GeometryCount >= 1 for n in f.SketchNames)
    finally:
        FreeCAD.closeDocument(reopened.Name)


def test_plane_from_a_planar_face(doc):
    from freecad_cagd.app import make_sample, make_section
    src = make_sample("die", doc)
    plane = doc.addObject("Part::Feature", "Cutter")
    plane.Shape = Part.makePlane(10, 10, FreeCAD.Vector(0, 0, 60), FreeCAD.Vector(0, 0, 1))
    feature = make_section((src, ["Face1"]), plane=(plane, "Face1"), offsets=[0.0, 5.0])
    assert [r.split(":")[0] for r in feature.Report] == ["d = 60", "d = 65"]


@pytest.mark.parametrize("kwargs,text", [
    ({"normal": (0, 0, 0)}, "zero vector"),
    ({"offsets": [float("nan")]}, "finite"),
    ({"offsets": [1.0], "tol": 0.0}, "> 0"),
    ({"offsets": None}, "no plane offsets"),
    ({"offsets": None, "start": 1.0, "step": 0.0, "count": 3}, "step must not be 0"),
    ({"offsets": None, "start": 1.0, "step": 1.0, "count": 0}, "at least 1"),
    ({"start": 1.0, "step": 1.0, "count": 2}, "not both"),
])
def test_bad_input_leaves_the_document_unchanged(doc, kwargs, text):
    from freecad_cagd.app import make_sample, make_section
    src = make_sample("die", doc)
    before = [o.Name for o in doc.Objects]
    args = {"offsets": [60.0]}
    args.update(kwargs)
    with pytest.raises(InputError, match=text):
        make_section(src, **args)
    assert [o.Name for o in doc.Objects] == before


def test_bad_sources(doc):
    from freecad_cagd.app import make_sample, make_section
    src = make_sample("die", doc)
    line = doc.addObject("Part::Feature", "Line")
    line.Shape = Part.makeLine(FreeCAD.Vector(), FreeCAD.Vector(1, 0, 0))
    before = [o.Name for o in doc.Objects]
    for source, text in (((src, "Edge1"), "not a face"), (line, "no faces"), (None, "no faces"),
                         ((src, "Face7"), "no Face7")):
        with pytest.raises(InputError, match=text):
            make_section(source, offsets=[60.0])
    assert [o.Name for o in doc.Objects] == before


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "freecad_cagd", "section"] + list(args), cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)


def test_cli_json_fcstd_and_svg(tmp_path):
    out, svg = str(tmp_path / "die.FCStd"), str(tmp_path / "die.svg")
    proc = _cli("sample:die", "--normal", "0", "0", "2", "--offset", "55", "60", "999", "--json",
                "--out", out, "--svg", svg)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert [p["offset"] for p in data["planes"]] == [55.0, 60.0, 999.0]
    assert data["seconds"] > 0
    comp = data["planes"][0]["components"][0]
    assert comp["kind"] == "open" and comp["length"] > 10
    assert all(abs(p[2] - 55.0) < 1e-9 for p in comp["points"])
    assert data["planes"][2]["components"] == [] and data["planes"][2]["messages"]
    drawn = open(svg).read()  # one polyline per curve component (a straight one needs only its end points)
    assert drawn.count("<polyline") == sum(c["kind"] != "point" for p in data["planes"] for c in p["components"]) > 0
    reopened = FreeCAD.openDocument(out)
    try:
        feature = reopened.getObject(data["out"]["feature"])
        sketches = [reopened.getObject(n) for n in feature.SketchNames]
        assert len(sketches) == 3
        assert [round(s.Placement.Base.z, 9) for s in sketches] == [55.0, 60.0, 999.0]
        assert sketches[0].GeometryCount >= 1
    finally:
        FreeCAD.closeDocument(reopened.Name)


@pytest.mark.parametrize("args,text", [
    (["sample:die", "--normal", "0", "0", "0", "--offset", "1"], "zero vector"),
    (["sample:die", "--normal", "0", "0", "1", "--offset", "nan"], "finite"),
    (["sample:die", "--normal", "0", "0", "1", "--offset", "inf"], "finite"),
    (["sample:die", "--normal", "0", "0", "1", "--offset", "1", "--tol", "0"], "> 0"),
    (["/nonexistent/x.step", "--normal", "0", "0", "1", "--offset", "1"], "no such file"),
    (["sample:die", "--normal", "0", "0", "1", "--offset", "1", "--out", "/nonexistent/x.FCStd"], "cannot write"),
])
def test_cli_bad_input_exit_2(args, text):
    proc = _cli(*args)
    assert proc.returncode == 2
    assert text in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_cli_unreadable_file(tmp_path):
    bad = tmp_path / "junk.step"
    bad.write_text("this is not STEP\n")
    proc = _cli(str(bad), "--normal", "0", "0", "1", "--offset", "1")
    assert proc.returncode == 2 and proc.stderr.startswith("error:")


def test_isolated_and_singular_points_become_sketch_points(doc):
    from freecad_cagd.app import make_section
    from test_section_special import bump_face, saddle_face
    bump = doc.addObject("Part::Feature", "Bump")
    bump.Shape = bump_face()
    saddle = doc.addObject("Part::Feature", "Saddle")
    saddle.Shape = saddle_face()
    top = make_section(bump, normal=(0, 0, 1), offsets=[0.25])
    sketch = doc.getObject(top.SketchNames[0])
    assert [g.TypeId for g in sketch.Geometry] == ["Part::GeomPoint"]
    p = sketch.Placement.multVec(FreeCAD.Vector(sketch.Geometry[0].X, sketch.Geometry[0].Y, 0))
    assert (p - FreeCAD.Vector(5, 5, 0.25)).Length < 1e-9
    assert "1 isolated points" in top.Report[0]
    cross = make_section(saddle, normal=(0, 0, 1), offsets=[0.0])
    sketch = doc.getObject(cross.SketchNames[0])
    kinds = sorted(g.TypeId for g in sketch.Geometry)
    assert kinds.count("Part::GeomPoint") == 1 and len(kinds) == 5
    assert "1 singular points" in cross.Report[0]


def test_datum_plane_drives_the_planes(doc):
    from freecad_cagd.app import make_sample, make_section
    src = make_sample("die", doc)
    plane = doc.addObject("App::Plane", "Datum")
    plane.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 60), FreeCAD.Rotation())
    feature = make_section(src, plane=plane, offsets=[0.0, 5.0])
    assert [r.split(":")[0] for r in feature.Report] == ["d = 60", "d = 65"]
    plane.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 62), FreeCAD.Rotation())
    doc.recompute()
    assert [r.split(":")[0] for r in feature.Report] == ["d = 62", "d = 67"]
    sketch = doc.getObject(feature.SketchNames[1])
    assert abs(sketch.Placement.Base.z - 67.0) < 1e-9
