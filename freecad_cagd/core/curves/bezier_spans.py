"""Vectorised Bezier spans: many polynomial spans of one degree evaluated at once.

A chain stores its spans as control points ``cp`` of shape (m, n+1, dim): span i is
``B_i(w) = sum_k C(n,k) w^k (1-w)^(n-k) cp[i, k]`` for ``w`` in [0, 1]. Derivatives
are Bezier spans of degree ``n - 1`` with control points ``n (cp[k+1] - cp[k])``.

Hermite data fixes a cubic span: with end points ``p0, p1`` and first derivatives
``d0, d1`` (with respect to ``w``) the control points are ``p0, p0 + d0/3, p1 - d1/3, p1``
(The NURBS Book, eq. 1.8 read backwards: ``B'(0) = n (b1 - b0)``).
"""
import functools
from math import comb

import numpy as np


def bernstein_rows(n, w):
    """Bernstein basis values (…, n+1) of degree ``n`` at parameters ``w`` (any shape): the
    powers ``w^k`` and ``(1 - w)^(n - k)`` as running products."""
    w = np.asarray(w, float)
    up = np.empty(w.shape + (n + 1,))
    down = np.empty_like(up)
    up[..., 0] = down[..., n] = 1.0
    v = 1.0 - w
    for k in range(1, n + 1):
        np.multiply(up[..., k - 1], w, out=up[..., k])
        np.multiply(down[..., n - k + 1], v, out=down[..., n - k])
    up *= down
    up *= _binomials(n)
    return up


@functools.lru_cache(maxsize=None)
def _binomials(n):
    out = np.array([comb(n, i) for i in range(n + 1)], float)
    out.setflags(write=False)
    return out


def evaluate(cp, w):
    """Points of spans ``cp`` (m, n+1, dim) at parameters ``w`` (m, k): (m, k, dim)."""
    basis = bernstein_rows(cp.shape[1] - 1, w)
    return np.einsum("mkj,mjd->mkd", basis, cp)


def derivative(cp):
    """Control points (m, n, dim) of the derivative spans."""
    n = cp.shape[1] - 1
    return n * np.diff(cp, axis=1)


def split(cp, w):
    """De Casteljau: control points (left, right) of spans ``cp`` (m, n+1, dim) cut at ``w`` (m,)."""
    w = np.asarray(w, float)[:, None, None]
    pts, left, right = cp, [cp[:, 0]], [cp[:, -1]]
    for _ in range(cp.shape[1] - 1):
        pts = (1.0 - w) * pts[:, :-1] + w * pts[:, 1:]
        left.append(pts[:, 0])
        right.append(pts[:, -1])
    return np.stack(left, axis=1), np.stack(right[::-1], axis=1)


def segments(cp, wa, wb):
    """Control points of spans ``cp`` restricted to local ``[wa, wb]`` (rows; ``wa < wb``)."""
    wa, wb = np.asarray(wa, float), np.asarray(wb, float)
    left, _ = split(cp, wb)
    return split(left, wa / np.maximum(wb, 1e-300))[1]


def hermite_cubic(p0, d0, p1, d1):
    """Cubic spans (m, 4, dim) from end points and end derivatives (rows)."""
    return np.stack([p0, p0 + d0 / 3.0, p1 - d1 / 3.0, p1], axis=1)


def power_coefficients(cp):
    """Power-basis coefficients (m, n+1, dim) of spans ``cp``: ``B(w) = sum_j a_j w^j``,
    ``a_j = C(n, j) sum_i (-1)^(j-i) C(j, i) cp_i``."""
    return np.einsum("ji,mid->mjd", _power_matrix(cp.shape[1] - 1), cp)


@functools.lru_cache(maxsize=None)
def _power_matrix(n):
    """``M[j, i] = C(n, j) C(j, i) (-1)^(j - i)`` (``i <= j``): Bernstein to power basis (read-only)."""
    M = np.array([[comb(n, j) * comb(j, i) * (-1) ** (j - i) if i <= j else 0 for i in range(n + 1)]
                  for j in range(n + 1)], float)
    M.setflags(write=False)
    return M


def _horner(a, w):
    """B, B', B'' of power coefficients ``a`` (m, n+1, dim) at ``w`` (m, k): (m, k, dim) each."""
    n = a.shape[1] - 1
    w = w[..., None]
    b = np.broadcast_to(a[:, None, n], w.shape[:2] + a.shape[2:]).copy()
    d1 = np.zeros_like(b)
    d2 = np.zeros_like(b)
    for j in range(n - 1, -1, -1):
        d2 = d2 * w + 2 * d1
        d1 = d1 * w + b
        b = b * w + a[:, None, j]
    return b, d1, d2


def foot_points(cp, c, w0, iterations=4):
    """Nearest points of span ``i`` to the targets ``c[i]`` (m, k, dim), Newton on
    ``g(w) = B'(w) . (B(w) - c)`` from ``w0`` (m, k), clamped to [0, 1].

    Returns (w (m, k), distance (m, k)); the span ends are candidates too, so a target
    beyond an end gets its distance to that end."""
    a = power_coefficients(cp)
    w = np.minimum(np.maximum(np.asarray(w0, float), 0.0), 1.0)
    for _ in range(iterations):
        b, t, acc = _horner(a, w)
        r = b - c
        g = np.einsum("mkd,mkd->mk", t, r)
        dg = np.einsum("mkd,mkd->mk", t, t) + np.einsum("mkd,mkd->mk", acc, r)
        step = np.where(dg > 0, g / np.where(dg > 0, dg, 1.0), 0.0)
        w = np.minimum(np.maximum(w - step, 0.0), 1.0)
    dist = np.linalg.norm(_horner(a, w)[0] - c, axis=-1)
    ends = np.minimum(np.linalg.norm(cp[:, None, 0] - c, axis=-1), np.linalg.norm(cp[:, None, -1] - c, axis=-1))
    return w, np.minimum(dist, ends)


def chord_foot_distances(cp, c, iterations=4):
    """Distances (m, k) of the targets ``c`` (m, k, dim) to their spans ``cp`` (m, n+1, dim):
    :func:`foot_points` from each target's position along its span's chord,
    ``w0 = (c - cp_0) . chord / |chord|^2``."""
    chord = cp[:, -1] - cp[:, 0]
    w0 = np.einsum("mkd,md->mk", c - cp[:, None, 0], chord) / np.maximum(np.einsum("md,md->m", chord, chord),
                                                                         1e-300)[:, None]
    return foot_points(cp, c, w0, iterations)[1]


def chord_counts(cp, chord_tol):
    """Per span, the number of equal parameter steps whose chords stay within ``chord_tol``
    of the span: the chord of a step ``h`` deviates at most ``max|B''| h^2 / 8`` and
    ``|B''| <= n (n-1) max_k |cp[k+2] - 2 cp[k+1] + cp[k]|`` (convex hull of B'')."""
    n = cp.shape[1] - 1
    if n < 2:
        return np.ones(cp.shape[0], int)
    second = np.linalg.norm(np.diff(cp, n=2, axis=1), axis=-1).max(axis=1) * n * (n - 1)
    return np.maximum(1, np.ceil(np.sqrt(second / (8.0 * chord_tol)))).astype(int)
