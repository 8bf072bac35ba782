"""Written forms of chains (core.curves.compact) against closed forms of the true curves."""
import numpy as np

from freecad_cagd.core.curves import compact
from freecad_cagd.core.curves.assemble import concatenate
from freecad_cagd.core.curves.build import CHAIN_SHARE, build_chains
from freecad_cagd.core.curves.chain import SpanChain
from test_curves_core import arc_nodes, kernel_points, paraboloid_carrier


def _dense(spline, k=4001):
    return kernel_points(spline, np.linspace(spline["knots"][0], spline["knots"][-1], k))


def test_circle_arc_form_is_a_few_pole_quintic_within_tol_of_the_true_circle():
    tol = 1e-7
    chain = build_chains(paraboloid_carrier([0.64]), [arc_nodes(0.8, 9, 0.1, 2.9)], CHAIN_SHARE * tol)[0]
    own = len(chain.to_bspline()["poles"])
    form = compact.compact_forms([chain], CHAIN_SHARE * tol)[0]
    spline = form.to_bspline()
    assert spline["degree"] == compact.DEGREE and len(spline["poles"]) < own / 2, (len(spline["poles"]), own)
    deviation = np.abs(np.linalg.norm(_dense(spline, 20001), axis=1) - 0.8).max()
    # within tol of the true circle x^2 + y^2 = 0.8^2 everywhere, not only at the samples
    assert deviation <= tol
    assert np.allclose(spline["poles"][0], chain.start, atol=0) and np.allclose(spline["poles"][-1], chain.end, atol=0)
    # the sampled error it reports is the true one (the samples do not miss the largest deviation)
    assert abs(deviation - form.error) <= 0.05 * deviation


def _circle_in_five_pieces(tol):
    """The circle of radius 0.8 from angle 0.1 to 2.9 as five chains on five curves of the
    paraboloid carrier (joints between them), joined into one chain."""
    edges = np.linspace(0.1, 2.9, 6)
    return concatenate(build_chains(paraboloid_carrier([0.64] * 5),
                                    [arc_nodes(0.8, 4, a, b) for a, b in zip(edges, edges[1:])], CHAIN_SHARE * tol))


def test_circle_across_five_pieces_is_one_form_over_the_joints():
    """Five pieces of one circle (five curves of the carrier: joints between them), joined:
    one form with far fewer poles than the joined chain, within tol of the true circle."""
    tol = 1e-7
    chain = _circle_in_five_pieces(tol)
    assert len(set(chain.curve_ids.tolist())) == 5
    own = len(chain.to_bspline()["poles"])
    form = compact.compact_forms([chain], CHAIN_SHARE * tol)[0]
    spline = form.to_bspline()
    assert len(spline["poles"]) <= own / 2, (len(spline["poles"]), own)
    assert np.abs(np.linalg.norm(_dense(spline), axis=1) - 0.8).max() <= tol


def test_circle_is_written_as_its_arc_and_a_chain_without_carrier_as_itself():
    tol = 1e-7
    chain = build_chains(paraboloid_carrier([0.64]), [arc_nodes(0.8, 9, 0.1, 2.9)], CHAIN_SHARE * tol)[0]
    arc = compact.written_forms([chain], tol)[0]
    assert arc.kind == "arc" and abs(arc.radius - 0.8) <= 1e-9
    # no carrier to read true points from: nothing is fitted, the chain is kept
    bare = SpanChain(chain.cp, chain.breaks)
    assert compact.compact_forms([bare], CHAIN_SHARE * tol) == [None]


