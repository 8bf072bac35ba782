"""The offset sampler and its one-dimensional searches, against closed forms.

* A curve with a kink far below the corner angle (two patches meeting G1 only to 2e-6 rad,
  as on ``sample:die``) is sampled in a few levels, and the sampled offset is within the
  tolerance of the true offset: the two offset lines and the arc of radius ``d`` between them.
* Sampled first at ``d = 0`` and then at ``d``, an ellipse is probed again only where the
  bound kept from the first pass fails at ``d``, and its chords at ``+-d`` still lie within
  ``tol / 4`` of the closed-form offsets.
* An arc is sampled in closed form: one evaluation of equal steps, as few as keep its
  chords at ``+-d`` within ``tol / 4`` of the true arcs of radius ``r -+ d``.
* ``maximise`` finds the ellipse's largest curvature ``a / b^2`` (radius ``b^2 / a``) to 1e-12
  in a handful of calls; ``_bisect`` finds simple roots to rounding in about ten.
"""
import math

import numpy as np

from freecad_cagd.core.offsets import pieces as offset_pieces
from freecad_cagd.core.offsets.pieces import Piece, maximise, sample_frames

DELTA = 2e-6  # the kink's turn (rad)
TOL = 1e-5
D = 9.0


def kinked_piece(calls):
    """``(t, 0)`` for ``t < 1/2``, then the line turned by ``DELTA`` about ``(1/2, 0)``."""
    c, s = math.cos(DELTA), math.sin(DELTA)

    def batch(ts):
        ts = np.asarray(ts, float).reshape(-1)
        calls.append(len(ts))
        out = np.zeros((len(ts), 3, 2))
        after = ts >= 0.5
        out[:, 0, 0] = np.where(after, 0.5 + (ts - 0.5) * c, ts)
        out[:, 0, 1] = np.where(after, (ts - 0.5) * s, 0.0)
        out[:, 1, 0] = np.where(after, c, 1.0)
        out[:, 1, 1] = np.where(after, s, 0.0)
        return out
    return Piece(lambda t: batch([t])[0], (0.0, 1.0), batch=batch)


def distance_to_polyline(q, V):
    A, B = V[:-1], V[1:]
    AB = B - A
    u = np.clip(np.einsum("qij,ij->qi", q[:, None] - A[None], AB) / np.einsum("ij,ij->i", AB, AB), 0, 1)
    foot = A[None] + u[..., None] * AB[None]
    return np.hypot(*(q[:, None] - foot).transpose(2, 0, 1)).min(axis=1)


def test_a_tiny_kink_is_sampled_in_few_levels_and_the_offset_stays_within_tol():
    calls = []
    piece = kinked_piece(calls)
    t, P, N, _speed, _kappa = sample_frames(piece, TOL, D)
    assert len(calls) <= 4, calls  # before: one level per halving, down to rounding (40 levels)
    for side in (1.0, -1.0):
        V = P + side * D * N
        dense = np.linspace(0.0, 1.0, 4001)
        before, after = dense[dense < 0.5], dense[dense >= 0.5]
        c, s = math.cos(DELTA), math.sin(DELTA)
        n0, n1 = np.array([0.0, 1.0]), np.array([-s, c])
        true = np.vstack([np.column_stack([before, 0 * before]) + side * D * n0,
                          np.column_stack([0.5 + (after - 0.5) * c, (after - 0.5) * s]) + side * D * n1])
        ang = np.linspace(0.0, DELTA, 50)  # the arc about the kink joins the two offset lines
        arc = np.array([0.5, 0.0]) + side * D * np.column_stack([-np.sin(ang), np.cos(ang)])
        assert distance_to_polyline(np.vstack([true, arc]), V).max() <= TOL


def ellipse_piece(a, b, calls, domain=(0.0, 2.0)):
    """``(a cos t, b sin t)`` with its first two derivatives, counting the evaluated points."""
    def batch(ts):
        ts = np.asarray(ts, float).reshape(-1)
        calls.append(len(ts))
        c, s = np.cos(ts), np.sin(ts)
        return np.stack([np.column_stack([a * c, b * s]), np.column_stack([-a * s, b * c]),
                         np.column_stack([-a * c, -b * s])], axis=1)
    return Piece(lambda t: batch([t])[0], domain, batch=batch)


