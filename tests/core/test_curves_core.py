"""Chains of Hermite spans (core.curves) against closed forms, and their B-splines against
the kernel's own B-spline evaluator."""
import numpy as np
import pytest

from freecad_cagd.core import BSplineCurve
from freecad_cagd.core.curves.assemble import branches, concatenate
from freecad_cagd.core.curves.build import build_chains
from freecad_cagd.core.curves.chain import samples_of
from freecad_cagd.core.curves.primitives import recognise
from freecad_cagd.core.curves.section_carrier import SectionCarrier


def _stack(X, Y, Z, normal, size=4):
    """Power forms [X, Y, Z, W = 1, N = n . (X, Y, Z)] (5, size, size) from {(i, j): c} dicts."""
    out = np.zeros((5, size, size))
    for k, poly in enumerate((X, Y, Z)):
        for (i, j), c in poly.items():
            out[k, i, j] = c
    out[3, 0, 0] = 1.0
    out[4] = sum(n * out[k] for k, n in enumerate(normal))
    return out


def paraboloid_carrier(levels):
    """z = s^2 + t^2 on x = s, y = t: the section z = d is the circle x^2 + y^2 = d."""
    stack = _stack({(1, 0): 1.0}, {(0, 1): 1.0}, {(2, 0): 1.0, (0, 2): 1.0}, (0, 0, 1))
    return SectionCarrier(stack[None], [0] * len(levels), levels, (0, 0, 1))


def arc_nodes(r, count, a0=0.05, a1=np.pi / 2 - 0.05):
    a = np.linspace(a0, a1, count)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=1)


def kernel_points(spline, u):
    curve = BSplineCurve(spline["degree"], np.repeat(spline["knots"], spline["mults"]),
                         np.array(spline["poles"]), np.array(spline["weights"]))
    return np.array([curve.evaluate(float(x)) for x in u])


def test_chain_of_a_circle_is_within_tol_of_the_true_circle():
    d, tol = 0.64, 1e-8
    chain = build_chains(paraboloid_carrier([d]), [arc_nodes(0.8, 5)], tol)[0]
    u = np.linspace(chain.breaks[0], chain.breaks[-1], 2001)
    pts = chain.evaluate(u)
    # plane frame of (0, 0, 1): e1 = x axis, e2 = y axis, so sketch coordinates are (x, y)
    assert np.abs(np.linalg.norm(pts, axis=1) - 0.8).max() <= tol
    assert chain.check["max_error"] <= tol and not chain.check["certified"]
    truth = chain.true_points(1e-4)
    assert np.abs(np.hypot(truth[:, 0], truth[:, 1]) - 0.8).max() <= 1e-13
    assert np.abs(truth[:, 2] - d).max() <= 1e-13


def test_error_falls_as_h4_so_spans_grow_as_tol_to_the_minus_quarter():
    carrier = paraboloid_carrier([0.64])
    coarse = build_chains(carrier, [arc_nodes(0.8, 40)], 1e-5)[0].spans
    fine = build_chains(carrier, [arc_nodes(0.8, 40)], 1e-9)[0].spans
    # (1e4) ** (1 / 4) = 10 (a polyline would need 100 times more)
    assert 5 <= fine / coarse <= 16, (coarse, fine)


def test_bspline_is_the_chain_exactly():
    chain = build_chains(paraboloid_carrier([0.25]), [arc_nodes(0.5, 6)], 1e-9)[0]
    spline = chain.to_bspline()
    assert len(spline["poles"]) == 2 * chain.spans + 2  # C1 cubic: double inner knots
    assert chain.pole_count() == len(spline["poles"])
    u = np.linspace(chain.breaks[0], chain.breaks[-1], 301)
    assert np.abs(kernel_points(spline, u) - chain.evaluate(u)).max() <= 1e-12


def test_corner_splits_branches_and_bspline_stays_exact():
    carrier = paraboloid_carrier([0.25, 0.25])
    a, b = build_chains(carrier, [arc_nodes(0.5, 4, 0.1, 0.7), arc_nodes(0.5, 4, 0.7, 1.3)], 1e-9)
    assert len(branches([a, b], closed=False)) == 1  # same circle: tangent continuous at the joint
    kink = build_chains(paraboloid_carrier([0.25]), [arc_nodes(0.5, 4, 0.1, 0.7)[::-1]], 1e-9)[0]  # turns back
    parts = branches([a, kink], closed=False)
    assert len(parts) == 2
    whole = concatenate(parts)
    spline = whole.to_bspline()
    assert spline["mults"].count(3) == 1  # the corner keeps full multiplicity
    assert whole.pole_count() == len(spline["poles"])
    u = np.linspace(whole.breaks[0], whole.breaks[-1], 401)
    assert np.abs(kernel_points(spline, u) - whole.evaluate(u)).max() <= 1e-12


