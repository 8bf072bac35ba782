"""The built-in samples against the closed forms of the notes."""
import math
import random

import pytest

from freecad_cagd.app.samples import sample_face
from freecad_cagd.app.sources import load_shape
from freecad_cagd.core import samples as data
from freecad_cagd.core.errors import InputError


def test_bicubic_matches_the_notes_formulas():
    u_, v_, exprs = data.bicubic_expressions()
    surf = sample_face("bicubic").Surface
    rng = random.Random(7)
    for _ in range(50):
        u, v = rng.random(), rng.random()
        p = surf.value(u, v)
        truth = [float(e.subs({u_: u, v_: v})) for e in exprs]
        assert max(abs(a - b) for a, b in zip(p, truth)) < 1e-12


def test_die_interpolates_its_control_values_at_the_knots():
    d = data.die_surface_data()
    surf = sample_face("die").Surface
    us = [0.0, 1 / 3, 2 / 3, 1.0]
    vs = [data.T0, 1 / 3, 2 / 3, data.T4]
    for i, u in enumerate(us):
        for j, v in enumerate(vs):
            p = surf.value(u, v)
            assert max(abs(a - b) for a, b in zip(p, d["poles"][i][j])) < 1e-9
    assert len(surf.getUKnots()) == 4 and len(surf.getVKnots()) == 4  # 3 x 3 = 9 bilinear patches
    assert (surf.UDegree, surf.VDegree) == (1, 1)


def test_revolution_is_the_profile_turned_about_z():
    face = sample_face("revolution")
    rng = random.Random(3)
    for _ in range(40):
        t = rng.uniform(-2, 2)
        angle = rng.uniform(0, 2 * math.pi)
        x = (2 * t - 1) / (1 + t * t)
        z = (1 - t + t * t) / (2 + t + t * t)
        import FreeCAD
        import Part
        point = FreeCAD.Vector(x * math.cos(angle), x * math.sin(angle), z)
        assert Part.Vertex(point).distToShape(face)[0] < 1e-7


def test_sources_reject_bad_input(tmp_path):
    with pytest.raises(InputError):
        load_shape("sample:nope")
    with pytest.raises(InputError):
        load_shape(str(tmp_path / "missing.step"))
    bad = tmp_path / "bad.step"
    bad.write_text("this is not STEP")
    with pytest.raises(InputError):
        load_shape(str(bad))
    with pytest.raises(InputError):
        load_shape(str(tmp_path / "model.txt"))


def test_sources_read_what_freecad_writes(tmp_path):
    face = sample_face("bicubic")
    for suffix in (".step", ".brep", ".iges"):
        path = str(tmp_path / ("bicubic" + suffix))
        if suffix == ".brep":
            face.exportBrep(path)
        elif suffix == ".step":
            face.exportStep(path)
        else:
            face.exportIges(path)
        shape = load_shape(path)
        assert len(shape.Faces) == 1
        assert abs(shape.Faces[0].Area - face.Area) < 1e-6 * face.Area