def test_a_larger_distance_probes_again_only_where_the_kept_bound_fails():
    a, b, tol, d = 5.0, 3.0, 1e-6, 2.0
    calls = []
    piece = ellipse_piece(a, b, calls)
    t0 = sample_frames(piece, tol, 0.0)[0]
    calls.clear()
    t, P, N, _speed, _kappa = sample_frames(piece, tol, d)
    # probed again: at most each interval of the first pass once (where its kept bound fails at d),
    # then each new sample with its interval's midpoint
    assert sum(calls) <= (len(t0) - 1) + 2 * len(t), (sum(calls), len(t0), len(t))
    # the fewest chords within tol / 4 of a curve of curvature k: its integral of sqrt(k / (2 tol)),
    # here for the source (c = 0) and its offsets O_c (curvature k / (1 - c k), speed |P'| (1 - c k))
    u = np.linspace(0.0, 2.0, 200001)
    x1, y1, x2, y2 = -a * np.sin(u), b * np.cos(u), -a * np.cos(u), -b * np.sin(u)
    speed = np.hypot(x1, y1)
    k = (x1 * y2 - y1 * x2) / speed ** 3
    fewest = {c: np.trapz(np.sqrt(np.abs(k / (1 - c * k)) / (2 * tol)) * speed * np.abs(1 - c * k), u)
              for c in (-d, 0.0, d)}
    assert len(t0) - 1 <= 1.1 * fewest[0.0]
    assert len(t) - 1 <= 1.15 * max(fewest.values())
    dense = np.linspace(0.0, 2.0, 20001)
    C = np.column_stack([a * np.cos(dense), b * np.sin(dense)])
    T = np.column_stack([-a * np.sin(dense), b * np.cos(dense)])
    n = np.column_stack([-T[:, 1], T[:, 0]]) / np.hypot(*T.T)[:, None]
    i = np.clip(np.searchsorted(t, dense, side="right") - 1, 0, len(t) - 2)
    for side in (1.0, -1.0):  # each true point against the chord of its own interval
        V, Q = P + side * d * N, C + side * d * n
        A, AB = V[i], V[i + 1] - V[i]
        u = np.clip(np.einsum("ij,ij->i", Q - A, AB) / np.einsum("ij,ij->i", AB, AB), 0.0, 1.0)
        assert np.hypot(*(Q - A - u[:, None] * AB).T).max() <= 0.25 * tol * 1.001


def test_an_arc_is_sampled_in_one_evaluation_of_the_fewest_equal_steps():
    r, tol, d, sweep = 5.0, 1e-6, 2.0, 2.2
    piece = offset_pieces.piece_from_arc((1.0, -2.0), (1.0, 0.0), (0.0, 1.0), r, (0.3, 0.3 + sweep))
    calls = []
    batch = piece.batch
    piece.batch = lambda ts: calls.append(len(np.atleast_1d(ts))) or batch(ts)
    t, P, N, _speed, kappa = sample_frames(piece, tol, d)
    assert len(calls) == 1 and np.allclose(np.diff(t), np.diff(t)[0], rtol=1e-12, atol=0)
    for rho in (r + d, r - d, r):  # the chords of P + c N, c = -d, d, 0, sag by rho (1 - cos(h / 2))
        sag = rho * (1.0 - math.cos(0.5 * (t[1] - t[0])))
        assert sag <= 0.25 * tol
    fewer = 2.0 * math.acos(1.0 - 0.25 * tol / (r + d))  # one step less would sag above tol / 4
    assert (len(t) - 2) * fewer < sweep <= (len(t) - 1) * fewer
    c = np.array([1.0, -2.0])
    for side in (1.0, -1.0):
        assert np.allclose(np.hypot(*(P + side * d * N - c).T), r - side * d, rtol=0, atol=1e-12)
    assert np.allclose(kappa, 1.0 / r, rtol=1e-12)


