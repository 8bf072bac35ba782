"""Small loops near a tangent plane (issue 12): the paraboloid bump ``z = 1 - x^2 - y^2``
(one biquadratic Bezier patch, exact) cut just below its top at ``z = 1 - (k tol / 2)^2``
is the circle of radius ``k tol / 2`` about the z axis (closed form).

* diameters of 2, 10 and 100 tolerances: one closed loop, every point within tol of that
  circle and on the plane;
* below the tolerance: one isolated point, with a message saying so;
* exactly at the top: one isolated point, (0, 0, 1); just above: nothing.
"""
import numpy as np
import pytest

from freecad_cagd.core import BSplineSurface
from freecad_cagd.core.sections.surface import section_surface

TOL = 1e-6


def bump():
    xs, sq = [-1.0, 0.0, 1.0], [1.0, -1.0, 1.0]  # x = 2s - 1 and the Bernstein coefficients of x^2
    poles = np.array([[[xs[i], xs[j], 1.0 - sq[i] - sq[j]] for j in range(3)] for i in range(3)])
    return BSplineSurface(2, 2, [0, 0, 0, 1, 1, 1], [0, 0, 0, 1, 1, 1], poles)


def section(level):
    (sec,) = section_surface(bump(), (0, 0, 1), [level], TOL)
    return sec


@pytest.mark.parametrize("times", [2, 10, 100])
def test_loop_a_few_tolerances_wide_is_one_closed_curve(times):
    radius = times * TOL / 2
    level = 1.0 - radius ** 2
    sec = section(level)
    assert [c.kind for c in sec.components] == ["closed"], sec.messages
    pts = sec.components[0].points
    assert len(pts) >= 8
    assert np.abs(np.hypot(pts[:, 0], pts[:, 1]) - radius).max() <= TOL
    assert np.abs(pts[:, 2] - level).max() <= 1e-12
    # it goes once round the axis
    ang = np.unwrap(np.arctan2(pts[:, 1], pts[:, 0]))
    assert abs(abs(ang[-1] - ang[0]) - 2 * np.pi) < 1e-6


def test_loop_below_the_tolerance_is_a_point_with_a_message():
    radius = 0.25 * TOL
    sec = section(1.0 - radius ** 2)
    assert [c.kind for c in sec.components] == ["point"]
    assert np.linalg.norm(sec.components[0].points[0] - [0, 0, 1]) <= TOL
    assert any("below the tolerance" in m and "point" in m for m in sec.messages), sec.messages


def test_at_the_top_one_isolated_point_above_it_nothing():
    sec = section(1.0)
    assert [c.kind for c in sec.components] == ["point"]
    assert np.linalg.norm(sec.components[0].points[0] - [0, 0, 1]) <= 1e-12
    for above in (1.0 + 1e-9, 1.0 + TOL):
        sec = section(above)
        assert sec.components == [] and "plane misses the shape" in sec.messages


def test_tracing_fallback_is_reported_per_plane_and_in_the_json():
    # an oval of radius 1e-8 in a patch of size 2: double-precision tracing stalls and the
    # tracer closes its arcs by chords; that fallback must reach the plane's messages
    sec = section(1.0 - 1e-16)
    assert any("closed by a straight chord" in m for m in sec.messages), sec.messages
    assert any("closed by a straight chord" in m for m in sec.to_dict()["messages"])