def test_points_of_a_cubic_spline_are_fitted_with_c2_knots_at_its_joints():
    """2001 points, equal parameter steps, of a planar cubic B-spline of 20 spans about a circle
    of radius 10 (poles' radii 1 % off at random, seed 3; scipy's evaluation); its third
    derivative jumps at every knot, which a quintic follows only as h^3 away from a knot of
    its own there. From one fit span per three of the cubic's, at 1e-6 the error stays above
    the tolerance all along and no joint stands out: the search with joints made knots when
    they get hot finds nothing; searched again with C2 knots at every joint from the start it
    finds a form within the tolerance at all its points (and, midway between them, within the
    tolerance of their chords plus the chords' own sag) and, at 20 000 points of it, within
    the tolerance of the true curve (the distance to a polyline of 400 001 true points, itself
    within 1e-9 of the curve)."""
    from scipy.interpolate import BSpline
    from scipy.spatial import cKDTree
    from freecad_cagd.core.geom2d import segment_distances
    rng = np.random.default_rng(3)
    spans, tol = 20, 1e-6
    knots = np.r_[[0.0] * 3, np.linspace(0.0, 1.0, spans + 1), [1.0] * 3]
    angle = np.linspace(0.0, 1.5 * np.pi, spans + 3)
    radius = 10.0 * (1.0 + 0.01 * rng.normal(size=spans + 3))
    curve = BSpline(knots, np.column_stack([radius * np.cos(angle), radius * np.sin(angle)]), 3)
    t = np.linspace(0.0, 1.0, 2001)
    x = curve(t)
    sag = segment_distances(curve(0.5 * (t[:-1] + t[1:])), x[:-1], x[1:]).max()  # the chords' own
    joints = np.arange(100, 2000, 100)  # the points at the cubic's inner knots
    hot = compact._points_state(x, joints[2::3], joints, False, False, 1.5 * sag)
    assert compact._search({0: hot}, tol, lambda thin: []) == {}
    (form,) = compact.fit_points([(x, joints[2::3], joints, False)], tol, 1.5 * sag)
    assert form is not None and form.to_points and form.error <= tol
    assert sum(m == compact.JOINT_MULT for m in form.spline["mults"]) == len(joints)
    truth = curve(np.linspace(0.0, 1.0, 400001))
    got = _dense(form.spline, 20001)
    j = np.clip(cKDTree(truth).query(got)[1], 1, len(truth) - 2)
    gap = np.full(len(got), np.inf)
    for a, b in ((truth[j - 1], truth[j]), (truth[j], truth[j + 1])):  # the two segments at the nearest
        ab = b - a
        w = np.clip(np.einsum("ij,ij->i", got - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
        gap = np.minimum(gap, np.hypot(*(got - a - w[:, None] * ab).T))
    assert gap.max() <= tol


def test_a_form_fitted_to_points_stays_within_the_chords_between_them():
    """``fit_points`` keeps a form only where, midway between every two consecutive samples (their
    mean chord parameter), it lies within ``tol + between`` of their chord. Points of random
    cubic B-splines (seed 11; scipy's evaluation), at equal parameter steps and at steps growing
    as ``s^3`` (600 times apart), ``between`` twice the chords' own largest sag, the cubic's knots
    as joints: every form returned, evaluated by scipy at those middles, keeps to it, and most
    cases give one."""
    from scipy.interpolate import BSpline
    from freecad_cagd.core.geom2d import segment_distances
    rng = np.random.default_rng(11)
    tol, found = 1e-5, 0
    for case in range(12):
        poles = np.cumsum(rng.normal(size=(7, 2)), axis=0)
        curve = BSpline(np.r_[[0.0] * 4, [0.25, 0.5, 0.75], [1.0] * 4], poles, 3)
        s = np.linspace(0.0, 1.0, 3001)
        t = s if case % 2 == 0 else s ** 3
        x = curve(t)
        between = 2 * segment_distances(curve(0.5 * (t[:-1] + t[1:])), x[:-1], x[1:]).max()
        joints = np.array([np.argmin(np.abs(t - k)) for k in (0.25, 0.5, 0.75)])
        (form,) = compact.fit_points([(x, np.arange(300, len(x) - 1, 300), joints, False)], tol, between)
        if form is None:
            continue
        found += 1
        spline = form.spline
        u = np.r_[0.0, np.cumsum(np.hypot(*np.diff(x, axis=0).T))]
        fitted = BSpline(np.repeat(spline["knots"], spline["mults"]), np.array(spline["poles"]), spline["degree"])
        assert form.error <= tol
        assert np.hypot(*(fitted(u) - x).T).max() <= tol * (1 + 1e-9)
        assert segment_distances(fitted(0.5 * (u[:-1] + u[1:])), x[:-1], x[1:]).max() <= tol + between
    assert found >= 7


def test_a_joined_chain_is_recognised_without_projecting_its_true_points_when_its_ends_do_not_fit():
    """Five pieces of a circle joined into one chain (its true points are projected only when
    asked for): recognised as the circle's arc, which needs them; the same chain with its
    control points stretched 1.3 times in y (span ends on an ellipse: on no line or circle) is
    rejected by its span ends alone, its true points never projected."""
    from freecad_cagd.core.curves.primitives import recognise
    tol = 1e-7
    joined = _circle_in_five_pieces(tol)
    assert joined._truth is None
    arc = recognise(joined, 0.5 * tol)
    assert arc is not None and arc.kind == "arc" and abs(arc.radius - 0.8) <= tol
    assert joined._truth is not None  # the arc was checked on them
    spiral = _circle_in_five_pieces(tol)
    spiral.cp = spiral.cp * np.array([1.0, 1.3])  # an ellipse's span ends: on no circle
    assert recognise(spiral, 0.5 * tol) is None and spiral._truth is None
