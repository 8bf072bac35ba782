"""Collision distances where one side's normal faces the other part only from one end.

Truth in closed form, and the trimming itself as the witness that the reported distance is
where the offset stops being a faithful copy:

* an eccentric annulus (circles of radii 5 about 0 and 2 about (1/2, 0)): the narrowest gap is
  2.5 wide, between (5, 0) and (2.5, 0), so both sides collide at 1.25 - inwards the outer
  circle's offset meets the hole, outwards the hole's offset meets the outer circle (whose own
  outward offset runs away: the double normal faces that side at one end only);
* a "J" without corners whose open end points at its own first segment from 1 away: the end's
  offset is the circle about it, so the left side collides at 1/2 (no double normal there).
"""
import math

import numpy as np
import sympy as sp

from freecad_cagd.core.offsets.critical import critical_distances
from freecad_cagd.core.offsets.pieces import chain_pieces, piece_from_expressions, piece_from_segment
from freecad_cagd.core.offsets.trim import offset_chains

TOL = 1e-5
T = sp.Symbol("t")


def annulus():
    outer = piece_from_expressions(5 * sp.cos(T), 5 * sp.sin(T), (0, 2 * math.pi))
    hole = piece_from_expressions(sp.Rational(1, 2) + 2 * sp.cos(T), 2 * sp.sin(T), (0, 2 * math.pi))
    return chain_pieces([outer, hole], 1e-9)


def arc(cx, cy, r, a0, a1):
    return piece_from_expressions(cx + r * sp.cos(T), cy + r * sp.sin(T), (a0, a1))


def hook():
    """(-10, 0) -> (0, 0), half circle of radius 2 up to (0, 4), -> (-6, 4), quarter circle of
    radius 1 down to (-7, 3), -> (-7, 1): turning left throughout, G1 everywhere."""
    pieces = [piece_from_segment(np.array([-10.0, 0.0]), np.array([0.0, 0.0])),
              arc(0, 2, 2, -math.pi / 2, math.pi / 2),
              piece_from_segment(np.array([0.0, 4.0]), np.array([-6.0, 4.0])),
              arc(-6, 3, 1, math.pi / 2, math.pi),
              piece_from_segment(np.array([-7.0, 3.0]), np.array([-7.0, 1.0]))]
    return chain_pieces(pieces, 1e-9)


def length(result):
    return sum(float(np.hypot(*np.diff(pts, axis=0).T).sum()) for ch in result.chains for pts, _ in ch.parts)


def test_an_eccentric_annulus_collides_on_both_sides_at_half_its_narrowest_gap():
    chains = annulus()
    for side in ("left", "right"):
        crit = critical_distances(chains, side, TOL)[0]
        assert abs(crit["collision"] - 1.25) <= 1e-9 and crit["first"] == crit["collision"]
        assert np.allclose(sorted(map(tuple, crit["collision_between"])), [(2.5, 0.0), (5.0, 0.0)], atol=1e-6)
    below = offset_chains(chains, 1.2, "right", "round", TOL)  # two whole circles, radii 6.2 and 3.2
    assert len(below.chains) == 2 and all(ch.closed for ch in below.chains)
    assert abs(length(below) - 2 * math.pi * (6.2 + 3.2)) <= 1e-3
    above = offset_chains(chains, 1.3, "right", "round", TOL)  # the hole's offset is cut by the outline
    assert length(above) < 2 * math.pi * (6.3 + 3.3) - 0.1


