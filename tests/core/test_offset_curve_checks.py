"""The offset's spans checked at the sampler's true points (``offset_curves.OffsetCarrier``).

An ellipse's offset ``O(t) = E(t) + d N(t)`` is known in closed form. The carrier checks a
span that holds enough of the sampler's points at those points (each strictly inside the
span, and exactly the offset there), and the chain it builds stays within its tolerance
of the closed-form offset at 2000 points, each measured by Newton on ``|X - O(t)|``; so does
the chain of a piece whose fast frames are off its exact ones (it is checked on the exact
frames and built again on them).
"""
import numpy as np

from freecad_cagd.core import offset_chains
from freecad_cagd.core.curves.build import build_chains
from freecad_cagd.core.curves.chain import SpanChain
from freecad_cagd.core.curves.offset_curves import OffsetCarrier, offset_curves
from freecad_cagd.core.offsets.pieces import Piece, chain_pieces, sample_frames

A, B, D, TOL = 5.0, 2.0, 0.7, 1e-6


def ellipse(calls):
    def batch(ts):
        ts = np.asarray(ts, float).reshape(-1)
        calls.append(len(ts))
        c, s = np.cos(ts), np.sin(ts)
        out = np.empty((len(ts), 3, 2))
        out[:, 0] = np.column_stack([A * c, B * s])
        out[:, 1] = np.column_stack([-A * s, B * c])
        out[:, 2] = np.column_stack([-A * c, -B * s])
        return out
    return Piece(lambda t: batch([t])[0], (0.0, 2.0), batch=batch)


def true_offset(t):
    c, s = np.cos(t), np.sin(t)
    speed = np.hypot(A * s, B * c)
    return np.column_stack([A * c + D * B * c / speed, B * s + D * A * s / speed])  # the right side


def distance_to_offset(X):
    """Distance of points to the closed-form offset: the nearest of a dense grid, then Newton
    on the squared distance with derivatives by central differences (step 1e-6)."""
    grid = np.linspace(-0.2, 2.2, 20001)
    O = true_offset(grid)
    t = grid[np.argmin(((X[:, None, :] - O[None]) ** 2).sum(-1), axis=1)]
    h = 1e-6
    for _ in range(8):
        f = lambda u: ((X - true_offset(u)) ** 2).sum(1)
        g = (f(t + h) - f(t - h)) / (2 * h)
        g2 = (f(t + h) - 2 * f(t) + f(t - h)) / (h * h)
        t = t - g / np.where(g2 > 0, g2, np.inf)
    return np.hypot(*(X - true_offset(t)).T)


def test_spans_with_enough_samples_are_checked_at_them():
    calls = []
    piece = ellipse(calls)
    t, P, N, speed, kappa = sample_frames(piece, TOL, D)
    carrier = OffsetCarrier([(piece, -1)], D)
    qa, qb = np.array([[t[0], 0.0], [t[5], 0.0]]), np.array([[t[40], 0.0], [t[7], 0.0]])
    guess = np.stack([np.column_stack([np.linspace(a, b, 7)[1:-1], np.zeros(5)])
                      for a, b in zip(qa[:, 0], qb[:, 0])])
    before = len(calls)
    q, truth = carrier.check_points(qa, qb, guess, np.zeros(2, int))
    wide = q[0, :, 0]
    assert set(wide) <= set(t) and np.all((wide > t[0]) & (wide < t[40]))  # samples, inside the span
    assert np.allclose(truth[0], true_offset(wide), atol=1e-12, rtol=0)
    # the narrow span's guesses with no sample strictly inside it within a quarter of their spacing
    inside = t[(t > qa[1, 0]) & (t < qb[1, 0])]
    spacing = (qb[1, 0] - qa[1, 0]) / 6
    fresh = sum(not np.any(np.abs(inside - g) <= 0.25 * spacing) for g in guess[1, :, 0])
    assert len(calls) == before + 1 and calls[-1] == fresh >= 3  # only they are evaluated anew
    assert np.allclose(truth[1], true_offset(q[1, :, 0]), atol=1e-12, rtol=0)


def test_the_chain_on_sampled_checks_stays_within_its_tolerance_of_the_true_offset():
    piece = ellipse([])
    t = sample_frames(piece, TOL, D)[0]
    nodes = np.column_stack([t[::16], np.zeros(len(t[::16]))])
    if nodes[-1, 0] != t[-1]:
        nodes = np.vstack([nodes, [t[-1], 0.0]])
    (chain,) = build_chains(OffsetCarrier([(piece, -1)], D), [nodes], 0.5 * TOL)
    u = np.linspace(chain.breaks[0], chain.breaks[-1], 2000)
    assert distance_to_offset(chain.evaluate(u)).max() <= 0.5 * TOL
    assert chain.spans < len(nodes)  # the check let it coarsen



def test_a_chain_off_the_exact_frames_is_built_again_on_them():
    """A piece whose fast frames (``batch``) are off its exact ones (``Piece.exact``, as an
    interpolant that failed would be) by 3 tolerances along the normal: the offset chain built
    on them fails its check on the exact frames and is built again on those, so it is within
    its tolerance of the closed-form offset (on the fast frames alone it would be 3 TOL off)."""
    exact = ellipse([]).batch

    def off(ts):
        out = exact(ts)
        D1 = out[:, 1]
        out[:, 0] += 3 * TOL * np.column_stack([-D1[:, 1], D1[:, 0]]) / np.hypot(*D1.T)[:, None]
        return out
    piece = Piece(lambda t: off([t])[0], (0.0, 2.0), batch=off)
    piece.exact = exact
    result = offset_chains(chain_pieces([piece], 1e-9), D, "right", "sharp", TOL)
    chains = [s for parts in offset_curves(result.chains, D, TOL) for shapes in parts for s in shapes
              if isinstance(s, SpanChain)]
    assert chains
    for chain in chains:
        u = np.linspace(chain.breaks[0], chain.breaks[-1], 2000)
        assert distance_to_offset(chain.evaluate(u)).max() <= 0.5 * TOL
        assert chain.check["max_error"] <= 0.5 * TOL


def _bspline_points(spline, k):
    """``k`` points of a {"degree", "knots", "mults", "poles"} B-spline (scipy's evaluation)."""
    from scipy.interpolate import BSpline
    knots = np.repeat(spline["knots"], spline["mults"])
    curve = BSpline(knots, np.asarray(spline["poles"], float), spline["degree"])
    return curve(np.linspace(knots[0], knots[-1], k))


def test_an_uncut_offset_is_one_compact_bspline_within_tolerance_of_the_true_offset():
    """The ellipse arc's right offset at d = 0.7 (below its cusp distance b^2 / a = 0.8: not
    cut) is written as one quintic B-spline fitted to the offset sampler's true points: at
    2000 points (scipy's evaluation) it is within the tolerance of the closed-form offset,
    its sampled error is below the share asked, and it has far fewer poles than the sampler
    has points."""
    from freecad_cagd.core.curves.compact import CompactSpline
    from freecad_cagd.core.curves.offset_curves import written_offsets
    piece = ellipse([])
    result = offset_chains(chain_pieces([piece], 1e-9), D, "right", "sharp", TOL)
    (shapes,) = written_offsets(result.chains, D, TOL)
    (form,) = shapes
    assert isinstance(form, CompactSpline) and form.error <= 0.75 * TOL
    assert distance_to_offset(_bspline_points(form.spline, 2000)).max() <= TOL
    assert len(form.spline["poles"]) * 10 < len(sample_frames(piece, TOL, D)[0])
