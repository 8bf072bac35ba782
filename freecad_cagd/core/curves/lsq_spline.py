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

Basis values are the Cox-de Boor triangle (The NURBS Book, algorithm A2.2), run once per span
on polynomials in the span's local parameter (``Knots.span_forms``).
"""
import numpy as np
from scipy.linalg import solveh_banded

from freecad_cagd.core.poly.dense import power_rows

RIDGE = 1e-13  # relative diagonal shift that keeps the factorisation of a barely sampled span alive
RUN_LOOP = 512  # runs of rows on one span (or one first pole) up to which each run gets its own product
# (offsets: 18 to 340 runs, faster by run; 100 section sketches of the 13x13 face: 1235 to 2705, faster at
# once: ``values`` gathers, ``solve`` bins by column)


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
        """(N (R, p+1), first pole index (R,)) of the basis functions at ``u`` on ``curve``: each
        span's ``p + 1`` functions in power form (``span_forms``) at the local parameter
        ``x = (u - a) / h`` of its span ``[a, a + h]``, rows grouped by span (one matrix product
        per span)."""
        p = self.degree
        g = self.first_span[curve] + self.span_of(curve, u)
        forms, start, width = self.span_forms()
        order, cuts = _runs(g)
        if len(cuts) - 1 > RUN_LOOP:  # many spans: each row with its span's form, all at once
            X = power_rows((u - start[g]) / width[g], p + 1)
            return np.einsum("rk,rkj->rj", X, forms[g]), self.span_pole[g]
        gs = g[order]
        X = power_rows((u[order] - start[gs]) / width[gs], p + 1)
        N = np.empty((len(u), p + 1))
        for lo, hi in zip(cuts[:-1], cuts[1:]):
            X[lo:hi] = X[lo:hi] @ forms[gs[lo]]
        N[order] = X
        return N, self.span_pole[g]

    def span_forms(self):
        """``(forms, start, width)``: per span ``[a, a + h]`` (``start`` a, ``width`` h) the power
        coefficients ``forms[g][k, j]`` of ``x^k`` in its ``j``-th nonzero basis function, ``x =
        (u - a) / h``; made once. The Cox-de Boor triangle (A2.2) run on polynomials in ``x``:
        ``u - t = (a - t) + h x`` and ``t - u = (t - a) - h x`` are linear in ``x`` and its
        denominators ``right_(j+1) + left_(r-j)`` are knot differences, free of ``u``."""
        if getattr(self, "_forms", None) is None:
            p, T = self.degree, self.flat
            s = self.span_knot
            a, h = T[s], T[s + 1] - T[s]
            k = np.arange(1, p + 1)
            left0 = a[:, None] - T[s[:, None] + 1 - k]  # u - t_(s+1-k) = left0 + h x
            right0 = T[s[:, None] + k] - a[:, None]  # t_(s+k) - u = right0 - h x
            hh = h[:, None]
            N = np.zeros((len(s), 1, p + 1))
            N[:, 0, 0] = 1.0
            for r in range(1, p + 1):
                l0, r0 = left0[:, r - 1::-1], right0[:, :r]  # (G, r): left_(r-1-j) and right_j at j
                den = r0 + l0
                tmp = N / np.where(den > 0, den, 1.0)[:, :, None]  # 0 / 0 where a knot repeats: N is 0
                a_ = _times_linear(tmp, r0, -hh)  # right_j tmp_j
                b_ = _times_linear(tmp, l0, hh)  # left_(r-1-j) tmp_j
                new = np.empty((len(s), r + 1, p + 1))
                new[:, 0] = a_[:, 0]
                new[:, 1:r] = b_[:, :r - 1] + a_[:, 1:]
                new[:, r] = b_[:, r - 1]
                N = new
            self._forms = (N.transpose(0, 2, 1).copy(), a, h)
        return self._forms

    def as_dict(self, c, poles):
        """Curve ``c`` as {"degree", "knots", "mults", "poles", "weights"} (``poles``: all curves')."""
        f, n = self.first_pole[c], int(self.poles[c])
        return {"degree": self.degree, "knots": self.breaks[c].tolist(),
                "mults": [self.degree + 1] + self.mults[c].tolist() + [self.degree + 1],
                "poles": poles[f:f + n].tolist(), "weights": [1.0] * n}

def _times_linear(P, c0, c1):
    """Polynomials ``P`` (G, m, p+1: coefficients of ``x^0 .. x^p``) times ``c0 + c1 x`` (c0 (G, m),
    c1 (G, 1)), the degree staying within ``p``."""
    out = P * c0[:, :, None]
    out[:, :, 1:] += P[:, :, :-1] * c1[:, :, None]
    return out


def solve(knots, N, first, x, start, end):
    """Least-squares poles (all curves, flattened) for samples ``x`` (R, D) with basis rows
    ``N`` (R, p+1) on poles ``first .. first + p``, the end poles fixed at ``start``/``end``
    (C, D): the normal equations of the inner poles in band form (bandwidth ``p``, one
    matrix for every coordinate; summed per run of rows on the same poles, ``_runs``, or for
    ``RUN_LOOP`` runs and more by column over all rows at once), one Cholesky solve."""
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
    many = np.count_nonzero(first[1:] != first[:-1]) >= RUN_LOOP  # many runs (the rows come along each curve)
    if not many:
        order, cuts = _runs(first)
        N, x, first = N[order], x[order], first[order]
    pole = first[:, None] + np.arange(w)
    col = unknown[pole]  # (R, w): consecutive where not -1 (a curve's inner poles are numbered along it)
    val = np.where(col >= 0, N, 0.0)
    rhs = x.copy()
    ends = np.nonzero((col < 0).any(axis=1))[0]  # the rows on a fixed pole: near a curve's ends
    rhs[ends] -= _combine(N[ends], fixed[pole[ends]])
    p = knots.degree
    if many:
        band, b = _binned_normal_equations(val, rhs, col, p, m)
    else:
        band, b = _run_normal_equations(val, rhs, col, cuts, p, m)
    band[p] += RIDGE * max(float(band[p].max()), 1e-300)
    poles[inner] = solveh_banded(band, b, lower=False, check_finite=False)
    return poles


def _run_normal_equations(val, rhs, col, cuts, p, m):
    """The band (p + 1, m) of ``A^T A`` and ``A^T rhs`` (m, D) from rows ordered in runs on the same
    poles (``cuts``): one small product per run, its blocks added at the run's columns."""
    w = p + 1
    starts = cuts[:-1]
    G = np.empty((len(starts), w, w))
    B = np.empty((len(starts), w, rhs.shape[1]))
    for r, (lo, hi) in enumerate(zip(starts, cuts[1:])):
        G[r] = val[lo:hi].T @ val[lo:hi]
        B[r] = val[lo:hi].T @ rhs[lo:hi]
    run_col = col[starts]
    band = np.zeros((p + 1, m))
    for d in range(w):  # entries (col_i, col_i + d): band row p - d at the column col_i + d
        i = np.arange(w - d)
        ok = (run_col[:, :w - d] >= 0) & (run_col[:, d:] >= 0)
        band[p - d] += np.bincount(run_col[:, d:][ok], weights=G[:, i, i + d][ok], minlength=m)
    ok = run_col >= 0
    b = np.column_stack([np.bincount(run_col[ok], weights=Bk, minlength=m) for Bk in B[ok].T])
    return band, b


def _binned_normal_equations(val, rhs, col, p, m):
    """The same band and right side summed by column over all rows at once: entry ``(col_i, col_i
    + d)`` gathers ``val_i val_(i+d)`` of every row (``bincount`` at ``col_(i+d)``; a fixed pole's
    ``val`` is 0, so its column may stand at 0). No (rows, p + 1, p + 1) products: for many runs
    (sections of 100 planes: tens of thousands of rows) that copy cost most of the solve."""
    at = np.ascontiguousarray(np.maximum(col, 0).T)  # columns as rows: contiguous for bincount
    v, r = np.ascontiguousarray(val.T), np.ascontiguousarray(rhs.T)
    band = np.zeros((p + 1, m))
    for d in range(p + 1):
        for i in range(p + 1 - d):
            band[p - d] += np.bincount(at[i + d], weights=v[i] * v[i + d], minlength=m)
    b = np.column_stack([sum(np.bincount(at[i], weights=v[i] * rk, minlength=m) for i in range(p + 1)) for rk in r])
    return band, b


def values(poles, N, first):
    """``sum_k N[:, k] poles[first + k]``: points (R, D), one product per run of rows on the
    same poles."""
    order, cuts = _runs(first)
    w = N.shape[1]
    if len(cuts) - 1 > RUN_LOOP:
        return _combine(N, poles[first[:, None] + np.arange(w)])
    Ns, fs = N[order], first[order]
    out = np.empty((len(N), poles.shape[1]))
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        out[lo:hi] = Ns[lo:hi] @ poles[fs[lo]:fs[lo] + w]
    result = np.empty_like(out)
    result[order] = out
    return result


def _runs(key):
    """``(order, cuts)``: the rows ordered by ``key`` (a span or a first pole; stable: rows of a
    curve at increasing parameters are in order already) and the bounds of each run of one
    key. Up to ``RUN_LOOP`` runs, a small product per run beats one gathered product of all
    rows (which copies a (rows, p + 1, p + 1) array); beyond it, the rows go all at once."""
    order = np.argsort(key, kind="stable")
    f = key[order]
    if not len(f):
        return order, np.zeros(1, int)
    return order, np.concatenate([[0], np.flatnonzero(f[1:] != f[:-1]) + 1, [len(f)]])


def _combine(N, P):
    """``sum_k N[:, k] P[:, k]`` (rows (R, D)), one coordinate at a time (twice as fast as
    ``einsum`` for these shapes, the same sums)."""
    return np.stack([(N * P[:, :, d]).sum(axis=1) for d in range(P.shape[2])], axis=1)