def test_maximise_finds_the_ellipse_curvature_maximum_in_few_calls():
    a, b = 5.0, 3.0
    calls = []

    def kappa(t):
        t = np.asarray(t, float)
        calls.append(t.size)
        return a * b / (a * a * np.sin(t) ** 2 + b * b * np.cos(t) ** 2) ** 1.5
    for lo, hi in ((-0.2, 0.3), (-0.21, 0.37), (math.pi - 0.4, math.pi + 0.1)):
        calls.clear()
        t, k = maximise(kappa, lo, hi)
        assert abs(1.0 / k - b * b / a) <= 1e-12 and len(calls) <= 8
        assert abs(math.remainder(t, math.pi)) <= 1e-6


def test_maximise_of_a_monotone_function_is_its_end():
    t, v = maximise(lambda u: np.asarray(u, float) ** 3, 0.0, 2.0)
    assert (t, v) == (2.0, 8.0)


def test_bisect_finds_simple_roots_to_rounding_in_few_calls():
    for f, root in ((lambda x: math.cos(x) - x, 0.7390851332151607),
                    (lambda x: x * x - 0.5, math.sqrt(0.5)),
                    (lambda x: math.exp(30 * x) - 2.0, math.log(2.0) / 30)):
        calls = []

        def counted(x, f=f):
            calls.append(x)
            return f(x)
        x = offset_pieces._bisect(counted, 0.0, 1.0)
        assert abs(x - root) <= 4e-16 and len(calls) <= 30


def test_a_few_sample_outline_gets_a_coarse_grid_that_still_finds_its_bottleneck():
    """A thin 10 x 2 rectangle, turned by 0.3 rad: 8 adaptive samples, so the double-normal
    grid has MIN_GRID_POINTS points; its inside collides at half the width, 1 (a family of
    double normals between the long sides, found to the grid's spacing)."""
    from freecad_cagd.core.offsets import critical
    from freecad_cagd.core.offsets.pieces import chain_pieces, piece_from_segment
    c, s = math.cos(0.3), math.sin(0.3)
    corners = [np.array([c * x - s * y, s * x + c * y]) for x, y in ((0, 0), (10, 0), (10, 2), (0, 2))]
    chains = chain_pieces([piece_from_segment(corners[k], corners[(k + 1) % 4]) for k in range(4)], 1e-9)
    grid = critical._grid(chains, TOL)
    assert len(grid[2]) <= critical.MIN_GRID_POINTS + 4
    inside = critical.critical_distances(chains, "left", TOL)[0]
    spacing = 24.0 / critical.MIN_GRID_POINTS
    assert abs(inside["collision"] - 1.0) <= spacing and inside["cusp"] is None
    assert critical.critical_distances(chains, "right", TOL)[0]["collision"] is None


def test_a_sampling_over_its_limit_stops_before_evaluating_and_caches_nothing():
    calls = []
    piece = ellipse_piece(5.0, 3.0, calls)
    assert sample_frames(piece, 1e-6, 2.0, limit=100) is None
    assert not piece.cache and sum(calls) < 2000  # stopped at the first resampling, well before 2691
    assert len(sample_frames(piece, 1e-6, 2.0)[0]) > 100


def test_the_double_normal_grid_follows_the_turning_not_the_tolerance():
    """An ellipse arc (5 cos t, 3 sin t), t in [0, 6], turns by the closed-form change of its
    tangent angle; its collision grid has one point per ``GRID_TURN`` of that turning (within
    two), at tolerances 1e-5 and 1e-8 alike, though the sampler's chords then need some 30 times
    as many samples."""
    from freecad_cagd.core.offsets import critical
    from freecad_cagd.core.offsets.pieces import chain_pieces
    t = np.linspace(0.0, 6.0, 200001)
    turning = float(np.ptp(np.unwrap(np.arctan2(3.0 * np.cos(t), -5.0 * np.sin(t)))))
    want = math.ceil(turning / critical.GRID_TURN)
    assert critical.MIN_GRID_POINTS < want < critical.GRID_POINTS
    counts, samples = [], []
    for tol in (1e-5, 1e-8):
        piece = ellipse_piece(5.0, 3.0, [], (0.0, 6.0))
        chains = chain_pieces([piece], 1e-9)
        counts.append(len(critical._grid(chains, tol)[2]))
        samples.append(len(sample_frames(piece, tol, 0.0)[0]))
    assert all(abs(c - want) <= 2 for c in counts) and samples[1] > 20 * samples[0]
