"""Least-squares B-splines with simple inner knots, many curves in one banded solve.

Curve ``c`` is the clamped B-spline of degree ``p`` over its breaks ``b_0 < ... < b_K``
(knot vector ``b_0^(p+1), b_1, ..., b_{K-1}, b_K^(p+1)``: C^(p-1) at every inner break,
``K + p`` poles ``d_0 .. d_{K+p-1}``). Given samples ``x_j`` at parameters ``u_j`` it
minimises ``sum_j |S(u_j) - x_j|^2`` with its end poles fixed, ``d_0 = x_start`` and
``d_last = x_end`` (the curve's end points). The inner poles of all
curves are numbered along them, so the normal matrix ``A^T A`` (the same for every
coordinate) is banded (a sample touches ``p + 1`` consecutive poles) and block diagonal
over the curves: one Cholesky factorisation of a band matrix solves all curves and
coordinates together (``scipy.linalg.solveh_banded``).

Basis values are the Cox-de Boor triangle (The NURBS Book, algorithm A2.2).
"""
import numpy as np
from scipy.linalg import solveh_banded

RIDGE = 1e-13  # relative diagonal shift that keeps the factorisation of a barely sampled span alive


class Knots:
    """Breaks ``breaks[c]`` (K_c + 1,) of many curves of one ``degree``, flattened; inner
    break ``i`` of curve ``c`` has multiplicity ``mults[c][i]`` (1 by default: C^(p-1);
    ``m``: C^(p-m) there)."""

    def __init__(self, breaks, degree, mults=None):
        self.degree = p = int(degree)
        self.breaks = [np.asarray(b, float) for b in breaks]
        self.mults = [np.ones(len(b) - 2, int) if mults is None else np.asarray(mults[c], int)
                      for c, b in enumerate(self.breaks)]
        self.spans = np.array([len(b) - 1 for b in self.breaks], int)
        vectors = [np.concatenate([[b[0]] * (p + 1), np.repeat(b[1:-1], m), [b[-1]] * (p + 1)])
                   for b, m in zip(self.breaks, self.mults)]
        self.flat = np.concatenate(vectors)
        self.first_knot = np.concatenate([[0], np.cumsum([len(v) for v in vectors])[:-1]])
        self.poles = np.array([len(v) - p - 1 for v in vectors], int)
        self.first_pole = np.concatenate([[0], np.cumsum(self.poles)[:-1]])
        self.first_span = np.concatenate([[0], np.cumsum(self.spans)[:-1]])
        # per span: its first pole (the last knot at its start is that pole's index + p)
        self.span_pole = np.concatenate([f + np.concatenate([[0], np.cumsum(m)]) for f, m in
                                         zip(self.first_pole, self.mults)])
        self.span_knot = self.span_pole + np.repeat(self.first_knot - self.first_pole + p, self.spans)
        # locating: curve c's breaks shifted past every earlier curve's
        width = np.array([b[-1] - b[0] for b in self.breaks])
        self._shift = np.concatenate([[0.0], np.cumsum(2.0 * width + 1.0)[:-1]])
        self._origin = np.array([b[0] for b in self.breaks])
        self._located = np.concatenate([b - b[0] + s for b, s in zip(self.breaks, self._shift)])

    def span_of(self, curve, u):
        """Local span index (clamped to the curve's spans) of parameters ``u`` on ``curve``."""
        key = u - self._origin[curve] + self._shift[curve]
        g = np.searchsorted(self._located, key, side="right") - 1 - (self.first_span + np.arange(len(self.spans)))[curve]
        return np.clip(g, 0, self.spans[curve] - 1)

    def basis(self, curve, u):
        """(N (R, p+1), first pole index (R,)) of the basis functions at ``u`` on ``curve``."""
        p, T = self.degree, self.flat
        g = self.first_span[curve] + self.span_of(curve, u)
        s = self.span_knot[g]
        N = np.ones((len(u), 1))
        k = np.arange(1, p + 1)
        left_all, right_all = u[:, None] - T[s[:, None] + 1 - k], T[s[:, None] + k] - u[:, None]
        for r in range(1, p + 1):  # A2.2's inner loop over j at once: N_j / (right_j + left_(r-1-j))
            left, right = left_all[:, r - 1::-1], right_all[:, :r]  # left reversed: left_(r-1-j) at j
            den = right + left
            tmp = N / np.where(den > 0, den, 1.0)
            a, b = right * tmp, left * tmp  # new_j = b_(j-1) + a_j (b_-1 = a_r = 0)
            new = np.empty((len(u), r + 1))
            new[:, 0] = a[:, 0]
            new[:, 1:r] = b[:, :r - 1] + a[:, 1:]
            new[:, r] = b[:, r - 1]
            N = new
        return N, self.span_pole[g]

    def as_dict(self, c, poles):
        """Curve ``c`` as {"degree", "knots", "mults", "poles", "weights"} (``poles``: all curves')."""
        f, n = self.first_pole[c], int(self.poles[c])
        return {"degree": self.degree, "knots": self.breaks[c].tolist(),
                "mults": [self.degree + 1] + self.mults[c].tolist() + [self.degree + 1],
                "poles": poles[f:f + n].tolist(), "weights": [1.0] * n}

