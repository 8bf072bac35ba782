"""A document saved by main at 13a31c2 (before issue 10's layout: proxies in
``app.offset_feature``, sketches tracked by name in ``SketchNames``/``SketchName``,
``Offsets``/``OffsetMode`` and the offset-surface section's ``Offset``) opens with the
current code, migrates, recomputes and gives the sections, offsets and topology that
the old code computed (``tests/data/legacy_main_13a31c2.json``, written by the old code
itself: see ``tests/data/make_legacy_main_13a31c2.py``)."""
import json
import os
import re
import shutil
import zipfile

import pytest

import FreeCAD

from freecad_cagd.app.ownership import owned_sketches

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
# relative: old sketches were refits, new ones the section chains, both within the section
# tolerance (1e-7 of the model size) of the true curve, so lengths agree to a few tolerances
LENGTH_TOL = 1e-5


@pytest.fixture(scope="module")
def legacy(tmp_path_factory):
    """(document opened from a copy of the legacy file and recomputed, expected numbers)."""
    path = str(tmp_path_factory.mktemp("legacy") / "legacy.FCStd")
    shutil.copy(os.path.join(DATA, "legacy_main_13a31c2.FCStd"), path)
    with open(os.path.join(DATA, "legacy_main_13a31c2.json")) as fh:
        expected = json.load(fh)
    doc = FreeCAD.openDocument(path)
    for obj in doc.Objects:
        obj.touch()
    doc.recompute()
    yield doc, expected
    FreeCAD.closeDocument(doc.Name)


def _saved_properties():
    """{object name: [property names]} and the proxy classes as the legacy file stores them."""
    with zipfile.ZipFile(os.path.join(DATA, "legacy_main_13a31c2.FCStd")) as z:
        xml = z.read("Document.xml").decode()
    data = xml[xml.index("<ObjectData"):]
    props = {}
    for block in re.split(r'<Object name="', data)[1:]:
        name = block[:block.index('"')]
        props[name] = re.findall(r'<Property name="(\w+)"', block)
    return props, re.findall(r'module="([\w.]+)" class="(\w+)"', data)


def test_the_file_is_in_the_old_layout(legacy):
    _, expected = legacy
    props, proxies = _saved_properties()
    assert {"SketchNames", "Offsets", "OffsetMode"} <= set(props[expected["family"]["name"]])
    assert "SketchName" in props[expected["offset"]["name"]]
    assert {"SketchName", "Offset"} <= set(props[expected["ball"]["name"]])
    assert "SketchName" in props[expected["topology"]["name"]]
    assert ("freecad_cagd.app.offset_feature", "OffsetSurfaceSectionFeature") in proxies


def _assert_same_sketch(sketch, numbers, split_at_kinks=False):
    """Same geometry and edge counts (at least as many with ``split_at_kinks``: the offset of
    a source whose kinks the old refit smoothed has one more geometry per kink), length,
    placement."""
    edges = sketch.Shape.Edges
    if split_at_kinks:
        assert sketch.GeometryCount >= numbers["geometry"] and len(edges) >= numbers["edges"], sketch.Name
    else:
        assert sketch.GeometryCount == numbers["geometry"], sketch.Name
        assert len(edges) == numbers["edges"], sketch.Name
    assert sum(1 for g in sketch.Geometry if g.TypeId == "Part::GeomPoint") == numbers["points"]
    length = sum(e.Length for e in edges)
    assert abs(length - numbers["length"]) <= LENGTH_TOL * max(1.0, numbers["length"]), sketch.Name
    assert (sketch.Placement.Base - FreeCAD.Vector(*numbers["base"])).Length < 1e-9
    assert all(abs(a - b) < 1e-12 for a, b in zip(sketch.Placement.Rotation.Q, numbers["rotation"]))


def test_every_object_recomputes(legacy):
    doc, _ = legacy
    assert [o.Name for o in doc.Objects if not o.isValid()] == []
    assert all(o.Proxy is not None for o in doc.Objects if o.TypeId == "Part::FeaturePython")


