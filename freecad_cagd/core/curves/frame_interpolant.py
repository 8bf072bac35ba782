"""Chebyshev interpolants of a chain's exact frames, span by span.

The exact frames of a section chain (``exact_pieces``: a patch jet and two Newton steps per
point) cost about 2 us a point and 0.3 ms a call, and the offset sampler asks for thousands
of points in dozens of calls. On one span ``[b_i, b_i+1]`` of the chain the map ``u -> (P,
P', P'')`` of the exact piece is analytic (one patch; the span's parameter image is a cubic;
the projection is a rational function of it), so its interpolant at the ``n + 1``
Chebyshev-Lobatto points ``x_j = cos(pi j / n)`` of the span converges geometrically in
``n``; it is the same function of ``u`` (the same parametrisation), so parameters found on it
(cuts, feet, maxima) are parameters of the exact piece.

* **Coefficients.** ``f(x) = sum_k c_k T_k(x)`` from the values by the discrete cosine
  transform ``c_k = (2 / n) sum_j'' f_j cos(pi j k / n)`` (the end terms of the sum and the
  coefficients ``c_0``, ``c_n`` halved).
* **Acceptance.** A span is kept when the last two coefficients of every component are
  within ``REL`` of its scale on the chain (``P``: the chain's size, or ``ROUNDING`` of its
  largest coordinate if more: the exact points' own rounding; ``P'``: the largest speed;
  ``P''``: the largest ``|P''|`` plus the largest speed squared over the size, so that a
  straight span's near-zero ``P''`` counts against the curvatures that matter). For geometric decay that tail is the size of the interpolation
  error: an estimate from the coefficients, not a bound. A span that fails is halved, at
  most ``MAX_HALVINGS`` times; what still fails is evaluated exactly, point by point.
* **Measured error.** With the nodes of every sub-span its exact frames are evaluated at
  ``CHECKS`` more points, in the middle gaps of the nodes (``x = cos(pi (j + 1/2) / n)``,
  ``j = n/2 - 1, n/2``: the node polynomial ``(1 - x^2) U_(n-1)(x) = sin(theta) sin(n theta)``,
  which scales the interpolation error, peaks there); the largest distances there between the
  interpolated and the exact points ``P`` and unit normals ``N`` of the accepted sub-spans are
  kept (``deviation(d)``: ``max |dP| + d max |dN|``, what an offset point ``P + s d N`` may move
  by at those points). Measured at ``CHECKS`` points per sub-span: sampled, not a bound.
* **Evaluation.** ``T_k(x)`` by the recurrence ``T_k+1 = 2 x T_k - T_k-1`` (for a few points
  as ``cos(k acos x)``), ``x`` from ``u`` by each sub-span's affine map, then one contraction
  with each row's span coefficients (for more than ``GATHER_ROWS`` rows, one product per sub-span).

``FrameInterpolant(exact_at, breaks)`` is built on first use (``exact_at(spans, w)`` gives the
exact ``(k, 3, 2)`` frames at local parameters ``w`` of spans, each span's own, ends
included); calling it with parameters ``u`` gives the same array as the exact piece.
"""
import functools

import numpy as np

NODES = 10  # polynomial degree per span: the section chains tried converge by 8; at 10 most spans of
# a real face (hammer.brep face 18) pass at once, where at 8 a fifth of them were halved: one
# evaluation of the exact frames instead of two
REL = 1e-12  # accepted tail, as a share of each component's scale
ROUNDING = 1e-13  # ... or of the largest coordinate for points (their own rounding, dozens of eps)
MAX_HALVINGS = 4  # a span is halved at most this often before its points are evaluated exactly
CHECKS = 2  # exact points per sub-span beside its nodes, where its error is measured (``deviation``)
TRIG_ROWS = 64  # points up to which the Chebyshev rows come from cosines (fewer calls than the recurrence)
GATHER_ROWS = 256  # points up to which each row's span coefficients are gathered into one contraction (hammer
# face: 100 points in 90 us against 190 us by sub-span, 25 of them; a copy of 66 floats a row)


@functools.lru_cache(maxsize=None)
def _transform(n):
    """``(x_j, M)``: the Chebyshev-Lobatto points and the matrix of ``c = M f`` (read-only)."""
    j = np.arange(n + 1)
    M = np.cos(np.pi * np.outer(j, j) / n) * (2.0 / n)
    M[:, [0, n]] *= 0.5
    M[[0, n], :] *= 0.5
    x = np.cos(np.pi * j / n)
    for a in (x, M):
        a.setflags(write=False)
    return x, M


