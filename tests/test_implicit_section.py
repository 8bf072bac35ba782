"""Implicit section path (H restricted to the plane, trimmed by inversion) against the parametric path."""
import numpy as np

import freecad_cagd  # noqa: F401
import FreeCAD  # noqa: F401

from freecad_cagd.app.samples import sample_face
from freecad_cagd.app.section_compute import compute_sections, default_tolerance
from freecad_cagd.app.implicit_database import patches_of_face
from freecad_cagd.core.implicit import database as cdb
from freecad_cagd.core.implicit.section import section_patch_implicit
from freecad_cagd.core.sections.exact_path import exact_section
from freecad_cagd.core.sections.patch import height_of


def _dist_to_polyline(points, poly):
    a, b = poly[:-1], poly[1:]
    ab = b - a
    out = []
    for p in points:
        w = np.clip(((p - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-300), 0, 1)
        out.append(np.min(np.linalg.norm(a + w[:, None] * ab - p, axis=1)))
    return np.array(out)


def assert_implicit_sections_match_parametric(face, offsets):
    """The implicit path (H restricted to each plane, trimmed by the inversion) gives the
    parametric path's sections: same kinds, same lengths, points within 2 tol, and never
    quietly falls back to the parametric path. Returns both lists of sections."""
    tol = default_tolerance([face])
    implicit = compute_sections(face, (0, 0, 1), offsets, method="implicit")
    parametric = compute_sections(face, (0, 0, 1), offsets)
    for a, b in zip(implicit, parametric):
        assert not [m for m in a.messages if "parametric path used" in m], a.messages
        assert [c.kind for c in a.components] == [c.kind for c in b.components]
        for ca, cb in zip(a.components, b.components):
            assert abs(ca.length - cb.length) < 1e-5 * cb.length
            assert _dist_to_polyline(ca.points, cb.points).max() < 2 * tol
    return implicit, parametric


def test_die_sections_implicit_equal_parametric_without_fallbacks():
    die = sample_face("die")
    bb = die.BoundBox
    assert_implicit_sections_match_parametric(die, list(np.linspace(bb.ZMin, bb.ZMax, 14)[1:-1]))


def test_patch_level_uses_the_implicit_path_with_database_entries():
    die = sample_face("die")
    patches = patches_of_face(die)
    entries = [cdb.make_entry(p) for p in patches]
    bb = die.BoundBox
    d = float(0.3 * bb.ZMin + 0.7 * bb.ZMax)
    implicit_used = 0
    for patch, entry in zip(patches, entries):
        hf = height_of(patch.Pw, (0, 0, 1))
        if not hf.hmin <= d <= hf.hmax:
            continue
        pls, iso, sing, msgs = section_patch_implicit(patch, (0, 0, 1), d, 1e-9, database_entry=entry)
        ref = exact_section(hf, d, 1e-9)[0]
        if not msgs:
            implicit_used += 1
        assert len(pls) == len(ref)
        ends = sorted(tuple(np.round(e, 5)) for pl in pls for e in (pl[0], pl[-1]))
        ref_ends = sorted(tuple(np.round(e, 5)) for pl in ref for e in (pl[0], pl[-1]))
        assert ends == ref_ends
        pts = patch.evaluate(pls[0][:, 0], pls[0][:, 1])
        assert np.abs(pts[:, 2] - d).max() < 1e-6  # parameters of points on the plane
    assert implicit_used >= 1


def test_plane_missing_the_patch_gives_nothing():
    patch = patches_of_face(sample_face("die"))[0]
    pls, iso, sing, msgs = section_patch_implicit(patch, (0, 0, 1), 1e4, 1e-9)
    assert pls == [] and iso == [] and sing == []
