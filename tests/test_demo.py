"""The README's demo builds its document: sections of sample:die and their offsets, reopened."""
import FreeCAD

from freecad_cagd import demo
from freecad_cagd.app.ownership import owned_sketches


def test_demo_document_holds_sections_and_offsets(tmp_path):
    path = str(tmp_path / "demo.FCStd")
    lines = demo.build_document(path)
    assert any("sections of sample:die" in line for line in lines)
    doc = FreeCAD.openDocument(path)
    try:
        sections = [o for o in doc.Objects if hasattr(o, "LevelMode")]
        offsets = [o for o in doc.Objects if hasattr(o, "Join")]
        assert len(sections) == 1
        assert len(owned_sketches(sections[0])) == demo.PLANES["count"]
        assert len(offsets) == demo.PLANES["count"]
        for sketch in owned_sketches(sections[0]):
            assert sketch.Shape.Edges, sketch.Name
            n = sketch.Placement.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
            assert abs(abs(n.z) - 1.0) < 1e-9  # the sketch lies on its plane z = level
        for off in offsets:
            assert len(owned_sketches(off)[0].Shape.Edges) >= 2  # both sides
    finally:
        FreeCAD.closeDocument(doc.Name)