def test_an_open_end_pointing_at_its_own_chain_collides_at_half_the_gap():
    chains = hook()
    assert len(chains) == 1 and not chains[0].closed
    left, right = critical_distances(chains, "both", TOL)
    assert abs(left["collision"] - 0.5) <= 1e-9 and not left["concave_corners"]
    assert np.allclose(sorted(map(tuple, left["collision_between"])), [(-7.0, 0.0), (-7.0, 1.0)], atol=1e-6)
    assert abs(left["cusp"] - 1.0) <= 1e-9 and left["first"] == left["collision"]
    assert right["cusp"] is None
    # on the right (outside) the last segment's end E = (-7, 1) has the right normal (-1, 0): the
    # circle tangent there through (-7 - a, 0) on the first segment has radius (a^2 + 1) / (2 a),
    # least (1) at a = 1; beyond d = 1 the raw offset's end lies within 1 < d of that segment
    assert abs(right["collision"] - 1.0) <= 1e-9 and right["first"] == right["collision"]
    assert np.allclose(sorted(map(tuple, right["collision_between"])), [(-8.0, 0.0), (-7.0, 1.0)], atol=1e-6)

    def raw_right(d):
        return 10 + math.pi * (2 + d) + 6 + 0.5 * math.pi * (1 + d) + 2
    assert abs(length(offset_chains(chains, 0.95, "right", "sharp", TOL)) - raw_right(0.95)) <= 1e-3
    # at d = 1.05 the last segment's offset x = -8.05 is nearer than d to the first segment below
    # y = d: its stretch from y = 1 to 1.05 is cut
    assert abs(length(offset_chains(chains, 1.05, "right", "sharp", TOL)) - (raw_right(1.05) - 0.05)) <= 1e-3

    def raw_length(d):  # the left offsets of the five pieces, joined end to end (all G1)
        return 10 + math.pi * (2 - d) + 6 + 0.5 * math.pi * (1 - d) + 2
    for d, faithful in ((0.45, True), (0.55, False)):
        res = offset_chains(chains, d, "left", "sharp", TOL)
        if faithful:
            assert len(res.chains) == 1 and abs(length(res) - raw_length(d)) <= 1e-3
        else:  # the first segment's offset passes within 1 - d < d of the end: cut there
            assert length(res) < raw_length(d) - 0.1


def test_a_curvature_that_jumps_at_a_break_gives_its_limit_from_the_left():
    """One piece: the cubic ``y = c x^2 + e x^3`` for ``x < 0`` joined G1 at the origin to its
    tangent line (a break of the piece). The curvature ``(2c + 6e x) / (1 + y'^2)^(3/2)`` rises
    with slope ``6e`` to ``2c`` as ``x -> 0-`` and is 0 beyond, so the left cusp distance is
    ``1 / (2 c)``: the limit from the left at the break, which the evaluation at the break (on the
    line) does not give, and which a search converging only linearly there misses by the slope
    times its last step."""
    from freecad_cagd.core.offsets.pieces import Piece
    c, e = 0.3, 0.5

    def batch(ts):
        ts = np.asarray(ts, float).reshape(-1)
        left = ts < 0
        out = np.zeros((len(ts), 3, 2))
        out[:, 0, 0], out[:, 1, 0] = ts, 1.0
        out[:, 0, 1] = np.where(left, c * ts ** 2 + e * ts ** 3, 0.0)
        out[:, 1, 1] = np.where(left, 2 * c * ts + 3 * e * ts ** 2, 0.0)
        out[:, 2, 1] = np.where(left, 2 * c + 6 * e * ts, 0.0)
        return out
    piece = Piece(lambda t: batch([t])[0], (-1.0, 1.0), breaks=(0.0,), batch=batch)
    (left,) = critical_distances(chain_pieces([piece], 1e-9), "left", TOL)
    assert abs(left["cusp"] - 1 / (2 * c)) <= 1e-9 * (1 / (2 * c))
    assert np.linalg.norm(np.asarray(left["cusp_at"]) - 0.0) <= 1e-6


def test_an_open_end_collides_where_its_tangent_disc_meets_another_chain():
    """Two segments with no double normal, (0, 0) -> (1, 0) and (1.5, 1) -> (3, 1): the disc
    tangent at the end (1, 0) on the left through the end (1.5, 1) has radius
    ((0.5^2 + 1^2) / (2 * 1)) = 0.625; beyond it the first segment's raw offset y = d ends nearer
    than d to (1.5, 1)."""
    chains = chain_pieces([piece_from_segment(np.array([0.0, 0.0]), np.array([1.0, 0.0])),
                           piece_from_segment(np.array([1.5, 1.0]), np.array([3.0, 1.0]))], 1e-9)
    assert len(chains) == 2
    for crit in critical_distances(chains, "both", TOL):  # on the right the same disc, from (1.5, 1)
        assert abs(crit["collision"] - 0.625) <= 1e-9 and crit["cusp"] is None
        assert np.allclose(sorted(map(tuple, crit["collision_between"])), [(1.0, 0.0), (1.5, 1.0)], atol=1e-9)
    assert abs(length(offset_chains(chains, 0.6, "left", "sharp", TOL)) - 2.5) <= 1e-6
    # at d = 0.65 the point (x, 0.65) is within d of (1.5, 1) for x > 1.5 - sqrt(d^2 - (1 - d)^2)
    cut = 1.0 - (1.5 - math.sqrt(0.65 ** 2 - 0.35 ** 2))
    assert abs(length(offset_chains(chains, 0.65, "left", "sharp", TOL)) - (2.5 - cut)) <= 1e-4
