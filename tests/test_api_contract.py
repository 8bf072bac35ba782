"""The make_* API contract: what the docstrings promise is accepted; numbers given as text,
non-integral counts, deleted objects and objects of another document are refused with an
InputError that says so, and the document is unchanged after a refusal."""
import FreeCAD
import numpy as np
import Part
import pytest

import freecad_cagd.app as cagd
from freecad_cagd.core.errors import InputError


@pytest.fixture
def scene():
    doc = FreeCAD.newDocument("Contract")
    other = FreeCAD.newDocument("Elsewhere")
    box = doc.addObject("Part::Feature", "Box")
    box.Shape = Part.makeBox(10, 10, 10)
    die = cagd.make_sample("die", doc)
    gone = doc.addObject("Part::Feature", "Gone")
    gone.Shape = Part.makeBox(1, 1, 1)
    doc.removeObject("Gone")
    doc.recompute()
    yield doc, other, box, die, gone
    FreeCAD.closeDocument(doc.Name)
    FreeCAD.closeDocument(other.Name)


def names(doc):
    return sorted(o.Name for o in doc.Objects)


@pytest.mark.parametrize("kwargs, words", [
    (dict(normal=(1, 0, 0), levels="12"), "got the text '12'"),
    (dict(normal=(1, 0, 0), levels=[True]), "got True"),
    (dict(normal=(1, 0, 0), start=0, step=1, count=2.5), "whole number"),
    (dict(normal=(1, 0, 0), start=0, step=1e-6, count=10 ** 6), "more than the limit"),
    (dict(normal="x", levels=[1]), "three numbers"),
    (dict(normal=(1, 0, 0), levels=[-100], tol="1e-3"), "got the text"),
    (dict(plane=("BOX", "Face77"), levels=[1]), "has no Face77"),
])
def test_make_section_refusals_change_nothing(scene, kwargs, words):
    doc, other, box, die, _ = scene
    if "plane" in kwargs:
        kwargs = dict(kwargs, plane=(box, kwargs["plane"][1]))
    before = names(doc)
    with pytest.raises(InputError) as info:
        cagd.make_section(die, **kwargs)
    assert words in str(info.value)
    assert names(doc) == before


def test_deleted_objects_and_other_documents(scene):
    doc, other, box, die, gone = scene
    before, before_other = names(doc), names(other)
    for call in (lambda: cagd.make_section(gone, (1, 0, 0), levels=[0.5]),
                 lambda: cagd.make_implicit_database(gone),
                 lambda: cagd.make_offset_surface_section(gone, (0, 0, 1), level=0.5, distance=0.1)):
        with pytest.raises(InputError) as info:
            call()
        assert "deleted" in str(info.value)
    with pytest.raises(InputError) as info:
        cagd.make_section(box, (1, 0, 0), levels=[5], doc=other)
    assert "belongs to document" in str(info.value)
    with pytest.raises(InputError) as info:
        cagd.make_section("Box", (1, 0, 0), levels=[5])
    assert "is text, not a document object" in str(info.value)
    section = cagd.make_section(box, (1, 0, 0), levels=[5])
    sketch = cagd.owned_sketches(section)[0]
    middle = names(doc)
    for call, words in ((lambda: cagd.make_offset(sketch, "5"), "got the text"),
                        (lambda: cagd.make_offset(sketch, 1, doc=other), "belongs to document")):
        with pytest.raises(InputError) as info:
            call()
        assert words in str(info.value)
    assert names(doc) == middle and names(other) == before_other
    doc.removeObject(sketch.Name)
    with pytest.raises(InputError) as info:
        cagd.make_offset(sketch, 1)
    assert "deleted" in str(info.value)
    assert set(before) <= set(names(doc))


@pytest.mark.parametrize("form", ["object", "pair", "list", "shape"])
def test_implicit_database_of_any_object_with_faces(scene, form):
    """The database of the box's faces: each entry's equation vanishes on points of its face
    sampled by OCC (an independent truth: the face's own surface)."""
    doc, other, box, die, _ = scene
    source = {"object": box, "pair": (box, "Face3"), "list": [box, (die, "Face1")],
              "shape": box.Shape}[form]
    db = cagd.make_implicit_database(source, doc)
    from freecad_cagd.app.implicit_database import entries_of
    from freecad_cagd.core.implicit.residuals import normalised_residuals
    entries = entries_of(db)
    assert len(entries) == {"object": 6, "pair": 1, "list": 15, "shape": 6}[form]
    faces = {"object": box.Shape.Faces, "pair": [box.Shape.Face3], "shape": box.Shape.Faces,
             "list": box.Shape.Faces}[form]
    for face in faces:
        u0, u1, v0, v1 = face.ParameterRange
        pts = np.array([tuple(face.valueAt(u0 + (u1 - u0) * a, v0 + (v1 - v0) * b))
                        for a in (0.1, 0.5, 0.9) for b in (0.2, 0.7)])
        best = min(float(np.max(normalised_residuals(e.equation_poly(), pts))) for e in entries)
        assert best < 1e-9


def test_timeout_ends_every_make_and_leaves_nothing(scene):
    """``timeout=`` is the API's --timeout: the same budget ends the call with an InputError
    naming the time limit, and the document is as it was."""
    doc, other, box, die, _ = scene
    before = names(doc)
    section = cagd.make_section(box, (1, 0, 0), levels=[5])
    made = names(doc)
    calls = [lambda: cagd.make_section(die, (0.3, 0.2, 1), levels=[40 + k for k in range(40)], timeout=1e-6),
             lambda: cagd.make_offset(cagd.owned_sketches(section)[0], 1.0, timeout=1e-6),
             lambda: cagd.make_offset_surface_section(die, (0, 0, 1), level=60, distance=2, timeout=1e-6),
             lambda: cagd.make_implicit_database(die, doc, timeout=1e-6),
             lambda: cagd.make_topology_sketch("(x^2+y^2-1)*(x-y^3)", doc=doc, timeout=1e-6),
             lambda: cagd.compute_sections(die.Shape, (1, 0, 0), [-100], timeout=1e-6)]
    for call in calls:
        with pytest.raises(InputError) as info:
            call()
        assert "time limit of 1e-06 s reached" in str(info.value)
        assert names(doc) == made
    assert set(before) < set(made)
