"""The Chebyshev interpolant of a chain's exact frames (``core.curves.frame_interpolant``),
against closed forms.

* The section ``z = 0.64`` of the paraboloid ``z = x^2 + y^2`` is the circle of radius 0.8:
  the interpolated frames of its chain's exact piece have their points on that circle, their
  normals radial and their curvature ``1 / 0.8``, to rounding, at 5000 random parameters;
  ``exact=True`` evaluates the carrier itself, to the same truth.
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


def circle_piece(radius=0.8):
    """The exact piece of the section of z = x^2 + y^2 (x = s, y = t) at z = radius^2."""
    stack = np.zeros((5, 3, 3))
    stack[0, 1, 0] = stack[1, 0, 1] = 1.0
    stack[2, 2, 0] = stack[2, 0, 2] = 1.0
    stack[3, 0, 0] = 1.0
    stack[4] = stack[2]  # n = (0, 0, 1)
    carrier = SectionCarrier(stack[None], [0], [radius ** 2], (0, 0, 1))
    a = np.linspace(0.05, 2.5, 9)
    chain = build_chains(carrier, [radius * np.column_stack([np.cos(a), np.sin(a)])], 1e-7)[0]
    return piece_from_chain(chain)


def test_interpolated_frames_of_a_section_circle_are_its_closed_form():
    r = 0.8
    piece = circle_piece(r)
    u = np.random.default_rng(7).uniform(*piece.domain, 5000)
    for exact in (False, True):
        P, D1, D2 = piece.frames(u, exact)
        speed = np.hypot(*D1.T)
        normal = np.column_stack([-D1[:, 1], D1[:, 0]]) / speed[:, None]
        kappa = (D1[:, 0] * D2[:, 1] - D1[:, 1] * D2[:, 0]) / speed ** 3
        assert np.abs(np.hypot(*P.T) - r).max() <= 1e-13
        assert np.abs(normal + P / r).max() <= 1e-11  # counter-clockwise: the left normal points in
        assert np.abs(kappa - 1 / r).max() <= 1e-10
    assert piece.batch.exact.sum() == 0  # every span interpolated (none evaluated point by point)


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
