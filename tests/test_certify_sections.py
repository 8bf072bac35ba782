"""Certified sections (``certify=True``, the ``Certify`` property, ``section --certify``) on real
faces, checked by OCC: every point of a span lies within its bound of the surface.

The bound of a span covers all of it (``core.curves.certify``): the distance to the true curve
on the face's surface. Here points of every third span are measured by ``distToShape`` to
the face's untrimmed surface (the B-rep's trimming edges are only within their own
tolerance of it: 0.06 on the hammer) and compared with the span's bound, on ``sample:die``,
a random bicubic face of 3x3 patches and face 18 of OCCT's ``hammer.brep``.
"""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import FreeCAD
import Part

from freecad_cagd.app import make_section, owned_sketches
from freecad_cagd.app.section_compute import compute_sections
from freecad_cagd.core.curves import bezier_spans
from freecad_cagd.core.curves.certify import span_bounds
from freecad_cagd.core.curves.section_carrier import plane_frame

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "benchmarks"))


@pytest.mark.parametrize("case", ["die", "bicubic3x3", "hammer_face"])
def test_every_span_point_is_within_its_bound_of_the_face(case):
    from bench_section_e2e import NORMAL, face_of, levels_across
    face = face_of(case)
    surface = Part.Face(face.Surface)  # untrimmed
    levels = levels_across(face, NORMAL, 3)
    sections = compute_sections(face, NORMAL, levels, certify=True)
    n, e1, e2 = plane_frame(NORMAL)
    w = np.linspace(0.0, 1.0, 50)
    certified = total = 0
    for sec in sections:
        chains = [c.chain for c in sec.components if c.chain is not None]
        for chain, bounds in zip(chains, span_bounds(chains, chains[0].check["tol"])):
            check = chain.check
            assert check["spans"] == chain.spans and check["certified_spans"] == int((bounds <= check["tol"]).sum())
            total += chain.spans
            certified += check["certified_spans"]
            pts = np.einsum("kj,mjd->mkd", bezier_spans.bernstein_rows(chain.degree, w), chain.cp)
            for span in np.nonzero(np.isfinite(bounds))[0][::3]:  # every third span: OCC is slow
                for x, y in pts[span][::5]:
                    p = sec.level * n + x * e1 + y * e2
                    gap = Part.Vertex(FreeCAD.Vector(*p)).distToShape(surface)[0]
                    assert gap <= bounds[span] + 1e-9 * face.BoundBox.DiagonalLength, (span, gap, bounds[span])
    assert total > 0 and certified >= 0.8 * total, (certified, total)


def test_the_certify_property_and_its_report(doc):
    from bench_section_e2e import NORMAL, face_of, levels_across
    face = face_of("bicubic3x3")
    src = doc.addObject("Part::Feature", "Face")
    src.Shape = face
    feature = make_section(src, NORMAL, levels_across(face, NORMAL, 2), doc=doc, certify=True)
    assert feature.Certify is True
    assert all("certified within the tolerance (a bound over each whole span" in line for line in feature.Report)
    plain = make_section(src, NORMAL, levels_across(face, NORMAL, 2), doc=doc)
    assert plain.Certify is False and all("sampled, not certified" in line for line in plain.Report)
    assert not any("certified within" in line for line in plain.Report)
    # one geometry per branch either way; certified, each is the branch's own lossless B-spline
    assert [len(s.Geometry) for s in owned_sketches(feature)] == [len(s.Geometry) for s in owned_sketches(plain)]
    sections = feature.Proxy.computed[0]
    branches = [b for sec in sections for c in sec.components for b in (c.branches or [])]
    poles = [g.NbPoles for s in owned_sketches(feature) for g in s.Geometry if isinstance(g, Part.BSplineCurve)]
    assert poles == [b.pole_count() for b in branches]
    plain.Certify = True
    doc.recompute()
    assert all("certified within" in line for line in plain.Report)