def solve(knots, N, first, x, start, end):
    """Least-squares poles (all curves, flattened) for samples ``x`` (R, D) with basis rows
    ``N`` (R, p+1) on poles ``first .. first + p``, the end poles fixed at ``start``/``end``
    (C, D): the normal equations of the inner poles in band form (bandwidth ``p``, one
    matrix for every coordinate), one Cholesky solve."""
    C = len(knots.spans)
    n = knots.poles
    NP = int(n.sum())
    curve = np.repeat(np.arange(C), n)
    local = np.arange(NP) - knots.first_pole[curve]
    inner = (local > 0) & (local < n[curve] - 1)
    unknown = np.where(inner, np.arange(NP) - 1 - 2 * curve, -1)
    fixed = np.zeros((NP, x.shape[1]))
    fixed[knots.first_pole] = start
    fixed[knots.first_pole + n - 1] = end
    poles = fixed.copy()
    m = int(inner.sum())
    if m == 0:
        return poles
    w = N.shape[1]
    pole = first[:, None] + np.arange(w)
    col = unknown[pole]  # (R, w): consecutive where not -1 (a curve's inner poles are numbered along it)
    val = np.where(col >= 0, N, 0.0)
    rhs = x - _combine(N, fixed[pole])
    p = knots.degree
    band = np.zeros((p + 1, m))
    # a fixed pole's terms are 0 (``val``): they go to a spare bin ``m`` or add 0 where they fall
    col = np.where(col >= 0, col, m)
    for d in range(w):  # entries (col_i, col_i + d): band row p - d at the column col_i + d
        band[p - d] = np.bincount(col[:, d:].ravel(), weights=(val[:, :w - d] * val[:, d:]).ravel(),
                                  minlength=m + 1)[:m]
    b = np.stack([np.bincount(col.ravel(), weights=(val * rhs[:, d:d + 1]).ravel(), minlength=m + 1)[:m]
                  for d in range(x.shape[1])], axis=1)
    band[p] += RIDGE * max(float(band[p].max()), 1e-300)
    poles[inner] = solveh_banded(band, b, lower=False, check_finite=False)
    return poles


def values(poles, N, first):
    """``sum_k N[:, k] poles[first + k]``: points (R, D)."""
    return _combine(N, poles[first[:, None] + np.arange(N.shape[1])])


def _combine(N, P):
    """``sum_k N[:, k] P[:, k]`` (rows (R, D)), one coordinate at a time (twice as fast as
    ``einsum`` for these shapes, the same sums)."""
    return np.stack([(N * P[:, :, d]).sum(axis=1) for d in range(P.shape[2])], axis=1)
