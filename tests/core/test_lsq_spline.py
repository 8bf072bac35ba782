"""Banded least-squares B-splines (core.curves.lsq_spline) against scipy's B-spline basis and a
dense least-squares solve of the same problem."""
import numpy as np
import pytest
from scipy.interpolate import BSpline

from freecad_cagd.core.curves import lsq_spline

BREAKS = [np.array([0.0, 0.3, 0.5, 1.2, 2.0]), np.array([0.0, 1.0]), np.array([0.0, 0.2, 0.9, 1.0])]


def _mults(degree):
    return [np.array([1, 3, 2]), np.array([], int), np.array([degree - 2, 1])]


def _full(knots, c):
    return knots.flat[knots.first_knot[c]:knots.first_knot[c] + knots.poles[c] + knots.degree + 1]


@pytest.mark.parametrize("degree", [3, 5])
def test_basis_is_scipys_with_multiple_knots(degree):
    rng = np.random.default_rng(3)
    knots = lsq_spline.Knots(BREAKS, degree, _mults(degree))
    poles = rng.normal(size=(int(knots.poles.sum()), 2))
    for c, b in enumerate(BREAKS):
        u = np.linspace(b[0], b[-1], 97)
        N, first = knots.basis(np.full(len(u), c), u)
        assert np.abs(N.sum(axis=1) - 1.0).max() <= 1e-14
        mine = lsq_spline.values(poles, N, first)
        ref = BSpline(_full(knots, c), poles[knots.first_pole[c]:knots.first_pole[c] + knots.poles[c]], degree)(u)
        assert np.abs(mine - ref).max() <= 1e-13


@pytest.mark.parametrize("degree", [3, 5])
def test_fit_of_a_spline_in_the_space_gives_its_poles(degree):
    rng = np.random.default_rng(4)
    knots = lsq_spline.Knots(BREAKS, degree, _mults(degree))
    poles = rng.normal(size=(int(knots.poles.sum()), 2))
    curve = np.repeat(np.arange(len(BREAKS)), 200)
    u = np.concatenate([np.linspace(b[0], b[-1], 200) for b in BREAKS])
    N, first = knots.basis(curve, u)
    x = lsq_spline.values(poles, N, first)
    last = knots.first_pole + knots.poles - 1
    fitted = lsq_spline.solve(knots, N, first, x, poles[knots.first_pole], poles[last])
    assert np.abs(fitted - poles).max() <= 1e-9


def _many_breaks(rng):
    """Three curves of 300 uneven spans each (past ``RUN_LOOP`` runs together), some knots triple."""
    breaks = [np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, 300))]) for _ in range(3)]
    mults = [np.where(rng.random(299) < 0.1, 3, 1) for _ in range(3)]
    return breaks, mults


@pytest.mark.parametrize("many", [False, True])
def test_fit_of_noisy_data_is_the_dense_least_squares_solution(many):
    """The same constrained problem solved with scipy's design matrix and numpy's lstsq: a few
    runs of rows on the same poles (summed run by run) and thousands (binned by column)."""
    rng = np.random.default_rng(5)
    degree = 5
    breaks, mults = _many_breaks(rng) if many else (BREAKS, _mults(degree))
    knots = lsq_spline.Knots(breaks, degree, mults)
    per_curve = 3000 if many else 150
    curve = np.repeat(np.arange(len(breaks)), per_curve)
    u = np.concatenate([np.sort(rng.uniform(b[0], b[-1], per_curve)) for b in breaks])
    x = rng.normal(size=(len(u), 2))
    start, end = rng.normal(size=(3, 2)), rng.normal(size=(3, 2))
    N, first = knots.basis(curve, u)
    assert (np.count_nonzero(np.diff(first)) >= lsq_spline.RUN_LOOP) == many
    fitted = lsq_spline.solve(knots, N, first, x, start, end)
    for c in range(len(breaks)):
        rows = curve == c
        A = BSpline.design_matrix(u[rows], _full(knots, c), degree).toarray()
        rhs = x[rows] - np.outer(A[:, 0], start[c]) - np.outer(A[:, -1], end[c])
        inner, *_ = np.linalg.lstsq(A[:, 1:-1], rhs, rcond=None)
        mine = fitted[knots.first_pole[c]:knots.first_pole[c] + knots.poles[c]]
        assert np.abs(mine[1:-1] - inner).max() <= 1e-8
        assert np.array_equal(mine[0], start[c]) and np.array_equal(mine[-1], end[c])


def test_many_spans_go_all_at_once_with_the_same_values_as_scipy():
    """Past ``RUN_LOOP`` spans the basis, the solve and the values take all rows at once: a
    quintic of 2 RUN_LOOP uneven spans (seed 6), fitted to points of itself, gives back its
    poles and scipy's values."""
    rng = np.random.default_rng(6)
    breaks = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, 2 * lsq_spline.RUN_LOOP))])
    knots = lsq_spline.Knots([breaks], 5)
    assert knots.spans[0] > lsq_spline.RUN_LOOP
    poles = rng.normal(size=(int(knots.poles[0]), 2))
    u = np.sort(rng.uniform(breaks[0], breaks[-1], 20 * len(breaks)))
    u[[0, -1]] = breaks[0], breaks[-1]
    N, first = knots.basis(np.zeros(len(u), int), u)
    ref = BSpline(_full(knots, 0), poles, 5)(u)
    assert np.abs(lsq_spline.values(poles, N, first) - ref).max() <= 1e-12
    fitted = lsq_spline.solve(knots, N, first, ref, ref[:1], ref[-1:])
    assert np.abs(fitted - poles).max() <= 1e-7
