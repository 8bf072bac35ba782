"""Labels name their own quantity even when FreeCAD makes duplicates unique, properties carry
units, and FreeCAD's exception dicts become sentences (real FreeCAD, headless)."""
import re

import pytest

import FreeCAD

from freecad_cagd.app import make_offset, make_sample, make_section, owned_sketches
from freecad_cagd.app.labels import plane
from freecad_cagd.core import InputError
from freecad_cagd.app.sources import load_shape


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("Labels")
    yield d
    FreeCAD.closeDocument(d.Name)


def _number_after(label, prefix):
    """The number written right after ``prefix`` in ``label`` (independent parse of the text)."""
    m = re.search(re.escape(prefix) + r"(-?[0-9.]+(?:e[-+]?[0-9]+)?) mm", label)
    assert m, (label, prefix)
    return float(m.group(1))


def test_two_sections_and_two_offsets_at_the_same_value_keep_their_numbers(doc):
    die = make_sample("die", doc)
    first = make_section(die, normal=(1, 0, 0), levels=[-100], doc=doc)
    second = make_section(die, normal=(1, 0, 0), levels=[-100], doc=doc)
    labels = [first.Label, second.Label] + [s.Label for f in (first, second) for s in owned_sketches(f)]
    assert len(set(labels)) == 4  # FreeCAD kept them unique ...
    for label in labels:          # ... and every one still says x = -100 mm and names the die
        assert _number_after(label, "x = ") == -100.0, label
        assert "(Sample die)" in label and not label.rstrip("0123456789").endswith("-10")
    sketches = owned_sketches(first) + owned_sketches(second)
    offsets = [make_offset(sk, 5.0, side="both", doc=doc) for sk in sketches[:2]]
    offsets.append(make_offset(sketches[0], 5.0, side="both", doc=doc))  # same source, same distance
    labels = [o.Label for o in offsets] + [owned_sketches(o)[0].Label for o in offsets]
    assert len(set(labels)) == len(labels)
    for label in labels:
        assert label.startswith(("Offset 5 mm both (", "Offset sketch 5 mm both (")), label
        assert _number_after(label, "x = ") == -100.0, label
    assert "Section sketch x = -100 mm (Sample die)" in offsets[0].Label


def test_labels_follow_changes_but_not_over_a_users_name(doc):
    die = make_sample("die", doc)
    sec = make_section(die, normal=(0, 0, 1), start=40, step=5, count=3, doc=doc)
    assert sec.Label == "Sections z = 40 mm ... 50 mm, 3 levels (Sample die)"
    assert [s.Label for s in owned_sketches(sec)] == [
        "Section sketch z = %d mm (Sample die)" % z for z in (40, 45, 50)]
    off = make_offset(owned_sketches(sec)[0], 2.5, side="left", doc=doc)
    off.Distance = "0.1 in"  # unit input: 2.54 mm
    doc.recompute()
    assert abs(off.Distance.Value - 2.54) < 1e-12
    assert off.Label.startswith("Offset 2.54 mm left (Section sketch z = 40 mm")
    off.Label = "Roughing pass"
    off.Distance = 3.0
    doc.recompute()
    assert off.Label == "Roughing pass"
    assert owned_sketches(off)[0].Label.startswith("Offset sketch 3 mm left (")


def test_plane_text_of_an_oblique_normal():
    assert plane((0.6, -0.8, 0.0), 5.0) == "0.6x - 0.8y = 5 mm"
    assert plane((0.0, -1.0, 0.0), 5.0) == "y = -5 mm"


def test_units_on_the_properties(doc):
    die = make_sample("die", doc)
    sec = make_section(die, normal=(0, 0, 1), start=40, step=5, count=2, tol=1e-4, doc=doc)
    assert sec.getTypeIdOfProperty("Start") == "App::PropertyDistance"
    assert sec.getTypeIdOfProperty("Tolerance") == "App::PropertyLength"
    assert str(sec.Start.Unit) == str(FreeCAD.Units.Length)
    off = make_offset(owned_sketches(sec)[0], 5.0, doc=doc)
    assert off.getTypeIdOfProperty("Distance") == "App::PropertyLength"
    assert off.getDocumentationOfProperty("Distance") == "Offset distance d > 0"


def test_a_broken_step_file_is_one_sentence_naming_it(tmp_path):
    bad = tmp_path / "broken.step"
    bad.write_text("ISO-10303-21;\nHEADER;garbage\n")
    with pytest.raises(InputError) as err:
        load_shape(str(bad))
    text = str(err.value)
    assert text == "cannot read %s: it is not a valid STEP file (Error in reading STEP)" % bad
    assert "{" not in text and "sclassname" not in text


def test_old_documents_get_unit_properties_with_their_values(tmp_path):
    import os
    import shutil
    src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "legacy_main_13a31c2.FCStd")
    path = str(tmp_path / "legacy.FCStd")
    shutil.copy(src, path)
    old = FreeCAD.openDocument(path)
    try:
        kinds = {}
        for obj in old.Objects:
            for name in ("Start", "Step", "Tolerance", "Distance", "Level"):
                if obj.TypeId == "Part::FeaturePython" and name in obj.PropertiesList:
                    kinds.setdefault(name, set()).add(obj.getTypeIdOfProperty(name))
        assert kinds["Start"] == kinds["Step"] == kinds["Level"] == {"App::PropertyDistance"}
        assert kinds["Tolerance"] == kinds["Distance"] == {"App::PropertyLength"}
        old.recompute()
        assert [o.Name for o in old.Objects if not o.isValid()] == []
    finally:
        FreeCAD.closeDocument(old.Name)
