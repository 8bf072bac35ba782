"""The Chebyshev interpolant of a chain's exact frames (``core.curves.frame_interpolant``),
against closed forms.

* The section ``z = 0.64`` of the paraboloid ``z = x^2 + y^2`` is the circle of radius 0.8:
  the interpolated frames of its chain's exact piece have their points on that circle, their
  normals radial and their curvature ``1 / 0.8``, to rounding, at 5000 random parameters;
  ``exact=True`` evaluates the carrier itself, to the same truth; two circles of one carrier
  are built and evaluated together, one carrier call per pass.
* A function with a kink inside one span (``|w - 0.3|``, not analytic there) cannot be
  interpolated to the tolerance: the spans round the kink are halved until the limit and then
  evaluated exactly (their values are the function's own, bit for bit); the smooth spans are
  interpolated to rounding.
"""
import numpy as np

from freecad_cagd.core.curves.build import build_chains
from freecad_cagd.core.curves.exact_pieces import piece_from_chain
from freecad_cagd.core.curves.frame_interpolant import MAX_HALVINGS, FrameInterpolant
from freecad_cagd.core.curves.section_carrier import SectionCarrier


def circle_pieces(*radii):
    """The exact pieces of the sections of z = x^2 + y^2 (x = s, y = t) at z = radius^2, all on
    one carrier."""
    stack = np.zeros((5, 3, 3))
    stack[0, 1, 0] = stack[1, 0, 1] = 1.0
    stack[2, 2, 0] = stack[2, 0, 2] = 1.0
    stack[3, 0, 0] = 1.0
    stack[4] = stack[2]  # n = (0, 0, 1)
    carrier = SectionCarrier(stack[None], [0] * len(radii), [r ** 2 for r in radii], (0, 0, 1))
    a = np.linspace(0.05, 2.5, 9)
    chains = build_chains(carrier, [r * np.column_stack([np.cos(a), np.sin(a)]) for r in radii], 1e-7)
    return carrier, [piece_from_chain(chain) for chain in chains]


def circle_piece(radius=0.8):
    return circle_pieces(radius)[1][0]


def circle_errors(P, D1, D2, r):
    """Distances from the closed form of the circle of radius ``r`` (counter-clockwise): of the
    points, the unit normals (``-P / r``) and the curvatures (``1 / r``)."""
    speed = np.hypot(*D1.T)
    normal = np.column_stack([-D1[:, 1], D1[:, 0]]) / speed[:, None]
    kappa = (D1[:, 0] * D2[:, 1] - D1[:, 1] * D2[:, 0]) / speed ** 3
    return np.abs(np.hypot(*P.T) - r).max(), np.abs(normal + P / r).max(), np.abs(kappa - 1 / r).max()


def test_interpolated_frames_of_a_section_circle_are_its_closed_form():
    r = 0.8
    piece = circle_piece(r)
    u = np.random.default_rng(7).uniform(*piece.domain, 5000)
    for exact in (False, True):
        e_point, e_normal, e_kappa = circle_errors(*piece.frames(u, exact), r)
        assert e_point <= 1e-13 and e_normal <= 1e-11 and e_kappa <= 1e-10  # the left normal points in
    assert piece.batch.exact.sum() == 0  # every span interpolated (none evaluated point by point)


def test_pieces_on_one_carrier_are_built_and_evaluated_together():
    """Two circles (radii 0.8 and 0.5) of one carrier: ``prebuild`` builds both interpolants with
    one carrier call per pass (counted on the carrier), ``exact_arrays`` evaluates both in one
    call, and both give the closed forms as above."""
    from freecad_cagd.core.curves.exact_pieces import prebuild
    from freecad_cagd.core.offsets.pieces import exact_arrays
    carrier, pieces = circle_pieces(0.8, 0.5)
    calls = []
    own = carrier.curvature_frames
    carrier.curvature_frames = lambda q, ids, **kw: calls.append(len(ids)) or own(q, ids, **kw)
    prebuild(pieces)
    assert 1 <= len(calls) <= MAX_HALVINGS + 1 and all(p.interpolant.breaks is not None for p in pieces)
    passes = len(calls)
    rng = np.random.default_rng(9)
    u = [rng.uniform(*p.domain, 2000) for p in pieces]
    for r, p, t in zip((0.8, 0.5), pieces, u):
        e_point, e_normal, e_kappa = circle_errors(*p.frames(t), r)
        assert e_point <= 1e-13 and e_normal <= 1e-11 and e_kappa <= 1e-10
    arrays = exact_arrays(pieces, u)
    assert len(calls) == passes + 1
    for r, F in zip((0.8, 0.5), arrays):
        e_point, e_normal, e_kappa = circle_errors(F[:, 0], F[:, 1], F[:, 2], r)
        assert e_point <= 1e-13 and e_normal <= 1e-11 and e_kappa <= 1e-10


