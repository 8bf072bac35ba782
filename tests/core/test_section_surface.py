"""``core.section_surface`` on kernel surfaces, with no FreeCAD: closed-form truth.

The paraboloid z = x^2 + y^2 over [-1, 1]^2 is an exact Bézier patch of degree
(2, 2); the saddle z = x y a bilinear one. Their sections are circles, a point
(the tangent plane at the minimum), nothing (below it), and two crossing lines
with a singular point at the saddle.
"""
import math

import numpy as np
import pytest

from freecad_cagd.core import BSplineSurface, section_surface
from freecad_cagd.core.errors import InputError

TOL = 1e-8


def paraboloid():
    x = [-1.0, 0.0, 1.0]
    a = [1.0, -1.0, 1.0]  # Bernstein coefficients of (2 s - 1)^2
    poles = [[(x[i], x[j], a[i] + a[j]) for j in range(3)] for i in range(3)]
    return BSplineSurface(2, 2, [0, 0, 0, 1, 1, 1], [0, 0, 0, 1, 1, 1], poles)


def saddle():
    poles = [[(x, y, x * y) for y in (-1.0, 1.0)] for x in (-1.0, 1.0)]
    return BSplineSurface(1, 1, [0, 0, 1, 1], [0, 0, 1, 1], poles)


def length(points):
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


@pytest.mark.parametrize("level", [0.04, 0.25, 0.81])
def test_paraboloid_sections_are_circles(level):
    sec, = section_surface(paraboloid(), (0, 0, 1), [level], tol=TOL)
    comp, = sec.components
    assert comp.kind == "closed"
    P = comp.points
    assert np.max(np.abs(P[:, 2] - level)) <= TOL
    assert np.max(np.abs(np.hypot(P[:, 0], P[:, 1]) - math.sqrt(level))) <= TOL
    # the closed polyline is inscribed in the circle: its length is below 2 pi r, by at most the sag
    assert 0 <= 2 * math.pi * math.sqrt(level) - length(P) <= 1e-5


def test_tangent_plane_gives_one_isolated_point_and_below_nothing():
    touch, below = section_surface(paraboloid(), (0, 0, 1), [0.0, -0.1], tol=TOL)
    comp, = touch.components
    assert comp.kind == "point" and np.allclose(comp.points[0], (0, 0, 0), atol=1e-7)
    assert below.components == [] and "misses" in " ".join(below.messages)


def test_saddle_level_through_the_saddle_point_crosses_there():
    sec, = section_surface(saddle(), (0, 0, 1), 0.0, tol=TOL)
    assert len(sec.singular_points) == 1 and np.allclose(sec.singular_points[0], (0, 0, 0), atol=1e-7)
    pts = np.vstack([c.points for c in sec.components])
    assert np.max(np.abs(pts[:, 2])) <= TOL
    assert np.max(np.minimum(np.abs(pts[:, 0]), np.abs(pts[:, 1]))) <= TOL   # on x = 0 or y = 0
    assert abs(sum(length(c.points) for c in sec.components) - 4.0) <= 1e-9  # two diagonals of length 2


def test_oblique_plane_and_bad_input():
    # plane x + z = 0.5 on the paraboloid: x^2 + x + y^2 = 0.5, a circle of radius sqrt(0.75)
    n = np.array([1.0, 0.0, 1.0]) / math.sqrt(2)
    sec, = section_surface(paraboloid(), (1, 0, 1), [0.5 / math.sqrt(2)], tol=TOL)
    P = np.vstack([c.points for c in sec.components])
    assert np.max(np.abs(P @ n - 0.5 / math.sqrt(2))) <= TOL
    assert np.max(np.abs(np.hypot(P[:, 0] + 0.5, P[:, 1]) - math.sqrt(0.75))) <= 2 * TOL
    assert [c.kind for c in sec.components] == ["open"]        # the square's side x = -1 cuts the circle
    assert abs(P[:, 0].min() + 1) <= 1e-9
    for bad in (dict(normal=(0, 0, 0), levels=[0]), dict(normal=(0, 0, 1), levels=[]),
                dict(normal=(0, 0, 1), levels=["1"]), dict(normal=(0, 0, 1), levels=[0], tol=-1),
                dict(normal=(0, 0, 1), levels=[0], tol=1e-20)):   # below double resolution at size 2
        with pytest.raises(InputError):
            section_surface(paraboloid(), **bad)


def test_a_joined_curve_below_the_tolerance_is_a_point_or_dropped_at_a_singular_point():
    """A joined curve whose points all lie within tol of one another (the plane touching a face
    where it ends: pieces of no length joined into a loop) has no curve to write: at a singular
    point it is dropped, elsewhere it becomes the point at its mean; both with a message. A curve
    of extent just above tol is kept as it is."""
    from freecad_cagd.core.sections.join import Component
    from freecad_cagd.core.sections.surface import _points_below_tolerance
    rng = np.random.default_rng(7)
    tol = 1e-6
    at = np.array([65.0, 1.0, -2.0])
    tiny = at + rng.uniform(-0.2 * tol, 0.2 * tol, size=(34, 3))
    other = tiny + [0.0, 5.0, 0.0]
    angle = np.linspace(0.0, 2.0 * math.pi, 40)
    kept = at + 0.6 * tol * np.c_[np.zeros(40), np.cos(angle), np.sin(angle)]  # diameter 1.2 tol
    comps = [Component("closed", tiny), Component("open", other), Component("closed", kept)]
    out, msgs = _points_below_tolerance(comps, [at], tol)
    assert [c.kind for c in out] == ["point", "closed"]
    assert np.allclose(out[0].points[0], other.mean(axis=0), atol=1e-15)
    assert out[1] is comps[2]
    assert len(msgs) == 2
    assert "a closed curve of extent" in msgs[0] and "is dropped at the singular point" in msgs[0]
    assert "an open curve of extent" in msgs[1] and "is drawn as the point" in msgs[1]
