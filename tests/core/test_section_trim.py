"""Core trimming, keyed joining and elementary sections, with no FreeCAD: closed-form truth.

* a straight carrier across a square "face" whose only samples are its two ends,
  both outside: the vertex-only test lost the inside stretch; the crossings keep it;
* pieces of two faces ending at the same key are joined whatever the gap between
  their own ends (the key's one point is used);
* the torus ``(sqrt(x^2+y^2) - 3)^2 + z^2 = 1`` against the plane ``x = c``: circles,
  lobes, node and isolated point where the closed form says;
* the parameters of points of a spindle torus (minor radius above the major one, as a
  screw's rounded head: EUCLID's ``screw.step``) and of a cone's nappe beyond its apex
  give those points back, so section carriers locate the face's edge crossings there.
"""
import math

import numpy as np
import pytest

from freecad_cagd.core.sections import analytic
from freecad_cagd.core.sections.join import join_tagged
from freecad_cagd.core.sections.trim import Crossing, split_carrier

FRAME = analytic.Frame((0, 0, 0), (0, 0, 1), (1, 0, 0), (0, 1, 0))


def _in_square(uv):
    return 0.0 <= uv[0] <= 1.0 and 0.0 <= uv[1] <= 1.0


def test_a_straight_section_keeps_the_stretch_between_two_outside_ends():
    sec = analytic.plane_section(FRAME, np.array([1.0, 0, 0]), 0.25, (-5, 5, -5, 5), 1e-9)
    # the plane z = 0 face cut by x = 0.25: the line runs from v = -5 to 5, ends outside the unit square
    (line,) = sec.carriers
    crossings = [Crossing(("e", 0, 0), (0.25, 0.0, 0.0), 1e-8), Crossing(("e", 2, 0), (0.25, 1.0, 0.0), 1e-8)]
    pieces = split_carrier(line, crossings, _in_square, 1e-9)
    assert len(pieces) == 1
    assert np.allclose(sorted(pieces[0].points[:, 1]), [0.0, 1.0], atol=1e-15)
    assert set(pieces[0].keys) == {("e", 0, 0), ("e", 2, 0)}


def test_pieces_with_the_same_keys_join_across_a_gap():
    a = np.array([[0.0, 0, 0], [1.0, 0, 0]])
    b = np.array([[1.0, 0, 0], [1.0, 1.0, 0]])
    c = np.array([[1.0, 1.0, 0.0], [0.02, 0.0, 0.0]])      # ends 0.02 from a's start: a model's gap
    c[-1] = a[0]                                             # the caller puts the key's one point there
    comps, sing, open_ends = join_tagged([(a, ("k0", "k1"), False), (b, ("k1", "k2"), False),
                                          (c, ("k2", "k0"), False)], join_tol=1e-9)
    assert [x.kind for x in comps] == ["closed"] and sing == [] and open_ends == []
    assert comps[0].length == pytest.approx(2 + math.sqrt(2), abs=1e-12)


def test_open_ends_report_their_keys():
    comps, _, open_ends = join_tagged([(np.array([[0.0, 0, 0], [1.0, 0, 0]]), (("e", 3, 0), None), False)])
    assert [x.kind for x in comps] == ["open"] and sorted(open_ends, key=repr) == sorted([("e", 3, 0), None], key=repr)


@pytest.mark.parametrize("c, lobes, node", [(0.5, 2, None), (2.0, 2, (2, 0, 0)), (3.0, 2, None)])
def test_torus_sections_by_planes_parallel_to_the_axis(c, lobes, node):
    torus = analytic.TorusSurface(FRAME, 3.0, 1.0)
    sec = analytic.torus_section(torus, np.array([1.0, 0, 0]), c, 1e-9)
    assert len(sec.carriers) == lobes
    for carrier in sec.carriers:
        p = carrier.points(carrier.t0, carrier.t1, 1e-7)
        assert np.allclose(p[:, 0], c, atol=1e-12)
        assert np.allclose((np.hypot(p[:, 0], p[:, 1]) - 3) ** 2 + p[:, 2] ** 2, 1.0, atol=1e-12)
        if node is not None:
            assert np.allclose(p[0], node, atol=1e-12) and np.allclose(p[-1], node, atol=1e-12)


