"""Bernstein bounds of polynomials: composition with cubics, conversion, boxes (``certify``).

Polynomials are power coefficients along the last axis (univariate) or the last two
(bivariate, ``C[..., p, q]`` of ``s^p t^q``), many rows at once. :func:`compose` substitutes
polynomial curves ``(s(w), t(w))`` into bivariate forms; :func:`bernstein` converts to Bernstein
coefficients on ``[0, 1]`` (weights ``C(k, j) / C(n, j)``, all in ``[0, 1]``), whose extremes bound
the polynomial there; :func:`on_box` gives the tensor Bernstein coefficients on a box (shift
and scale each variable, then convert). Rounding margins: ``ROUNDING`` times the same
computation on absolute values, which bounds every term.
"""
import functools
from math import comb

import numpy as np

ROUNDING = 1e-13  # share of the absolute-value computation counted as rounding (dozens of eps)


@functools.lru_cache(maxsize=None)
def to_bernstein(n):
    """``M`` (n+1, n+1) with ``b = M a``: power coefficients on ``[0, 1]`` to Bernstein ones,
    ``b_k = sum_{j <= k} C(k, j) / C(n, j) a_j`` (read-only, one per degree)."""
    M = np.array([[comb(k, j) / comb(n, j) if j <= k else 0.0 for j in range(n + 1)] for k in range(n + 1)])
    M.setflags(write=False)
    return M


def mul(a, b):
    """Row-wise products of polynomials (power coefficients along the last axis; leading axes
    broadcast)."""
    na, nb = a.shape[-1], b.shape[-1]
    out = np.zeros(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]) + (na + nb - 1,))
    for i in range(na):
        out[..., i:i + nb] += a[..., i:i + 1] * b
    return out


def powers(a, n):
    """``a(w)^0 .. a(w)^(n-1)`` (m, n, (deg a)(n-1) + 1) of polynomials ``a`` (m, deg a + 1)."""
    size = (a.shape[1] - 1) * (n - 1) + 1
    out = np.zeros((a.shape[0], n, size))
    out[:, 0, 0] = 1.0
    for p in range(1, n):
        prod = mul(out[:, p - 1, :size - a.shape[1] + 1], a)
        out[:, p, :prod.shape[1]] = prod
    return out


def compose(C, s, t):
    """``sum_pq C[m, k, p, q] s_m(w)^p t_m(w)^q``: (m, k, D + 1) power coefficients in ``w``."""
    S = powers(s, C.shape[2])
    T = powers(t, C.shape[3])
    Z = np.swapaxes(S, 1, 2)[:, None] @ (C @ T[:, None])  # (m, k, i, j): the terms of w^(i + j)
    out = np.zeros(C.shape[:2] + (S.shape[2] + T.shape[2] - 1,))
    for i in range(S.shape[2]):
        out[..., i:i + T.shape[2]] += Z[:, :, i]
    return out


def bernstein(power, absolute):
    """Bernstein coefficients on ``[0, 1]`` of ``power`` (..., n+1) and their rounding margin
    (...,): ``ROUNDING`` times the largest coefficient of ``absolute`` (the same polynomial
    computed from absolute values: a bound of every term)."""
    M = to_bernstein(power.shape[-1] - 1)
    return power @ M.T, ROUNDING * np.abs(absolute).max(axis=-1) * power.shape[-1]


def shift_matrix(lo, h, n):
    """(m, n, n) ``R`` with ``x^p = sum_p' R[p, p'] sigma^p'`` for ``x = lo + h sigma``:
    ``R[p, p'] = C(p, p') lo^(p - p') h^p'``."""
    p = np.arange(n)
    binom = binomials(n)
    expo = np.clip(p[:, None] - p[None, :], 0, None)
    return binom[None] * lo[:, None, None] ** expo[None] * h[:, None, None] ** p[None, None, :] * \
        (p[:, None] >= p[None, :])[None]


@functools.lru_cache(maxsize=None)
def binomials(n):
    """``C(i, j)`` for ``i, j < n`` (read-only)."""
    B = np.array([[comb(i, j) for j in range(n)] for i in range(n)], float)
    B.setflags(write=False)
    return B


def on_box(C, lo, hi):
    """Tensor Bernstein coefficients on the boxes ``[lo, hi]`` (m, 2) of the power forms ``C``
    (m, k, P, Q), and their rounding margins (m, k)."""
    P, Q = C.shape[2:]
    Rs, Rt = shift_matrix(lo[:, 0], hi[:, 0] - lo[:, 0], P), shift_matrix(lo[:, 1], hi[:, 1] - lo[:, 1], Q)
    def both_axes(A, B, X):  # sum_pq A[m, p, a] B[m, q, b] X[m, k, p, q], as two matrix products
        return np.swapaxes(A, 1, 2)[:, None] @ X @ B[:, None]
    shifted = both_axes(Rs, Rt, C)
    absolute = both_axes(np.abs(Rs), np.abs(Rt), np.abs(C))
    coeffs = to_bernstein(P - 1) @ shifted @ to_bernstein(Q - 1).T
    return coeffs, ROUNDING * P * Q * absolute.reshape(absolute.shape[:2] + (-1,)).max(axis=-1)


def derivatives(C):
    """Power forms of ``d/ds`` and ``d/dt`` of ``C`` (..., P, Q), same shape (zero-padded)."""
    P, Q = C.shape[-2:]
    Cs = np.zeros_like(C)
    Cs[..., :-1, :] = C[..., 1:, :] * np.arange(1, P)[:, None]
    Ct = np.zeros_like(C)
    Ct[..., :, :-1] = C[..., :, 1:] * np.arange(1, Q)[None, :]
    return Cs, Ct


def mul2(a, b):
    """Row-wise products of bivariate power forms (m, p, q) x (m, r, s) -> (m, p + r - 1, q + s - 1)."""
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1, a.shape[2] + b.shape[2] - 1))
    for i in range(a.shape[1]):
        for j in range(a.shape[2]):
            out[:, i:i + b.shape[1], j:j + b.shape[2]] += a[:, i, j, None, None] * b
    return out
