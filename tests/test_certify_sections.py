"""Certified sections (``certify=True``, the ``Certify`` property, ``section --certify``) on real
faces, checked by OCC: every point of a span lies within its bound of the surface.

The bound of a span covers all of it (``core.curves.certify``): the distance to the true curve
on the face's surface. Here points of every third span are measured by ``distToShape`` to
the face's untrimmed surface (the B-rep's trimming edges are only within their own
tolerance of it: 0.06 on the hammer) and compared with the span's bound, on ``sample:die``,
a random bicubic face of 3x3 patches and face 18 of OCCT's ``hammer.brep``.
"""
import json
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


def test_a_box_section_is_certified_by_its_lines_and_a_cylinder_section_is_not(doc):
    """The lines where planes meet planes are bounded by their control points' distance to the
    true segment; the ellipse of a cylinder (a closed-form conic) gets no bound and says so."""
    box = doc.addObject("Part::Box", "Box")
    box.Length = box.Width = box.Height = 10
    cyl = doc.addObject("Part::Cylinder", "Cylinder")
    cyl.Radius = 3
    doc.recompute()
    (sec,) = compute_sections(box.Shape, (1, 0.2, 0.1), [5], certify=True)
    (comp,) = sec.components
    assert comp.chain.check["certified"] and comp.chain.check["certified_spans"] == comp.chain.spans == 4
    bounds = span_bounds([comp.chain])[0]
    assert np.all(bounds <= 1e-9)  # exact lines, to rounding
    (sec,) = compute_sections(cyl.Shape, (0.2, 0.1, 1), [5], certify=True)
    chains = [c.chain for c in sec.components if c.chain is not None]
    assert chains and all(c.check["certified_spans"] == 0 and c.check["bound"] is None for c in chains)
