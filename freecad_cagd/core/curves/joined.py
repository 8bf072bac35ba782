"""One B-spline through consecutive curve forms, and points along a B-spline form.

A part of a trimmed offset is a run of lines, arcs and spline chains, each ending where
the next starts, each with an exact B-spline form ``{"degree", "knots", "mults", "poles",
"weights"}`` (``to_bspline``). :func:`join_forms` writes such a run as ONE B-spline, exactly:

* every form is raised to the largest degree ``p`` among them (degree elevation, The
  NURBS Book A5.9; rational forms in homogeneous coordinates, so an arc stays an arc);
* it runs from where the previous form ends (an arc's form always runs counter-clockwise, so
  one passed the other way is reversed), its knots shifted to follow the previous form's (each
  keeps its own parameter length: arc length for lines and arcs, about that for chains);
* a junction gets multiplicity ``p`` (C0 there: the B-spline interpolates its pole, the
  end of one form and the start of the next, which is kept once, as the mean of the two
  end points; every form starts and ends with weight 1); a closed run's last pole is its
  first in the same way.

:func:`sample_form` gives points along a B-spline form whose chords are within
``chord_tol`` of it at their midpoints: from four steps per knot interval, every interval
whose midpoint is farther than ``chord_tol`` from its chord is halved (checked at the
midpoints, not bounded).
"""
import numpy as np

from freecad_cagd.core.geom2d import segment_distances
from freecad_cagd.core.splines.curve import BSplineCurve
from freecad_cagd.core.splines.knots import distinct_knots, flat_knots

MAX_LEVELS = 30  # halvings of an interval in sample_form


def _curve(form):
    return BSplineCurve(form["degree"], flat_knots(form["knots"], form["mults"]), form["poles"], form["weights"])


def _form(curve):
    values, mults = distinct_knots(curve.knots)
    return {"degree": int(curve.degree), "knots": [float(v) for v in values], "mults": [int(m) for m in mults],
            "poles": curve.poles.tolist(), "weights": curve.weights.tolist()}


def _reversed(form):
    """The same B-spline form run the other way."""
    k = np.asarray(form["knots"], float)
    return {"degree": form["degree"], "knots": (k[0] + k[-1] - k[::-1]).tolist(), "mults": form["mults"][::-1],
            "poles": form["poles"][::-1], "weights": form["weights"][::-1]}


def _oriented(forms):
    """``forms`` each run so that it starts where the one before ends (an arc's form always runs
    counter-clockwise, whichever way the run passes it); the first one by the second."""
    forms = list(forms)
    if len(forms) < 2:
        return forms
    ends = lambda f: (np.asarray(f["poles"][0], float), np.asarray(f["poles"][-1], float))
    a0, a1 = ends(forms[0])
    b0, b1 = ends(forms[1])
    if min(np.linalg.norm(a0 - b0), np.linalg.norm(a0 - b1)) < min(np.linalg.norm(a1 - b0), np.linalg.norm(a1 - b1)):
        forms[0] = _reversed(forms[0])
    for k in range(1, len(forms)):
        last = ends(forms[k - 1])[1]
        start, end = ends(forms[k])
        if np.linalg.norm(end - last) < np.linalg.norm(start - last):
            forms[k] = _reversed(forms[k])
    return forms


def join_forms(forms, closed=False):
    """The B-spline form running through ``forms`` in order (see the module docstring); a
    ``closed`` one ends on its first pole (the mean of its two ends, like a junction)."""
    curves = [_curve(f) for f in _oriented(forms)]
    p = max(c.degree for c in curves)
    curves = [c.elevate_degree(p - c.degree) if c.degree < p else c for c in curves]
    values, mults, Pw = [], [], []
    end = 0.0
    for k, c in enumerate(curves):
        v, m = distinct_knots(c.knots)
        v = np.asarray(v, float) - v[0] + end
        if k == 0:
            values, mults, Pw = list(v), list(m), [c.Pw]
        else:
            mults[-1] = p  # the junction: C0
            values += list(v[1:])
            mults += list(m[1:])
            shared = 0.5 * (Pw[-1][-1] + c.Pw[0])
            Pw[-1] = np.vstack([Pw[-1][:-1], shared[None]])
            Pw.append(c.Pw[1:])
        end = float(v[-1])
    Pw = np.vstack(Pw)
    if closed:
        Pw[0] = Pw[-1] = 0.5 * (Pw[0] + Pw[-1])
    return _form(BSplineCurve.from_homogeneous(p, flat_knots(values, mults), Pw))


def sample_form(form, chord_tol):
    """Points (k, dim) along the B-spline ``form``, the first and last its end points, whose
    chords are within ``chord_tol`` of it at their midpoints."""
    curve = _curve(form)
    knots = np.asarray(form["knots"], float)
    t = np.unique(np.concatenate([np.linspace(a, b, 5) for a, b in zip(knots[:-1], knots[1:])]))
    P = curve.evaluate(t)
    for _ in range(MAX_LEVELS):
        mid = 0.5 * (t[:-1] + t[1:])
        M = curve.evaluate(mid)
        bad = np.nonzero(segment_distances(M, P[:-1], P[1:]) > chord_tol)[0]
        if not len(bad):
            break
        t = np.insert(t, bad + 1, mid[bad])
        P = np.insert(P, bad + 1, M[bad], axis=0)
    return P
