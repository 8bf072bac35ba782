"""Spline kernel vs OpenCASCADE in one process: evaluation, derivatives, knot refinement,
degree elevation, Bezier decomposition on a random rational bicubic B-spline surface and curve.

Run: /usr/bin/python3 benchmarks/bench_kernel.py   (prints ours, FreeCAD's, ratio per task)
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np  # noqa: E402

import freecad_cagd  # noqa: E402,F401
import FreeCAD  # noqa: E402,F401

from freecad_cagd.app import curve_to_part, surface_to_part  # noqa: E402
from freecad_cagd.core import BSplineCurve, BSplineSurface  # noqa: E402


def best_of(func, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def report(name, ours, theirs):
    print("%-44s ours %9.2f ms   FreeCAD %9.2f ms   ratio (ours/FreeCAD) %6.2f"
          % (name, 1e3 * ours, 1e3 * theirs, ours / theirs))


def main():
    rng = np.random.default_rng(0)
    knots = np.r_[[0.0] * 4, np.sort(rng.uniform(0, 1, 8)), [1.0] * 4]
    surface = BSplineSurface(3, 3, knots, knots, rng.uniform(-1, 1, (12, 12, 3)), rng.uniform(0.5, 2, (12, 12)))
    part = surface_to_part(surface)
    u, v = rng.uniform(0, 1, 10000), rng.uniform(0, 1, 10000)
    print("surface: rational bicubic, 12x12 poles, 10000 random points")
    report("evaluate", best_of(lambda: surface.evaluate(u, v)),
           best_of(lambda: [part.value(a, b) for a, b in zip(u, v)]))
    report("derivatives up to order 2 (6 vectors/point)", best_of(lambda: surface.derivatives(u, v, 2)),
           best_of(lambda: [(part.value(a, b), part.getDN(a, b, 1, 0), part.getDN(a, b, 0, 1),
                             part.getDN(a, b, 2, 0), part.getDN(a, b, 1, 1), part.getDN(a, b, 0, 2))
                            for a, b in zip(u, v)]))
    new = np.sort(rng.uniform(0, 1, 10))

    def occ_refine():
        copy = part.copy()
        copy.insertUKnots(new.tolist(), [1] * 10, 0.0)
        copy.insertVKnots(new.tolist(), [1] * 10, 0.0)

    report("refine 10 + 10 knots", best_of(lambda: surface.refine(new, new)), best_of(occ_refine))

    def occ_elevate():
        part.copy().increaseDegree(5, 5)

    report("degree elevation (3,3) -> (5,5)", best_of(lambda: surface.elevate_degree(2, 2)), best_of(occ_elevate))

    def occ_bezier():  # Bezier decomposition = every inner knot to multiplicity 3
        copy = part.copy()
        copy.increaseUMultiplicity(2, copy.NbUKnots - 1, 3)
        copy.increaseVMultiplicity(2, copy.NbVKnots - 1, 3)

    report("Bezier decomposition (81 patches)", best_of(surface.bezier_patches), best_of(occ_bezier))

    curve = BSplineCurve(5, np.r_[[0.0] * 6, np.sort(rng.uniform(0, 1, 10)), [1.0] * 6],
                         rng.uniform(-1, 1, (16, 3)), rng.uniform(0.5, 2, 16))
    pcurve = curve_to_part(curve)
    ts = rng.uniform(0, 1, 10000)
    print("curve: rational quintic, 16 poles, 10000 random points")
    report("evaluate", best_of(lambda: curve.evaluate(ts)), best_of(lambda: [pcurve.value(t) for t in ts]))
    report("derivatives up to order 2", best_of(lambda: curve.derivatives(ts, 2)),
           best_of(lambda: [pcurve.getD2(t) for t in ts]))


if __name__ == "__main__":
    main()