def test_spans_that_cannot_be_interpolated_are_evaluated_exactly():
    def exact_at(span, w):
        x = span + w  # two chain spans [0, 1], [1, 2]; a kink at 0.3
        f = np.abs(x - 0.3)
        out = np.zeros((len(w), 3, 2))
        out[:, 0, 0], out[:, 0, 1] = x, f
        out[:, 1, 0], out[:, 1, 1] = 1.0, np.sign(x - 0.3)
        return out
    fi = FrameInterpolant(exact_at, [0.0, 1.0, 2.0])
    u = np.random.default_rng(3).uniform(0.0, 2.0, 4000)
    F, E = fi(u), exact_at(np.minimum(u.astype(int), 1), u - np.minimum(u.astype(int), 1))
    near = np.abs(u - 0.3) <= 0.5 ** MAX_HALVINGS  # the sub-span holding the kink, at most this wide
    slow = fi.exact[np.clip(np.searchsorted(fi.breaks, u, side="right") - 1, 0, len(fi.span) - 1)]
    assert slow[np.abs(u - 0.3) < 1e-3].all() and not slow[~near].any()
    assert np.array_equal(F[slow], E[slow])
    assert np.abs(F - E).max() <= 1e-12


def test_chebyshev_rows_are_numpys_by_cosines_and_by_the_recurrence():
    """``chebyshev_rows`` against numpy's ``chebvander``: few points inside [-1, 1] (the cosine
    path), many points, and points outside (an interpolant evaluated beyond its span: the
    recurrence), to a few rounding units."""
    from numpy.polynomial.chebyshev import chebvander
    from freecad_cagd.core.curves.frame_interpolant import TRIG_ROWS, chebyshev_rows
    rng = np.random.default_rng(7)
    for x in (np.array([-1.0, 1.0, 0.0]), rng.uniform(-1, 1, TRIG_ROWS), rng.uniform(-1, 1, 5 * TRIG_ROWS),
              np.array([-1.0 - 1e-9, 0.3, 1.25])):
        assert np.abs(chebyshev_rows(x, 8) - chebvander(x, 8)).max() <= 1e-14


def test_measured_deviation_is_the_error_at_the_middle_gaps_of_the_nodes():
    """``deviation(d)`` is ``max |dP| + d max |dN|`` between the interpolated and the exact frames
    at the two middle gaps of every sub-span's nodes, ``x = cos(pi (j + 1/2) / n)``, ``j = n/2 - 1,
    n/2``, recomputed here from the public evaluation and the exact frames: for a curve of size
    1e6 carrying a wiggle of 1e-7 (below the accepted tail, 1e-12 of the size) it is about the
    wiggle, and no more than the largest error of 20,000 random points beside the check points."""
    def exact_at(span, w):
        x = span + w
        out = np.zeros((len(w), 3, 2))
        out[:, 0, 0], out[:, 0, 1] = 1e6 * x, 1e6 * x * x + 1e-7 * np.cos(40 * x)
        out[:, 1, 0], out[:, 1, 1] = 1e6, 2e6 * x  # (the wiggle in the points only: no halving)
        out[:, 2, 1] = 2e6
        return out
    fi = FrameInterpolant(exact_at, [0.0, 1.0, 2.0], n=10)
    fi(np.array([0.5]))  # built

    def normals(F):
        return np.column_stack([-F[:, 1, 1], F[:, 1, 0]]) / np.hypot(*F[:, 1].T)[:, None]
    x = np.cos(np.pi * (np.array([4, 5]) + 0.5) / 10)
    lo, hi = fi.breaks[:-1][~fi.exact], fi.breaks[1:][~fi.exact]
    u = (lo[:, None] + (hi - lo)[:, None] * (1 + x) / 2).reshape(-1)
    span = np.minimum(u.astype(int), 1)
    F, E = fi(u), exact_at(span, u - span)
    dP = np.hypot(*(F[:, 0] - E[:, 0]).T).max()
    dN = np.hypot(*(normals(F) - normals(E)).T).max()
    assert 1e-8 <= dP <= 1e-6 and fi.exact.sum() == 0 and len(fi.span) == 2
    for d in (0.0, 3.0):
        assert abs(fi.deviation(d) - (dP + d * dN)) <= 2e-9  # (a few rounding units of coordinates of 2e6)
    v = np.concatenate([u, np.random.default_rng(5).uniform(0.0, 2.0, 20000)])
    span = np.minimum(v.astype(int), 1)
    assert fi.deviation(0.0) <= np.hypot(*(fi(v)[:, 0] - exact_at(span, v - span)[:, 0]).T).max()