def test_torus_tangent_planes():
    torus = analytic.TorusSurface(FRAME, 3.0, 1.0)
    point = analytic.torus_section(torus, np.array([1.0, 0, 0]), 4.0, 1e-9)
    assert point.carriers == [] and np.allclose(point.points, [(4, 0, 0)], atol=1e-12)
    top = analytic.torus_section(torus, np.array([0, 0, 1.0]), 1.0, 1e-9)
    (circle,) = top.carriers
    p = circle.points(circle.t0, circle.t1, 1e-9)
    assert np.allclose(np.hypot(p[:, 0], p[:, 1]), 3.0, atol=1e-12) and np.allclose(p[:, 2], 1.0, atol=1e-12)


def test_cone_through_its_apex():
    cone = analytic.ConeSurface(FRAME, 0.0, math.pi / 4)
    n = np.array([1.0, 0, -1]) / math.sqrt(2)
    tangent = analytic.cone_section(cone, n, 0.0, (0.0, 2 * math.sqrt(2)), 1e-9)
    (gen,) = tangent.carriers
    p = gen.points(gen.t0, gen.t1, 1e-9)
    assert np.allclose(p[:, 1], 0, atol=1e-12) and np.allclose(p[:, 0], p[:, 2], atol=1e-12)
    assert np.linalg.norm(p[-1] - p[0]) == pytest.approx(2 * math.sqrt(2), abs=1e-12)
    two = analytic.cone_section(cone, np.array([1.0, 0, 0]), 0.0, (0.0, 2.0), 1e-9)
    assert len(two.carriers) == 2                       # x = 0 through the apex: two generators
    none = analytic.cone_section(cone, np.array([0, 0, 1.0]), 0.0, (0.0, 2.0), 1e-9)
    assert none.carriers == [] and np.allclose(none.points, [(0, 0, 0)], atol=1e-12)


def test_sphere_circle_radius():
    sec = analytic.sphere_section(FRAME, 2.0, np.array([0, 0, 1.0]), 1.2, 1e-9)
    (circle,) = sec.carriers
    p = circle.points(circle.t0, circle.t1, 1e-9)
    assert np.allclose(np.hypot(p[:, 0], p[:, 1]), math.sqrt(4 - 1.44), atol=1e-12)


@pytest.mark.parametrize("major, minor", [(3.0, 1.0), (8.25, 54.873718663856)])
def test_torus_parameters_give_their_points_back(major, minor):
    """Points ``P(u, v)`` of a ring torus and of a spindle torus (fixed seed), the inner part of
    the spindle (``R + r cos v < 0``) included: ``parameters`` returns ``(u', v')`` with
    ``P(u', v') = P``. Before, the inner part got the parameters of another point."""
    surf = analytic.TorusSurface(FRAME, major, minor)
    rng = np.random.default_rng(3)
    u, v = rng.uniform(-math.pi, math.pi, 400), rng.uniform(0.0, 2 * math.pi, 400)
    P = surf.point(u, v)
    back = surf.point(*surf.parameters(P))
    assert np.abs(back - P).max() <= 1e-12 * (major + minor)
    assert (major + minor * np.cos(v) < 0).any() == (minor > major)


def test_a_section_of_a_cone_beyond_its_apex_locates_its_own_points():
    """The cone ``R = 7.5``, half-angle 45 degrees, on ``v`` in ``[-24.75, -17.68]`` (the nappe
    beyond the apex at ``v = -10.6``: the screw's countersunk head), cut by ``x = -5.37``: the
    hyperbola's carrier locates each of its points at its own parameter. Before, the polar
    angle there was taken for ``u`` (it is ``u + pi``), so the face's edge crossings were never
    found on the carrier and the piece ran past the face."""
    surf = analytic.ConeSurface(analytic.Frame((0, 0, 0), (0, 0, -1), (1, 0, 0), (0, -1, 0)), 7.5, math.pi / 4)
    sec = analytic.cone_section(surf, np.array([1.0, 0.0, 0.0]), -5.37, (-24.76, -17.67), 1e-9)
    (carrier,) = sec.carriers
    for t in np.linspace(carrier.t0, carrier.t1, 9)[1:-1]:
        assert abs(carrier.locator(carrier.xyz(np.array([t]))[0]) - t) <= 1e-12


