"""The README's demo builds its document: sections of sample:die and their offsets, reopened."""
import FreeCAD

from freecad_cagd import demo


def test_demo_document_holds_sections_and_offsets(tmp_path):
    path = str(tmp_path / "demo.FCStd")
    lines = demo.build_document(path)
    assert any("sections of sample:die" in line for line in lines)
    doc = FreeCAD.openDocument(path)
    try:
        sections = [o for o in doc.Objects if hasattr(o, "SketchNames")]
        offsets = [o for o in doc.Objects if hasattr(o, "SketchName")]
        assert len(sections) == 1
        assert len(sections[0].SketchNames) == demo.PLANES["count"]
        assert len(offsets) == demo.PLANES["count"]
        for sketch_name in sections[0].SketchNames:
            sketch = doc.getObject(sketch_name)
            assert sketch.Shape.Edges, sketch_name
            n = sketch.Placement.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
            assert abs(abs(n.x) - 1.0) < 1e-9  # the sketch lies on its plane x = d
        for off in offsets:
            assert len(doc.getObject(off.SketchName).Shape.Edges) >= 2  # both sides
    finally:
        FreeCAD.closeDocument(doc.Name)
