"""``core.curves.joined``: consecutive forms as one B-spline, and points along a form.

A segment, a quarter arc (rational) and a cubic Bezier chain that follow each other are
joined into one B-spline; evaluated by de Boor on its own knots, it runs exactly along
each part (the segment's line and the arc's circle to rounding, the cubic to its own
closed-form Bernstein polynomial), with one C0 junction pole at each end point.
"""
import math

import numpy as np

from freecad_cagd.core.curves.chain import SpanChain
from freecad_cagd.core.curves.joined import join_forms, sample_form
from freecad_cagd.core.curves.primitives import Arc, Line
from freecad_cagd.core.splines.curve import BSplineCurve
from freecad_cagd.core.splines.knots import flat_knots


def curve(form):
    return BSplineCurve(form["degree"], flat_knots(form["knots"], form["mults"]), form["poles"], form["weights"])


def parts():
    line = Line((0.0, -2.0), (2.0, -2.0))
    arc = Arc((2.0, 0.0), 2.0, -math.pi / 2, 0.0)  # from (2, -2) to (4, 0), counter-clockwise
    cp = np.array([[[4.0, 0.0], [4.0, 1.0], [3.0, 2.0], [1.0, 2.5]]])
    chain = SpanChain(cp, [0.0, 3.0])
    return line, arc, chain, cp[0]


def test_a_line_an_arc_and_a_cubic_joined_exactly():
    line, arc, chain, cp = parts()
    form = join_forms([line.to_bspline(), arc.to_bspline(), chain.to_bspline()])
    c = curve(form)
    assert form["degree"] == 3 and form["knots"] == [0.0, 2.0, 2.0 + math.pi, 5.0 + math.pi]
    assert form["mults"] == [4, 3, 3, 4]  # C0 at the junctions
    u = np.linspace(0.0, 2.0, 101)
    P = c.evaluate(u)
    assert np.allclose(P[:, 1], -2.0, atol=1e-14, rtol=0) and np.allclose(P[:, 0], u, atol=1e-12, rtol=0)
    P = c.evaluate(np.linspace(2.0, 2.0 + math.pi, 101))
    assert np.abs(np.hypot(P[:, 0] - 2.0, P[:, 1]) - 2.0).max() < 1e-13  # on the circle
    assert np.all(P[:, 0] >= 2.0 - 1e-12) and np.all(P[:, 1] <= 1e-12)  # the quarter from (2, -2) to (4, 0)
    w = np.linspace(0.0, 1.0, 101)
    bern = np.stack([(1 - w) ** 3, 3 * w * (1 - w) ** 2, 3 * w * w * (1 - w), w ** 3], axis=1)
    assert np.abs(c.evaluate(2.0 + math.pi + 3.0 * w) - bern @ cp).max() < 1e-12


def test_samples_of_a_form_keep_their_chords_within_the_tolerance_of_a_circle():
    arc = Arc((1.0, -1.0), 3.0, 0.3, 4.0)
    for chord_tol in (1e-2, 1e-5):
        P = sample_form(arc.to_bspline(), chord_tol)
        assert np.abs(np.hypot(P[:, 0] - 1.0, P[:, 1] + 1.0) - 3.0).max() < 1e-12  # points on the arc
        half = np.arcsin(np.clip(np.hypot(*np.diff(P, axis=0).T) / 6.0, 0, 1))  # half the angle of a chord
        sagitta = 3.0 * (1.0 - np.cos(half))
        assert sagitta.max() <= chord_tol and sagitta.max() > 0.2 * chord_tol  # no finer than needed
        assert np.allclose(P[0], arc.point(0.3)) and np.allclose(P[-1], arc.point(4.0))


def test_an_arc_passed_clockwise_is_reversed_and_a_closed_run_ends_where_it_starts():
    """A "D": the segment from (0, -1) up to (0, 1), then the half circle about the origin back
    down through (1, 0), clockwise, while an arc's form always runs counter-clockwise (here from
    (0, -1) to (0, 1)). The joined B-spline runs the segment, then the arc from (0, 1), and its
    last pole is its first: a closed curve, every point of the arc part on the unit circle."""
    line = Line((0.0, -1.0 + 1e-7), (0.0, 1.0))  # its start a rounding away from the arc's end
    arc = Arc((0.0, 0.0), 1.0, -math.pi / 2, math.pi / 2)
    form = join_forms([line.to_bspline(), arc.to_bspline()], closed=True)
    c = curve(form)
    a, b = c.domain
    assert np.array_equal(c.evaluate(a), c.evaluate(b))
    assert np.allclose(c.evaluate(a + 2.0), (0.0, 1.0), atol=1e-7)  # the junction, after the segment
    P = c.evaluate(np.linspace(a + 2.0, b, 201))
    assert np.abs(np.hypot(P[:, 0], P[:, 1]) - 1.0).max() < 1e-6 and P[:, 0].min() > -1e-7
    assert np.allclose(c.evaluate(a + 2.0 + math.pi / 2), (1.0, 0.0), atol=1e-6)  # (1, 0) halfway round