def test_a_circle_of_a_spindle_torus_inner_part_locates_its_own_points():
    """The spindle torus ``R = 1``, ``r = 3`` cut across its axis at height 2.5: its circles lie at
    ``v`` with ``sin v = 5/6``, the one at ``v = pi - asin(5/6)`` on the inner part
    (``R + r cos v < 0``), where a point's polar angle is ``u + pi``; both carriers locate
    each of their points at its own parameter."""
    surf = analytic.TorusSurface(FRAME, 1.0, 3.0)
    sec = analytic.torus_section(surf, np.array([0.0, 0.0, 1.0]), 2.5, 1e-9)
    assert len(sec.carriers) == 2
    for carrier in sec.carriers:
        for t in np.linspace(0.3, 6.0, 7):
            assert abs(carrier.locator(carrier.xyz(np.array([t]))[0]) - t) <= 1e-12


def test_a_closed_torus_carrier_runs_on_periodically():
    """The torus ``R = 3``, ``r = 1`` cut along its axis at ``y = 1`` (the plane ``y = 1``
    cuts the tube into two closed loops, each a full turn of ``v``): a closed carrier's point at
    ``s + 1`` is its point at ``s``, and each point is located at its own ``s``, as the
    trimming takes a closed carrier's pieces across ``s = 1``. Before, the full turn used the
    turning-point parametrisation, which runs back after ``s = 1``: a quarter-tube fillet
    (OCCT's ``Axis_of_bearing.brep``) lost the piece that crossed it."""
    surf = analytic.TorusSurface(FRAME, 3.0, 1.0)
    sec = analytic.torus_section(surf, np.array([0.0, 1.0, 0.0]), 1.0, 1e-9)
    closed = [c for c in sec.carriers if c.closed]
    assert len(closed) == 2
    s = np.linspace(0.05, 0.95, 7)
    for carrier in closed:
        assert np.allclose(carrier.xyz(s + 1.0), carrier.xyz(s), rtol=0, atol=1e-12)
        for t in s:
            assert abs(carrier.locator(carrier.xyz(np.array([t]))[0]) - t) <= 1e-12


def test_a_point_near_a_steep_carrier_is_located_at_its_foot():
    """A cylinder of radius 10 whose axis is tilted 1.5e-7 from the cutting plane (OCCT's
    ``Bottom.brep``): its section over the face is an ellipse arc that runs about 7e7 along
    the axis per radian of ``u``. A crossing 1e-5 off the curve (an edge within its
    tolerance) read by its own ``u`` lands units away; Gauss-Newton from there finds the foot,
    1e-5 away. Before, such crossings were never located and the piece ran past the face."""
    A = np.array([0.0, -1.0, -1.5e-7])
    A /= np.linalg.norm(A)
    X = np.array([1.0, 0.0, 0.0])
    frame = analytic.Frame((0, 0, 0), A, X, np.cross(A, X))
    surf = analytic.ConeSurface(frame, 10.0, 0.0)
    sec = analytic.cone_section(surf, np.array([0.0, 0.0, 1.0]), 0.641, (-21.2, -5.98), 1e-9)
    assert sec.carriers
    for carrier in sec.carriers:
        t = carrier.t0 + 0.37 * (carrier.t1 - carrier.t0)
        P = carrier.xyz(np.array([t]))[0]
        off = P + 1e-5 * np.cross(A, P / np.linalg.norm(P))  # across the curve, along the circle
        assert carrier.locate(off)[1] <= 1.2e-5