def test_cli_certify_gives_the_counts_in_the_json():
    proc = subprocess.run([sys.executable, "-m", "freecad_cagd", "section", "sample:die", "--normal", "0.3", "0.2",
                           "1", "--level", "20", "--certify", "--json"], cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    (comp,) = json.loads(proc.stdout)["planes"][0]["components"]
    check = comp["check"]
    assert check["spans"] >= 1 and 0 <= check["certified_spans"] <= check["spans"]
    assert check["certified"] == (check["certified_spans"] == check["spans"])
    assert check["bound"] is None or check["bound"] >= 0
    plain = subprocess.run([sys.executable, "-m", "freecad_cagd", "section", "sample:die", "--normal", "0.3", "0.2",
                            "1", "--level", "20", "--json"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, timeout=300)
    assert "certified_spans" not in json.loads(plain.stdout)["planes"][0]["components"][0]["check"]


def test_a_box_section_is_certified_by_its_lines(doc):
    """The lines where planes meet planes are bounded by their control points' distance to the
    true segment: exact, to rounding."""
    box = doc.addObject("Part::Box", "Box")
    box.Length = box.Width = box.Height = 10
    doc.recompute()
    (sec,) = compute_sections(box.Shape, (1, 0.2, 0.1), [5], certify=True)
    (comp,) = sec.components
    assert comp.chain.check["certified"] and comp.chain.check["certified_spans"] == comp.chain.spans == 4
    assert np.all(span_bounds([comp.chain])[0] <= 1e-9)


def _in_space(sec, chain, per_span=40):
    """Points (spans, per_span, 3) of a chain's spans, in space."""
    n, e1, e2 = plane_frame(sec.normal)
    w = np.linspace(0.0, 1.0, per_span)
    pts = np.einsum("kj,mjd->mkd", bezier_spans.bernstein_rows(chain.degree, w), chain.cp)
    return sec.level * n + pts[..., :1] * e1 + pts[..., 1:] * e2


def test_sections_of_a_sphere_and_a_cylinder_are_certified_by_their_quadrics(doc):
    """Truth in closed form: the sphere |p| = 5 cut by n . p = 1.5 is the circle about 1.5 n of
    radius sqrt(25 - 1.5^2); the cylinder x^2 + y^2 = 9 cut by the tilted plane m . p = 5 is the
    ellipse (3 cos t, 3 sin t, z(t)), whose distance to a point is minimised over t (golden section)."""
    sphere = doc.addObject("Part::Sphere", "Sphere")
    sphere.Radius = 5
    cyl = doc.addObject("Part::Cylinder", "Cylinder")
    cyl.Radius, cyl.Height = 3, 10
    doc.recompute()
    n = np.array([0.1, 0.2, 1.0]) / np.linalg.norm([0.1, 0.2, 1.0])
    (sec,) = compute_sections(sphere.Shape, n, [1.5], certify=True)
    (comp,) = sec.components
    bounds = span_bounds([comp.chain])[0]
    true = np.abs(np.linalg.norm(_in_space(sec, comp.chain) - 1.5 * n, axis=2) - math.sqrt(25 - 2.25)).max(axis=1)
    assert np.all(bounds >= true) and comp.chain.check["certified"]
    m = np.array([0.2, 0.1, 1.0]) / np.linalg.norm([0.2, 0.1, 1.0])
    (sec,) = compute_sections(cyl.Shape, m, [5.0], certify=True)
    (comp,) = sec.components
    bounds = span_bounds([comp.chain])[0]
    X = _in_space(sec, comp.chain).reshape(-1, 3)

    def ellipse(t):
        x, y = 3 * np.cos(t), 3 * np.sin(t)
        return np.column_stack([x, y, (5.0 - m[0] * x - m[1] * y) / m[2]])
    grid = np.linspace(0.0, 2 * math.pi, 4001)
    i = np.array([np.argmin(np.linalg.norm(ellipse(grid) - x, axis=1)) for x in X])
    lo, hi = grid[i] - grid[1], grid[i] + grid[1]
    g = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        left = np.linalg.norm(ellipse(a) - X, axis=1) <= np.linalg.norm(ellipse(b) - X, axis=1)
        hi, lo = np.where(left, b, hi), np.where(left, lo, a)
    true = np.linalg.norm(ellipse(0.5 * (lo + hi)) - X, axis=1).reshape(comp.chain.spans, -1).max(axis=1)
    assert np.all(bounds >= true) and comp.chain.check["certified_spans"] >= 0.9 * comp.chain.spans


@pytest.mark.parametrize("name", ["bspline_solid_fused", "filleted_chamfered_box", "shell_with_holes", "aox",
                                  "elementary_solids"])
def test_real_models_are_certified_and_their_spans_lie_within_their_bounds(name):
    """Multi-face models (B-spline, planar, cylindrical, conical and spherical faces, fillets, holes):
    most spans certified, and every certified span's points (10 each) within its bound of the
    model, or (at a trimming edge) within the model's own tolerance of it."""
    from real_models import DIRECTIONS, MODELS, planes
    shape = MODELS[name]()
    brep_tol = max([shape.getTolerance(1)] + [e.Tolerance for e in shape.Edges])
    certified = total = 0
    for direction in DIRECTIONS[1:]:
        for sec in compute_sections(shape, direction, planes(shape, direction, 3), certify=True):
            chains = [c.chain for c in sec.components if c.chain is not None]
            if not chains:
                continue
            for chain, bounds in zip(chains, span_bounds(chains, chains[0].check["tol"])):
                certified += chain.check["certified_spans"]
                total += chain.check["spans"]
                pts = _in_space(sec, chain, per_span=10)
                for span in np.nonzero(bounds <= chain.check["tol"])[0][::4]:
                    for p in pts[span]:
                        v = Part.Vertex(FreeCAD.Vector(*p))
                        gap = v.distToShape(shape)[0]
                        assert gap <= bounds[span] + 1e-12 or (gap <= brep_tol + bounds[span] and
                                                                 v.distToShape(Part.Compound(shape.Edges))[0]
                                                                 <= brep_tol + chain.check["tol"]), (gap, bounds[span])
    assert total > 0 and certified >= 0.85 * total, (certified, total)