@functools.lru_cache(maxsize=None)
def _orders(n):
    """``0, 1, .., n`` as floats (read-only)."""
    k = np.arange(n + 1.0)
    k.setflags(write=False)
    return k


def chebyshev_rows(x, n):
    """``T_0(x) .. T_n(x)`` at the points ``x``: (k, n + 1). Up to ``TRIG_ROWS`` points within
    ``[-1, 1]`` as ``cos(k acos x)`` (three operations: rounding of a few ``k eps``), others by
    the recurrence, built in contiguous rows of the transpose (which it returns a view of)."""
    if 0 < len(x) <= TRIG_ROWS and np.abs(x).max() <= 1.0:
        return np.cos(np.arccos(x)[:, None] * _orders(n))
    T = np.empty((n + 1, len(x)))
    T[0] = 1.0
    if n:
        T[1] = x
    x2 = 2.0 * x
    for k in range(2, n + 1):
        np.multiply(x2, T[k - 1], out=T[k])
        T[k] -= T[k - 2]
    return T.T


class FrameInterpolant:
    """Interpolated exact frames of a chain (see the module docstring)."""

    def __init__(self, exact_at, breaks, n=NODES, source=None):
        self.exact_at, self.n = exact_at, n
        self.source = source  # what ``exact_at`` evaluates, for callers that evaluate several together
        self.chain_breaks = np.asarray(breaks, float)
        self.breaks = None  # the accepted sub-spans' ends, built on first use

    def _build(self):
        build_together([self], lambda requests: [self.exact_at(spans, w) for _, spans, w in requests])

    def deviation(self, distance):
        """``max |dP| + distance max |dN|`` over the check points of the accepted sub-spans (the
        module docstring): how far an offset point at ``distance`` may lie from its exact place
        there; ``inf`` where an exact check point failed."""
        if self.breaks is None:
            self._build()
        return self.measured[0] + distance * self.measured[1]

    def _finish(self, kept, exact):
        """Keep the accepted sub-spans ``kept`` ((span, lo, hi), coefficients, (max |dP|, max |dN|)
        at the check points) and the ``exact`` ones (span, lo, hi), in order along the chain."""
        cb = self.chain_breaks
        measured = np.array([m for _r, _C, m in kept]).reshape(-1, 2)
        self.measured = tuple(float(v) for v in measured.max(axis=0, initial=0.0))
        rows = sorted([(s, a, b, C) for (s, a, b), C, _m in kept] + [(s, a, b, None) for s, a, b in exact],
                      key=lambda r: (r[0], r[1]))
        h = np.diff(cb)
        self.span = np.array([r[0] for r in rows])
        self.lo = np.array([r[1] for r in rows])
        self.hi = np.array([r[2] for r in rows])
        self.breaks = np.append(cb[self.span] + h[self.span] * self.lo, cb[-1])
        self.exact = np.array([r[3] is None for r in rows])
        self.any_exact = bool(self.exact.any())
        self.coef = np.stack([np.zeros((self.n + 1, 6)) if r[3] is None else r[3] for r in rows])
        self.scale = 2.0 / np.diff(self.breaks)  # x = (u - start) scale - 1 on each sub-span
        self.inner = self.breaks[1:-1]  # u's sub-span: how many inner ends lie at or before it

    def __call__(self, u):
        if self.breaks is None:
            self._build()
        u = np.asarray(u, float).reshape(-1)
        k = np.searchsorted(self.inner, u, side="right")  # (0 before the first end, the last span after)
        x = (u - self.breaks[k]) * self.scale[k] - 1.0
        if len(u) <= GATHER_ROWS:
            out = np.einsum("mk,mkc->mc", chebyshev_rows(x, self.n), self.coef[k]).reshape(-1, 3, 2)
        else:  # rows by sub-span, one product each: no (rows, n + 1, 6) copy of the coefficients
            order = np.argsort(k, kind="stable")
            ks = k[order]
            cuts = np.concatenate([[0], np.flatnonzero(ks[1:] != ks[:-1]) + 1, [len(ks)]])
            T = chebyshev_rows(x[order], self.n)
            by_span = np.empty((len(u), 6))
            for lo, hi in zip(cuts[:-1], cuts[1:]):
                np.matmul(T[lo:hi], self.coef[ks[lo]], out=by_span[lo:hi])
            out = np.empty((len(u), 6))
            out[order] = by_span
            out = out.reshape(-1, 3, 2)
        if self.any_exact:
            slow = np.nonzero(self.exact[k])[0]
            if len(slow):
                cb, span = self.chain_breaks, self.span[k[slow]]
                out[slow] = self.exact_at(span, (u[slow] - cb[span]) / (cb[span + 1] - cb[span]))
        return out


