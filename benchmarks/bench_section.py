"""Benchmark: our plane sections vs FreeCAD's Shape.slice / Shape.slices, side by side.

Faces: ``sample:die`` (nine bilinear patches), a bicubic B-spline face of 3x3 patches
and one of 10x10 patches (wavy height fields). For each: one plane through the middle,
and 100 parallel planes across the face. Ours = ``compute_sections`` from the Part face
(conversion, Bezier patches, height-function critical values, sections, dense points
within the default tolerance 1e-7 of the model size, joined wires); FreeCAD's =
``face.slice`` for one plane and ``face.slices`` for the family. Prints both times,
per plane, and the ratio FreeCAD / ours (> 1: we are faster), plus the number of
wires each finds (where they differ, the tests establish the truth by dense sampling).
Times are wall-clock, best of two runs for one plane, with the CPU-time ratio beside
(steadier on a shared machine); numpy's BLAS is limited to one thread so both sides
use one core.
"""
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core, like Shape.slice

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np  # noqa: E402

import freecad_cagd  # noqa: E402,F401
import FreeCAD  # noqa: E402
import Part  # noqa: E402


def wavy_face(patches, degree=3, seed=7):
    rng = np.random.default_rng(seed)
    n = patches + degree
    poles = [[FreeCAD.Vector(10.0 * i / (n - 1), 10.0 * j / (n - 1),
                             float(np.sin(0.9 * i) * np.cos(0.7 * j) + 0.3 * rng.uniform(-1, 1)))
              for j in range(n)] for i in range(n)]
    knots = [k / patches for k in range(patches + 1)]
    mults = [degree + 1] + [1] * (patches - 1) + [degree + 1]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, mults, mults, knots, knots, False, False, degree, degree)
    return Part.Face(s)


def offsets_for(face, normal, count):
    bb = face.BoundBox
    corners = np.array([[x, y, z] for x in (bb.XMin, bb.XMax) for y in (bb.YMin, bb.YMax)
                        for z in (bb.ZMin, bb.ZMax)]) @ np.asarray(normal)
    lo, hi = corners.min(), corners.max()
    return list(np.linspace(lo, hi, count + 2)[1:-1])


def timed(fn, repeat=1):
    """(best wall time, CPU time of that run, result)."""
    best = None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        dt, dc = time.perf_counter() - t, time.process_time() - c
        if best is None or dt < best[0]:
            best = (dt, dc)
    return best[0], best[1], out


def main():
    from freecad_cagd.app.samples import sample_face
    from freecad_cagd.app.section_compute import compute_sections
    cases = [("sample:die", sample_face("die"), (0.0, 0.0, 1.0)),
             ("bicubic 3x3 patches", wavy_face(3), (0.0, 0.0, 1.0)),
             ("bicubic 10x10 patches", wavy_face(10), (0.0, 0.0, 1.0))]
    print("%-24s %7s %12s %12s %8s %10s %s" % ("face", "planes", "ours [s]", "FreeCAD [s]", "ratio",
                                             "CPU ratio", "wires ours/FreeCAD"))
    for name, face, normal in cases:
        n = FreeCAD.Vector(*normal)
        for count in (1, 100):
            ds = offsets_for(face, normal, count)
            t_ours, c_ours, secs = timed(lambda: compute_sections(face, normal, ds), repeat=2 if count == 1 else 1)
            if count == 1:
                t_occ, c_occ, occ = timed(lambda: [face.slice(n, ds[0])], repeat=2)
            else:
                t_occ, c_occ, occ = timed(lambda: [face.slice(n, d) for d in ds])
                t_slices, c_slices, _ = timed(lambda: face.slices(n, ds))
            ours_w = sum(sum(1 for c in s.components if c.kind != "point") for s in secs)
            occ_w = sum(len(w) for w in occ)
            print("%-24s %7d %12.4f %12.4f %8.2f %10.2f %d/%d   (%.2f ms/plane ours, %.2f ms/plane FreeCAD)"
                  % (name, count, t_ours, t_occ, t_occ / t_ours, c_occ / c_ours, ours_w, occ_w,
                     1e3 * t_ours / count, 1e3 * t_occ / count))
            if count > 1:
                print("%-24s %7s %12s %12.4f %8.2f %10.2f   (Shape.slices on the same planes)"
                      % ("", "", "", t_slices, t_slices / t_ours, c_slices / c_ours))


if __name__ == "__main__":
    main()
