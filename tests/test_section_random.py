"""Sections of 100 random B-spline faces and the samples against OpenCASCADE's Shape.slice.

Per face three planes with random normals and offsets: the number of wires must
equal Shape.slice's; where they differ the true count comes from a dense sign grid
of n.S - d on the parameter rectangle (``section_cases.sampled_component_count``),
and ours must equal it. Sampled output points are checked against the plane and
against the face with ``distToShape``.
"""
import numpy as np
import pytest

import FreeCAD
import Part

from section_cases import random_face, sampled_component_count


def surface_distance(face, p):
    """Distance of p to the face: ``distToShape``; where that reports more than the
    point's orthogonal projection on the surface (``Surface.parameter``, OCC's
    GeomAPI_ProjectPointOnSurf) inside the face, the projection distance (BRepExtrema
    misses the minimum on some narrow rational patches)."""
    v = FreeCAD.Vector(*p)
    d = Part.Vertex(v).distToShape(face)[0]
    if d > 1e-9:
        u, w = face.Surface.parameter(v)
        if face.isPartOfDomain(u, w):
            d = min(d, (face.Surface.value(u, w) - v).Length)
    return d


def _check_points(face, section, normal, tol):
    worst = 0.0
    for comp in section.components:
        pts = comp.points
        for p in pts[np.linspace(0, len(pts) - 1, min(len(pts), 6)).astype(int)]:
            worst = max(worst, abs(float(np.dot(normal, p)) - section.offset))
            worst = max(worst, surface_distance(face, p))
    assert worst <= tol, worst


def _compare(face, normal, offsets, log):
    from freecad_cagd.app.section_compute import compute_sections, default_tolerance
    tol = default_tolerance([face])
    sections = compute_sections(face, normal, offsets)
    for sec in sections:
        ours = sum(1 for c in sec.components if c.kind != "point")
        occ = len(face.slice(FreeCAD.Vector(*normal), sec.offset))
        if ours != occ:
            truth = sampled_component_count(face, normal, sec.offset)
            log.append((ours, occ, truth))
            assert ours == truth, (ours, occ, truth, sec.offset)
        _check_points(face, sec, normal, tol)
    return sections


def test_hundred_random_faces_match_shape_slice():
    rng = np.random.default_rng(20261213)
    disagreements, kinds, wires = [], set(), 0
    for _ in range(100):
        face, info = random_face(rng)
        kinds.add((info["degree"], info["rational"]))
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        poles = np.array([[(p.x, p.y, p.z) for p in row] for row in face.Surface.getPoles()])
        heights = (poles @ n).ravel()
        lo, hi = np.percentile(heights, 15), np.percentile(heights, 85)
        offsets = rng.uniform(lo, hi, 3)
        sections = _compare(face, n, offsets, disagreements)
        wires += sum(len(s.components) for s in sections)
    assert wires > 150
    assert len(kinds) >= 12  # degrees 1-4 both ways, rational and not
    print("disagreements with Shape.slice (ours, occ, truth):", disagreements)


@pytest.mark.parametrize("name,normal", [("die", (0, 0, 1)), ("die", (0.3, 1, 0.2)),
                                         ("bicubic", (0, 0, 1)), ("bicubic", (1, 0.2, 0.1)),
                                         ("revolution", (1, 0, 0)), ("revolution", (0.2, 0.3, 1))])
def test_samples_match_shape_slice(name, normal):
    from freecad_cagd.app.samples import sample_face
    face = sample_face(name)
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    bb = face.BoundBox
    corners = np.array([[x, y, z] for x in (bb.XMin, bb.XMax) for y in (bb.YMin, bb.YMax)
                        for z in (bb.ZMin, bb.ZMax)]) @ n
    offsets = np.linspace(corners.min(), corners.max(), 9)[1:-1]
    log = []
    sections = _compare(face, n, offsets, log)
    assert sum(len(s.components) for s in sections) >= 3