def build_together(interpolants, exact_many):
    """Build the ``interpolants`` not built yet, their passes together: each pass evaluates the
    nodes of all of them in one call ``exact_many([(interpolant, spans, w)])``, which gives their
    exact frames as a list of (k, 3, 2) arrays (one per request; ``exact_at`` of each, or one
    evaluation for chains that share a carrier). A sub-span is kept when its Chebyshev tail is
    within the limits (the module docstring), else halved, at most ``MAX_HALVINGS`` times."""
    work = []
    for it in interpolants:
        if it.breaks is None and not any(it is other for other, _s in work):
            work.append((it, {"todo": [(i, 0.0, 1.0) for i in range(len(it.chain_breaks) - 1)],
                              "kept": [], "limits": None}))
    for _ in range(MAX_HALVINGS + 1):
        live = [(it, st) for it, st in work if st["todo"]]
        if not live:
            break
        requests = []
        for it, st in live:
            x = np.concatenate([_transform(it.n)[0], -_checks(it.n)])  # nodes, then the check points
            spans = np.array([s for s, _, _ in st["todo"]])
            lo, hi = (np.array([r[k] for r in st["todo"]]) for k in (1, 2))
            w = lo[:, None] + (hi - lo)[:, None] * (0.5 * (1.0 - x))[None, :]  # (the nodes: increasing)
            requests.append((it, np.repeat(spans, len(x)), w.reshape(-1)))
        for (it, st), F in zip(live, exact_many(requests)):
            todo = st["todo"]
            F = np.asarray(F, float).reshape(len(todo), it.n + 1 + CHECKS, 6)
            F, checked = F[:, :it.n + 1], F[:, it.n + 1:]
            if st["limits"] is None:
                st["limits"] = _tail_limits(F)
            C = np.einsum("kj,sjc->skc", _transform(it.n)[1], F[:, ::-1])  # values at increasing x
            tail = np.abs(C[:, -2:]).max(axis=1)  # (spans, 6)
            ok = (tail <= st["limits"]).all(axis=1)
            measured = _measured(np.einsum("jk,skc->sjc", chebyshev_rows(_checks(it.n), it.n), C), checked)
            st["kept"] += [(todo[m], C[m], measured[m]) for m in np.nonzero(ok)[0]]
            st["todo"] = [(s, a + h * (b - a), a + (h + 0.5) * (b - a))
                          for m in np.nonzero(~ok)[0] for s, a, b in [todo[m]] for h in (0.0, 0.5)]
    for it, st in work:
        it._finish(st["kept"], st["todo"])  # what still fails (halved once more) is evaluated exactly


@functools.lru_cache(maxsize=None)
def _checks(n):
    """The check points' abscissae ``cos(pi (j + 1/2) / n)``, ``j = n/2 - 1, n/2`` (read-only)."""
    j = n // 2 - 1 + np.arange(CHECKS)
    x = np.cos(np.pi * (j + 0.5) / n)
    x.setflags(write=False)
    return x


def _measured(fitted, exact):
    """Per sub-span ``(max |dP|, max |dN|)`` between the interpolated and the exact frames at its
    check points (each (spans, CHECKS, 6)); ``inf`` where an exact one is not finite."""
    def normals(F):
        D1 = F[..., 2:4]
        return np.stack([-D1[..., 1], D1[..., 0]], axis=-1) / np.hypot(D1[..., 0], D1[..., 1])[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        dP = np.hypot(*np.moveaxis(fitted[..., 0:2] - exact[..., 0:2], -1, 0)).max(axis=1)
        dN = np.hypot(*np.moveaxis(normals(fitted) - normals(exact), -1, 0)).max(axis=1)
    out = np.column_stack([dP, dN])
    out[~np.isfinite(exact).all(axis=(1, 2))] = np.inf
    return np.where(np.isfinite(out), out, np.inf)


def _tail_limits(F):
    """Per component of ``(P, P', P'')`` (6,): the accepted tails of the module docstring."""
    P, D1, D2 = F[..., 0:2], F[..., 2:4], F[..., 4:6]
    size = max(float(np.ptp(P.reshape(-1, 2), axis=0).max()), 1e-300)
    speed = float(np.hypot(D1[..., 0], D1[..., 1]).max())
    bend = float(np.hypot(D2[..., 0], D2[..., 1]).max()) + speed ** 2 / size
    rounding = ROUNDING * float(np.abs(P).max())
    return np.repeat([max(REL * size, rounding), REL * speed, REL * bend], 2)
