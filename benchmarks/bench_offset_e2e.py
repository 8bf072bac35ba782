"""End-to-end benchmark: an offset sketch in the document vs ``Wire.makeOffset2D`` plus one feature.

Same process, same source, same distance, one side. For each face of
``bench_section_e2e`` (``sample:die``, a random bicubic face of 3x3 patches, one of 13x13
poles, face 18 of OCCT's ``hammer.brep``) the section by the middle oblique plane is made
first (``make_section``, not timed; its result stays in the feature's memory, and our
offset reads the section's true curve from it, as it does in a document after the section
is made); then, for every curve of that section sketch:

* ours: ``make_offset(sketch, d, side="left")`` until its sketch exists and the document
  is recomputed (``make_offset`` recomputes);
* FreeCAD: ``wire.makeOffset2D(d, 0, False, open)`` of the sketch's wires (``open`` for open
  wires: OCC's one-sided result) plus one ``Part::Feature`` holding them, recomputed.

``d`` is 2 % of the face's bounding-box diagonal. Printed per face: both times, the ratio
ours / FreeCAD (target <= 10, goal <= 1; none where FreeCAD fails on a wire: not the
same work then), our offset sketch's
geometries and poles per B-spline geometry. Run:
``/usr/bin/python3 benchmarks/bench_offset_e2e.py [case ...]`` (each case ``--repeat`` times,
default 5, each run in a fresh process, ``--limit`` seconds, default 300; after a case's runs,
the median ratio and its range).
"""
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)
CASES = ("die", "bicubic3x3", "poles13x13", "hammer_face")


def run_face(case):
    import bench_section_e2e as sections
    sections._imports()
    import FreeCAD
    import Part
    from freecad_cagd.app import make_offset, make_section, owned_sketches
    face = sections.face_of(case)
    level = sections.levels_across(face, sections.NORMAL, 1)[0]
    d = 0.02 * face.BoundBox.DiagonalLength
    doc = FreeCAD.newDocument("bench")
    src = doc.addObject("Part::Feature", "Face")
    src.Shape = face
    doc.recompute()
    (sketch,) = owned_sketches(make_section(src, sections.NORMAL, [level], doc=doc))
    t = time.perf_counter()
    offset = make_offset(sketch, d, side="left", doc=doc)
    ours = time.perf_counter() - t
    (out,) = owned_sketches(offset)
    poles = [g.NbPoles for g in out.Geometry if isinstance(g, Part.BSplineCurve)]
    kinds = {}
    for g in out.Geometry:
        kinds[type(g).__name__] = kinds.get(type(g).__name__, 0) + 1
    wires = sketch.Shape.Wires
    t = time.perf_counter()
    shapes, failed = [], 0
    for w in wires:
        try:
            shapes.append(w.makeOffset2D(d, 0, False, not w.isClosed()))
        except Exception:  # OCC's "result of offsetting is null" comes as Base.CADKernelError
            failed += 1
    obj = doc.addObject("Part::Feature", "Offsets")
    obj.Shape = Part.makeCompound(shapes) if shapes else Part.Compound([])
    doc.recompute()
    freecad = time.perf_counter() - t
    return {"case": case, "d": d, "ours": ours, "freecad": freecad, "wires": len(wires), "failed": failed,
            "kinds": kinds, "poles": poles, "report": list(offset.Report)[:1]}


def report(res):
    if res["failed"]:  # not the same work: no ratio
        ratio = "none (FreeCAD failed on %d of %d wires)" % (res["failed"], res["wires"])
    else:
        ratio = "%.1f" % (res["ours"] / res["freecad"]) if res["freecad"] > 0 else "inf"
    print("%-12s d = %.4g, %d wires: ours %.3f s, FreeCAD %.3f s, ratio ours/FreeCAD %s "
          "(target <= 10); our sketch %s, poles per B-spline %s"
          % (res["case"], res["d"], res["wires"], res["ours"], res["freecad"], ratio, res["kinds"], res["poles"]))


def figure(res):
    """The ratio ours / FreeCAD (None where FreeCAD failed on a wire)."""
    if res["failed"] or not res["freecad"] > 0:
        return None
    return "ratio ours/FreeCAD", res["ours"] / res["freecad"]


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from case_runner import main
    main(sys.argv[1:], __file__, CASES, run_face, report, figure, repeat=5)