def test_circle_and_line_recognised_exactly():
    chain = build_chains(paraboloid_carrier([0.64]), [arc_nodes(0.8, 5)], 1e-9)[0]
    arc = recognise(chain, 1e-8)
    assert arc.kind == "arc" and abs(arc.radius - 0.8) <= 1e-9 and np.abs(arc.centre).max() <= 1e-9
    assert arc.a0 == pytest.approx(0.05, abs=1e-9) and arc.a1 == pytest.approx(np.pi / 2 - 0.05, abs=1e-9)
    # the rational quadratic form is on the circle
    spline = arc.to_bspline()
    pts = kernel_points(spline, np.linspace(0, spline["knots"][-1], 101))
    assert np.abs(np.linalg.norm(pts, axis=1) - 0.8).max() <= 1e-12
    # a plane z = x + 2 y cut by x = 0.3 (normal (1, 0, 0)): a straight line
    stack = _stack({(1, 0): 1.0}, {(0, 1): 1.0}, {(1, 0): 1.0, (0, 1): 2.0}, (1, 0, 0))
    carrier = SectionCarrier(stack[None], [0], [0.3], (1, 0, 0))
    line = build_chains(carrier, [np.array([[0.3, 0.0], [0.3, 0.4], [0.3, 1.0]])], 1e-9)[0]
    assert line.spans == 1
    assert recognise(line, 1e-9).kind == "line"


def test_chord_samples_are_within_the_chord_tolerance():
    chain = build_chains(paraboloid_carrier([0.64]), [arc_nodes(0.8, 5)], 1e-10)[0]
    for chord in (1e-3, 1e-6):
        pts = chain.sample(chord)
        mid = 0.5 * (pts[:-1] + pts[1:])
        sag = 0.8 - np.linalg.norm(mid, axis=1)  # chord midpoints lie inside the circle
        assert sag.max() <= chord + 1e-10
    assert sag.max() >= chord / 20  # at a chord finer than the spans: not absurdly dense


def test_chord_samples_of_many_chains_together():
    """``samples_of`` evaluates chains of two circles (radius 0.8 and 0.5, one run backwards)
    together: each chain's samples run from its start to its end along its own circle, with
    their chords within the chord tolerance and their parameter images on the same circle."""
    carrier = paraboloid_carrier([0.64, 0.25])
    big, small = build_chains(carrier, [arc_nodes(0.8, 5), arc_nodes(0.5, 4, 0.3, 2.5)], 1e-10)
    chains = [big, small.reversed(), big.piece(big.breaks[0] + 0.1, big.breaks[-1] - 0.2)]
    radii = [0.8, 0.5, 0.8]
    chord = 1e-5
    for chain, r, (u, pts, q) in zip(chains, radii, samples_of(chains, chord)):
        assert np.allclose(pts[0], chain.start, atol=1e-15) and np.allclose(pts[-1], chain.end, atol=1e-12)
        assert np.all(np.diff(u) > 0) and u[0] == pytest.approx(chain.breaks[0]) and u[-1] == pytest.approx(chain.breaks[-1])
        assert np.abs(np.linalg.norm(pts, axis=1) - r).max() <= 1e-9
        mid = 0.5 * (pts[:-1] + pts[1:])
        assert (r - np.linalg.norm(mid, axis=1)).max() <= chord + 1e-9
        true = carrier.points(q, np.full(len(q), 0 if r == 0.8 else 1))
        assert np.abs(np.linalg.norm(true, axis=1) - r).max() <= 1e-7


def test_refinement_that_runs_out_of_levels_still_checks_every_span(monkeypatch):
    """With the refinement cut short (``MAX_LEVELS`` of 1, as a span that never converges
    meets its 40), the spans made by the last split are checked too: coarsening and the chain
    then read every span's check, and the error left is reported. Before, the last split's
    spans were never checked and coarsening failed on them (an IndexError, seen offsetting a
    section of OCCT's ``bottle.brep``)."""
    from freecad_cagd.core.curves import build
    monkeypatch.setattr(build, "MAX_LEVELS", 1)
    d, tol = 0.64, 1e-12
    chain = build_chains(paraboloid_carrier([d]), [arc_nodes(0.8, 3)], tol)[0]
    u = np.linspace(chain.breaks[0], chain.breaks[-1], 401)
    truth = np.abs(np.hypot(*chain.evaluate(u).T) - 0.8).max()  # the true circle, radius 0.8
    assert chain.check["max_error"] > tol and truth <= 4 * chain.check["max_error"]


def test_polylines_that_are_each_one_point_build_no_chain():
    """Nodes that repeat each other (the two ends of a stretch of an offset that closes on
    itself within rounding) leave a polyline no span: each such polyline gets None, also
    when no polyline of the build has a span (that build once failed on an empty check)."""
    d = 0.64
    point = arc_nodes(0.8, 2, 0.3, 0.3)
    assert build_chains(paraboloid_carrier([d, d]), [point, point], 1e-8) == [None, None]
    chains = build_chains(paraboloid_carrier([d, d]), [point, arc_nodes(0.8, 5)], 1e-8)
    assert chains[0] is None and chains[1] is not None
