"""End-to-end benchmark: section sketches in the document vs ``Shape.slices`` plus one feature.

Same process, same planes. For each face, 100 parallel oblique planes across it:

* ours: ``make_section`` on a ``Part::Feature`` holding the face, until the sketches
  exist and the document is recomputed (``make_section`` recomputes), timed first in its
  process (only the modules are imported before);
* FreeCAD: ``face.slices(n, levels)`` plus one ``Part::Feature`` holding a compound
  of the wires, recomputed.

Faces: ``sample:die``, a random bicubic face of 3x3 patches, one of 13x13 poles
(10x10 patches), and face 17 of OCCT's sample ``hammer.brep`` (``tests/data/
hammer_face17.brep``, a real freeform face, biquadratic, 7x9 poles). Printed: both
times, the ratio FreeCAD / ours (> 1: we are faster), the section's own compute time
(``compute_sections``), sketch geometries, and poles per B-spline geometry beside what
OCC's ``BSplineCurve.approximate`` (degree 3..5, C2, the same tolerance) needs for the
same curves of the middle plane (fed with our sketch curve discretised at tol/10), and over
every 10th plane the worst ratio ours / OCC among curves of at most 200 poles (OCC's
approximation of longer ones takes minutes) and how many are above 1.5.

``real``: the whole ``hammer.brep`` (45 B-spline faces, ``tests/data/hammer.brep``),
6 levels: compute time, end-to-end ``make_section`` time, and what writing adds.
``cancel``: how long after a cancel request ``make_section`` of the whole hammer by 300
planes stops (and whether it left the document unchanged).
``cli``: wall time of ``python3 -m freecad_cagd section`` for 1 and 100 planes of the
3x3 face (written to a temporary .brep) against the computing time it reports.

Each case runs in its own process with a time limit (``--limit`` seconds, default
300), so a case that hangs is reported as such; ``--repeat N`` runs it N times, each in a
fresh process, and ends with the median of its target figure over the runs and its range. Run:
``/usr/bin/python3 benchmarks/bench_section_e2e.py [case ...]``.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
HAMMER = os.path.join(ROOT, "tests", "data", "hammer.brep")
NORMAL = (0.25, 0.15, 1.0)
CASES = ("die", "bicubic3x3", "poles13x13", "hammer_face", "real", "cancel", "cli")


def _imports():
    import numpy  # noqa: F401
    import freecad_cagd  # noqa: F401
    import FreeCAD  # noqa: F401
    import Part  # noqa: F401


def wavy_face(patches, degree=3, seed=7):
    """A random bicubic height field of ``patches`` x ``patches`` Bezier patches (bench_section's)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from bench_section import wavy_face as make
    return make(patches, degree, seed)


def face_of(case):
    import Part
    if case == "die":
        from freecad_cagd.app.samples import sample_face
        return sample_face("die")
    if case == "bicubic3x3":
        return wavy_face(3)
    if case == "poles13x13":
        return wavy_face(10)
    if case == "hammer_face":
        shape = Part.Shape()
        shape.read(os.path.join(ROOT, "tests", "data", "hammer_face17.brep"))
        return shape.Faces[0]
    raise ValueError(case)


def levels_across(shape, normal, count):
    import numpy as np
    bb = shape.BoundBox
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    corners = np.array([[x, y, z] for x in (bb.XMin, bb.XMax) for y in (bb.YMin, bb.YMax)
                        for z in (bb.ZMin, bb.ZMax)]) @ n
    return [float(v) for v in np.linspace(corners.min(), corners.max(), count + 2)[1:-1]]


def _clock(fn):
    t, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - t, time.process_time() - c, out


def _occ_poles(edge, tol):
    """Poles OCC's approximate (degree 3..5, C2) needs for ``edge`` at ``tol``."""
    import Part
    pts = edge.discretize(Deflection=0.1 * tol)
    curve = Part.BSplineCurve()
    try:
        curve.approximate(Points=pts, DegMin=3, DegMax=5, Tolerance=tol, Continuity="C2",
                          ParamType="ChordLength")
    except Part.OCCError:
        return None
    return curve.NbPoles


def sketch_stats(sketches, tol, middle):
    """(geometries, kinds, our poles per B-spline of the middle sketch, OCC's poles for them,
    (ours, OCC's) of the B-splines of at most 200 poles on every 10th sketch)."""
    import Part
    geos, kinds = 0, {}
    ours, occ, sampled = [], [], []
    for k, sk in enumerate(sketches):
        for g in sk.Geometry:
            geos += 1
            name = type(g).__name__
            kinds[name] = kinds.get(name, 0) + 1
            if not isinstance(g, Part.BSplineCurve):
                continue
            if k == middle:
                ours.append(g.NbPoles)
                occ.append(_occ_poles(g.toShape(), tol))
            if k % 10 == 5 and g.NbPoles <= 200:
                sampled.append((g.NbPoles, _occ_poles(g.toShape(), tol)))
    return geos, kinds, ours, occ, [(a, b) for a, b in sampled if b]


def run_face(case):
    _imports()
    import FreeCAD
    from freecad_cagd.app import make_section, owned_sketches
    from freecad_cagd.app.section_compute import compute_sections, default_tolerance
    face = face_of(case)
    levels = levels_across(face, NORMAL, 100)
    n = FreeCAD.Vector(*NORMAL)
    n.normalize()
    tol = default_tolerance([face])
    doc = FreeCAD.newDocument("bench")
    src = doc.addObject("Part::Feature", "Face")
    src.Shape = face
    doc.recompute()
    # ours first, so nothing of ours is warmed by another timing; FreeCAD and the compute
    # alone get their own copies of the face (no shared OCC state)
    fc_face, comp_face = face.copy(), face.copy()

    def ours():
        return owned_sketches(make_section(src, NORMAL, levels, doc=doc))

    t_ours, c_ours, sketches = _clock(ours)

    def freecad():
        compound = fc_face.slices(n, levels)
        obj = doc.addObject("Part::Feature", "Slices")
        obj.Shape = compound
        doc.recompute()
        return compound.Wires

    t_fc, c_fc, wires = _clock(freecad)
    t_comp, c_comp, _ = _clock(lambda: compute_sections(comp_face, NORMAL, levels))
    geos, kinds, ours_poles, occ_poles, sampled = sketch_stats(sketches, tol, len(sketches) // 2)
    return {"case": case, "planes": len(levels), "ours": t_ours, "ours_cpu": c_ours, "compute": t_comp,
            "compute_cpu": c_comp, "freecad": t_fc, "freecad_cpu": c_fc, "sketches": len(sketches),
            "geometries": geos, "kinds": kinds, "poles_ours": ours_poles, "poles_occ": occ_poles,
            "poles_sampled": sampled,
            "wires_freecad": len(wires), "tol": tol}


def run_real(_case):
    _imports()
    import FreeCAD
    import Part
    from freecad_cagd.app.section_compute import compute_sections
    from freecad_cagd.app.section_feature import make_section
    shape = Part.Shape()
    shape.read(HAMMER)
    normal = (0.0, 0.0, 1.0)
    levels = levels_across(shape, normal, 6)
    doc = FreeCAD.newDocument("bench")
    src = doc.addObject("Part::Feature", "Hammer")
    src.Shape = shape
    doc.recompute()
    comp_shape, fc_shape = shape.copy(), shape.copy()
    # make_section first (cold), so what writing adds is not flattered by a warmed compute
    t_ours, _, _ = _clock(lambda: make_section(src, normal, levels, doc=doc))
    t_comp, _, _ = _clock(lambda: compute_sections(comp_shape, normal, levels))
    t_fc, _, _ = _clock(lambda: fc_shape.slices(FreeCAD.Vector(*normal), levels))
    return {"case": "real", "faces": len(shape.Faces), "planes": len(levels), "compute": t_comp,
            "ours": t_ours, "writing": t_ours - t_comp, "freecad_slices": t_fc}


def run_cancel(_case):
    """Cancel latency: ``make_section`` of the whole hammer by 300 planes, with a cancel
    predicate (the GUI's Cancel button is one) that turns true 0.5 s in; the time from then
    until ``make_section`` has raised and left the document as it was."""
    _imports()
    import FreeCAD
    import Part
    from freecad_cagd.app.section_feature import make_section
    from freecad_cagd.core import budget
    from freecad_cagd.core.errors import InputError
    shape = Part.Shape()
    shape.read(HAMMER)
    levels = levels_across(shape, (0.0, 0.0, 1.0), 300)
    doc = FreeCAD.newDocument("bench")
    src = doc.addObject("Part::Feature", "Hammer")
    src.Shape = shape
    doc.recompute()
    before = len(doc.Objects)
    start = time.perf_counter()
    press = start + 0.5
    try:
        with budget.limited(cancelled=lambda: time.perf_counter() >= press):
            make_section(src, (0.0, 0.0, 1.0), levels, doc=doc)
        raised = False
    except InputError as exc:  # the feature reports the cancel as its failure
        raised = "cancelled" in str(exc)
    end = time.perf_counter()
    return {"case": "cancel", "raised": raised, "latency": end - press, "unchanged": len(doc.Objects) == before}


def run_cli(_case):
    _imports()
    face = wavy_face(3)
    out = {"case": "cli"}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "face.brep")
        face.exportBrep(path)
        for count in (1, 100):
            levels = levels_across(face, NORMAL, count)
            cmd = [sys.executable, "-m", "freecad_cagd", "section", path, "--normal"] + \
                  [repr(c) for c in NORMAL] + ["--level"] + [repr(v) for v in levels] + ["--json"]
            if "--level" not in _cli_help():
                cmd[cmd.index("--level")] = "--offset"
            t0 = time.perf_counter()
            res = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
            wall = time.perf_counter() - t0
            data = json.loads(res.stdout)
            points = sum(len(c.get("points", [])) for p in data["planes"] for c in p["components"])
            out[str(count)] = {"wall": wall, "compute": data["seconds"], "points": points,
                               "bytes": len(res.stdout)}
    one, many = out["1"], out["100"]
    out["budget"] = many["compute"] + (one["wall"] - one["compute"]) + 0.5
    return out


def _cli_help():
    res = subprocess.run([sys.executable, "-m", "freecad_cagd", "section", "--help"], cwd=ROOT,
                         capture_output=True, text=True)
    return res.stdout


def run_case(case):
    if case == "real":
        return run_real(case)
    if case == "cli":
        return run_cli(case)
    if case == "cancel":
        return run_cancel(case)
    return run_face(case)


def report(res):
    case = res["case"]
    if case == "real":
        print("%-12s %d faces, %d levels: compute %.2f s, make_section %.2f s, writing adds %.2f s "
              "(%.2f of compute; target <= 0.5); Shape.slices %.2f s"
              % (case, res["faces"], res["planes"], res["compute"], res["ours"], res["writing"],
                 res["writing"] / res["compute"], res["freecad_slices"]))
        return
    if case == "cancel":
        print("cancel       hammer, 300 planes, Cancel pressed 0.5 s in: %s %.3f s later, document %s "
              "(target <= 0.5 s)" % ("raised" if res["raised"] else "FINISHED before it,", res["latency"],
                                     "unchanged" if res["unchanged"] else "CHANGED"))
        return
    if case == "cli":
        one, many = res["1"], res["100"]
        print("cli          1 plane: wall %.2f s, compute %.2f s; 100 planes: wall %.2f s, compute %.2f s, "
              "%d points, %.1f MB JSON; budget (compute + start-up + 0.5) %.2f s -> %s"
              % (one["wall"], one["compute"], many["wall"], many["compute"], many["points"],
                 many["bytes"] / 1e6, res["budget"], "met" if many["wall"] <= res["budget"] else "NOT met"))
        return
    po, pc = res["poles_ours"], [p for p in res["poles_occ"] if p]
    print("%-12s %3d planes: ours %.3f s (compute %.3f s), FreeCAD %.3f s, ratio ours/FreeCAD %.2f "
          "(CPU %.2f; target <= 0.33); %d sketches, %d geometries %s; middle plane poles per "
          "B-spline ours %s, OCC approximate %s; every 10th plane: %d curves of <= 200 poles, worst ours/OCC "
          "%.2f, %d above 1.5"
          % (case, res["planes"], res["ours"], res["compute"], res["freecad"], res["ours"] / res["freecad"],
             res["ours_cpu"] / res["freecad_cpu"], res["sketches"], res["geometries"], res["kinds"], po, pc,
             len(res["poles_sampled"]), max([a / b for a, b in res["poles_sampled"]] or [0.0]),
             sum(a > 1.5 * b for a, b in res["poles_sampled"])))


def figure(res):
    """The figure each case's target is on: ours / FreeCAD for a face, what writing adds over
    the compute for ``real``, the latency for ``cancel``, wall time over its budget for ``cli``."""
    case = res["case"]
    if case == "real":
        return "writing / compute", res["writing"] / res["compute"]
    if case == "cancel":
        return "cancel latency (s)", res["latency"]
    if case == "cli":
        return "100-plane wall / budget", res["100"]["wall"] / res["budget"]
    return "ratio ours/FreeCAD", res["ours"] / res["freecad"]


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from case_runner import main
    main(sys.argv[1:], __file__, CASES, run_case, report, figure)