def test_section_family_migrates_and_gives_the_same_sections(legacy):
    doc, expected = legacy
    for key in ("family", "ranged"):
        want = expected[key]
        feature = doc.getObject(want["name"])
        props = feature.PropertiesList
        assert "SketchNames" not in props and "Offsets" not in props and "OffsetMode" not in props
        assert feature.LevelMode == want["mode"]
        sketches = owned_sketches(feature)
        assert [s.OwnerIndex for s in sketches] == list(range(len(want["sketches"])))
        for sketch, numbers in zip(sketches, want["sketches"]):
            _assert_same_sketch(sketch, numbers)
        assert len(sketches) == len(want["sketches"])
    family = doc.getObject(expected["family"]["name"])
    assert list(family.Levels) == expected["family"]["offsets"]
    # the old shape held polylines (81 edges); now one edge per sketch geometry
    assert expected["family"]["shape_edges"] == 81
    assert len(family.Shape.Edges) == sum(s.GeometryCount for s in owned_sketches(family))
    assert abs(family.Shape.Length - expected["family"]["shape_length"]) < LENGTH_TOL * family.Shape.Length
    assert [r.split(":")[0] for r in family.Report] == ["level = -300", "level = -200", "level = -100"]
    ranged = doc.getObject(expected["ranged"]["name"])
    assert [ranged.Start, ranged.Step, ranged.Count] == expected["ranged"]["range"]
    assert ranged.getEditorMode("Levels") == ["Hidden"] and ranged.getEditorMode("Start") == []
    assert family.getEditorMode("Start") == ["Hidden"] and family.getEditorMode("Levels") == []


def test_offset_and_offset_surface_section_give_the_same_curves(legacy):
    doc, expected = legacy
    offset = doc.getObject(expected["offset"]["name"])
    assert "SketchName" not in offset.PropertiesList
    assert offset.Source.Name == expected["offset"]["source"]
    (sketch,) = owned_sketches(offset)
    _assert_same_sketch(sketch, expected["offset"]["sketch"], split_at_kinks=True)
    # The old code reported a cusp distance of about 2e7 mm on one side, read from its smooth
    # refit; the source (the die at x = -100) is three straight spans meeting at kinks of
    # about 3e-6 rad (3-point curvature of its true points: about 1e-11 along the spans),
    # so neither side has a radius of curvature the tolerance can see. On the right the kinks bend
    # it by about 2e-4 mm over its 134 mm (above the tolerance, 1.5e-5): the largest empty disc
    # tangent at its end there touches its other end, at a radius of about 5e7 mm.
    assert expected["offset"]["first_critical"][1] > 1e6
    assert offset.FirstCritical[0] == -1.0 and offset.FirstCritical[1] > 1e7
    ball = doc.getObject(expected["ball"]["name"])
    assert type(ball.Proxy).__name__ == "OffsetSurfaceSectionFeature"
    assert "Offset" not in ball.PropertiesList and "SketchName" not in ball.PropertiesList
    assert ball.Level == expected["ball"]["level"] and ball.Distance == expected["ball"]["distance"]
    (sketch,) = owned_sketches(ball)
    _assert_same_sketch(sketch, expected["ball"]["sketch"])


def test_curve_topology_gives_the_same_graph(legacy):
    doc, expected = legacy
    feature = doc.getObject(expected["topology"]["name"])
    (sketch,) = owned_sketches(feature)
    assert sketch.Name == expected["topology"]["sketch_name"]
    report = json.loads(feature.TopologyReport)
    assert {k: report[k] for k in expected["topology"]["report"]} == expected["topology"]["report"]
    _assert_same_sketch(sketch, expected["topology"]["sketch"])


def test_migrated_document_saves_and_reopens(legacy, tmp_path):
    doc, expected = legacy
    path = str(tmp_path / "migrated.FCStd")
    doc.saveCopy(path)
    again = FreeCAD.openDocument(path)
    try:
        family = again.getObject(expected["family"]["name"])
        assert [s.Name for s in owned_sketches(family)] == \
            [s.Name for s in owned_sketches(doc.getObject(family.Name))]
        family.Levels = [-250.0]
        again.recompute()
        assert family.isValid() and len(owned_sketches(family)) == 1
    finally:
        FreeCAD.closeDocument(again.Name)
