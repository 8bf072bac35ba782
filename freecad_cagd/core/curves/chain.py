"""``SpanChain``: a curve as a chain of polynomial Bezier spans, with its carrier.

The chain is what the tracers produce and what sketches, JSON, SVG and offsets are
made from. Span ``i`` runs over the global parameter interval ``[breaks[i],
breaks[i+1]]`` (length ``h_i``, about the span's arc length); its control points
``cp[i]`` are in sketch-plane coordinates. Inside one carrier the spans are built
from unit tangents scaled by ``h_i`` (:mod:`.build`), so consecutive spans have the
same derivative with respect to the global parameter: the chain is C1 there.

Conversion to a B-spline is lossless (:meth:`SpanChain.to_bspline`): the knots are the
breaks; an inner break where the chain is C1 gets multiplicity ``n - 1`` and the
common end point is dropped from the poles (for a C1 junction it is the point
dividing ``b_{n-1}`` and the next span's ``b_1`` in the ratio ``h_i : h_{i+1}``, so
the B-spline with those poles has exactly these spans); any other break keeps
multiplicity ``n`` and every control point.

The carrier is kept per span (``carriers[span_carrier[i]]``, its curve ``curve_ids[i]``
and the span's image in the carrier's parameter space, the cubic Bezier ``qcp[i]``), so
any point, tangent or curvature can be evaluated on the true curve again
(:meth:`SpanChain.true_points`: parameter guesses projected onto the true curve). ``check`` says how the chain was checked
against the true curve (``certified``, ``points_per_span``, ``max_error``, ``tol``).
"""
import numpy as np

from . import bezier_spans

C1_RELATIVE = 1e-9  # relative mismatch of end derivatives still counted as C1
SLIVER = 1e-9  # local parameter within which a cut end is taken to be at the span's break
TRUTH_PER_SPAN = 8  # true points per span kept by a cut piece (for line/arc recognition)


class SpanChain:
    """Bezier spans ``cp`` (m, n+1, dim) over ``breaks`` (m+1,), ``closed`` or not."""

    def __init__(self, cp, breaks, closed=False, carriers=(), span_carrier=None, curve_ids=None, qcp=None,
                 check=None, truth=None):
        self.cp = np.asarray(cp, float)
        self.breaks = np.asarray(breaks, float)
        self.closed = bool(closed)
        self.carriers = list(carriers)
        m = self.cp.shape[0]
        self.span_carrier = np.zeros(m, int) if span_carrier is None else np.asarray(span_carrier, int)
        self.curve_ids = np.zeros(m, int) if curve_ids is None else np.asarray(curve_ids, int)
        self.qcp = qcp
        self.check = dict(check or {})
        self._truth = None if truth is None else np.asarray(truth, float)
        self.written = (None, None)  # (tol, the form a sketch writes): cached by compact.written_forms
        self.cut_ends = (False, False)  # whether ``piece`` cut it inside a span at its start, its end

    @property
    def truth(self):
        """True points (sketch plane) the chain is known to follow: the check points it was
        built with, or (cut and joined chains) ``TRUTH_PER_SPAN`` per span made on first use."""
        if self._truth is None:
            if self.qcp is None or not self.carriers:
                return np.zeros((0, self.cp.shape[2]))
            w = np.arange(TRUTH_PER_SPAN) / TRUTH_PER_SPAN
            self._truth = self.true_plane_points(np.repeat(np.arange(self.spans), TRUTH_PER_SPAN),
                                                 np.tile(w, self.spans))
        return self._truth

    @truth.setter
    def truth(self, points):
        self._truth = np.asarray(points, float)

    @property
    def degree(self):
        return self.cp.shape[1] - 1

    @property
    def spans(self):
        return self.cp.shape[0]

    @property
    def start(self):
        return self.cp[0, 0]

    @property
    def end(self):
        return self.cp[-1, -1]

    def start_tangent(self):
        d = self.cp[0, 1] - self.cp[0, 0]
        return d / max(float(np.linalg.norm(d)), 1e-300)

    def end_tangent(self):
        d = self.cp[-1, -1] - self.cp[-1, -2]
        return d / max(float(np.linalg.norm(d)), 1e-300)

    def reversed(self):
        """The same chain run backwards (carrier records swapped)."""
        b = self.breaks[-1] + self.breaks[0] - self.breaks[::-1]
        return SpanChain(self.cp[::-1, ::-1], b, self.closed, self.carriers, self.span_carrier[::-1],
                         self.curve_ids[::-1], None if self.qcp is None else self.qcp[::-1, ::-1],
                         self.check, None if self._truth is None else self._truth[::-1])

    # -- evaluation -----------------------------------------------------------------
    def locate(self, u):
        """(span index, local parameter w) of global parameters ``u`` (k,)."""
        u = np.asarray(u, float).reshape(-1)
        i = np.minimum(np.maximum(np.searchsorted(self.breaks, u, side="right") - 1, 0), self.spans - 1)
        h = self.breaks[i + 1] - self.breaks[i]
        return i, (u - self.breaks[i]) / h

    def evaluate(self, u, derivative=0):
        """Points (``derivative`` = 0) or derivatives (1, 2) with respect to the global parameter."""
        return self.evaluate_at(*self.locate(u), derivative)

    def evaluate_at(self, i, w, derivative=0):
        """:meth:`evaluate` at span indices ``i`` and local parameters ``w`` (:meth:`locate`)."""
        cp = self.cp[i]
        h = (self.breaks[i + 1] - self.breaks[i])[:, None]
        for _ in range(derivative):
            cp = bezier_spans.derivative(cp)
        return bezier_spans.evaluate(cp, w[:, None])[:, 0] / h ** derivative

    def length(self, per_span=16):
        """Arc length by Gauss-Legendre quadrature, ``per_span`` nodes per span (exact for the
        polynomial speed up to degree 2 per_span - 1; the speed is the root of a polynomial,
        so this is a quadrature, good to rounding for smooth spans)."""
        x, wts = np.polynomial.legendre.leggauss(per_span)
        w = 0.5 * (x + 1.0)
        d = bezier_spans.evaluate(bezier_spans.derivative(self.cp), np.broadcast_to(w, (self.spans, per_span)))
        return float(0.5 * np.sum(np.linalg.norm(d, axis=-1) @ wts))

    # -- conversions ----------------------------------------------------------------
    def c1_breaks(self):
        """Per inner break, whether the chain is C1 there (matching global derivatives)."""
        if self.spans < 2:
            return np.zeros(0, bool)
        h = np.diff(self.breaks)
        left = (self.cp[:-1, -1] - self.cp[:-1, -2]) / h[:-1, None]
        right = (self.cp[1:, 1] - self.cp[1:, 0]) / h[1:, None]
        scale = np.maximum(np.linalg.norm(left, axis=1), np.linalg.norm(right, axis=1))
        return np.linalg.norm(left - right, axis=1) <= C1_RELATIVE * np.maximum(scale, 1e-300)

    def joint_breaks(self):
        """Per inner break, whether one carrier curve (a patch's section) meets the next there."""
        piece = np.stack([self.span_carrier, self.curve_ids], axis=1)
        return np.any(piece[1:] != piece[:-1], axis=1)

    def pole_count(self):
        """The number of poles of :meth:`to_bspline` (each C1 inner break saves one)."""
        if self.degree < 2:
            return self.degree * self.spans + 1
        return self.degree * self.spans + 1 - int(self.c1_breaks().sum())

    def to_bspline(self):
        """The chain as one B-spline: {"degree", "knots", "mults", "poles", "weights"} (lossless):
        each span's inner control points and, at an inner break where the chain is not C1,
        its end point (multiplicity n there; n - 1 where it is C1). A closed chain's last pole
        is its first, so the B-spline is closed exactly (its end point moves by the gap the
        joining closed, within the join tolerance)."""
        n = self.degree
        joined = self.c1_breaks() & (n >= 2)
        block = self.cp[:, 1:]  # (m, n, dim): inner points, then the span's end
        keep = np.ones(block.shape[:2], bool)
        keep[:-1, n - 1] = ~joined
        poles = np.vstack([self.cp[:1, 0], block[keep]])
        if self.closed:  # it ends where it starts (the tracer's or the join's last point within rounding)
            poles[-1] = poles[0]
        mults = [n + 1] + np.where(joined, n - 1, n).tolist() + [n + 1]
        return {"degree": n, "knots": self.breaks.tolist(), "mults": mults, "poles": poles.tolist(),
                "weights": [1.0] * len(poles)}

    def piece(self, u0, u1):
        """The sub-chain over the global parameters ``[u0, u1]`` (inside ``[breaks[0], breaks[-1]]``,
        ``u0 < u1``): the spans it crosses, the end ones cut by de Casteljau (exact; the
        parameter images ``qcp`` cut the same way, a cut end's then moved to the parameter of
        the true point nearest the cut point by :func:`true_cut_ends`, which the caller runs on
        all its pieces at once: ``cut_ends`` says which ends were cut; its ``truth`` made on demand). A piece within
        rounding of the whole chain is the chain's own spans (and truth) on ``[u0, u1]``."""
        i, w = self.locate([u0, u1])
        (i0, i1), (w0, w1) = i.tolist(), w.tolist()
        # an end within rounding of a break ends there: no sliver span of zero length
        if w1 <= SLIVER and i1 > i0:
            i1, w1 = i1 - 1, 1.0
        if w0 >= 1.0 - SLIVER and i0 < i1:
            i0, w0 = i0 + 1, 0.0
        breaks = np.concatenate([[u0], self.breaks[i0 + 1:i1 + 1], [u1]])
        if i0 == 0 and i1 == self.spans - 1 and w0 <= SLIVER and w1 >= 1.0 - SLIVER:  # all of it
            return SpanChain(self.cp, breaks, False, self.carriers, self.span_carrier, self.curve_ids, self.qcp,
                             self.check, self._truth)
        idx = np.arange(i0, i1 + 1)
        wa, wb = np.zeros(idx.size), np.ones(idx.size)
        wa[0], wb[-1] = w0, w1
        qcp = None if self.qcp is None else bezier_spans.segments(self.qcp[idx], wa, wb)
        out = SpanChain(bezier_spans.segments(self.cp[idx], wa, wb), breaks, False, self.carriers,
                        self.span_carrier[idx], self.curve_ids[idx], qcp, self.check)
        out.cut_ends = (w0 > SLIVER, w1 < 1.0 - SLIVER)
        return out

    def _sample_params(self, chord_tol):
        """(span index, w) of the chord samples after the start point."""
        return span_steps(bezier_spans.chord_counts(self.cp, chord_tol))

    def sample(self, chord_tol):
        """Points (k, dim) along the chain whose chords stay within ``chord_tol`` of it
        (:func:`bezier_spans.chord_counts`); the end point closes a closed chain."""
        return self.samples(chord_tol)[1]

    def samples(self, chord_tol):
        """(global parameters (k,), points (k, dim), carrier parameters (k, 2) or None) of the
        chord samples of :meth:`sample`, the start point first."""
        return samples_of([self], chord_tol)[0]

    def true_params(self, idx, w):
        """Carrier parameters of span ``idx`` at local ``w``, projected onto the true curve, per
        carrier (two Newton steps from the span's parameter image, as the chain's own check)."""
        for carrier, parts, ids, q in by_carrier([self], [idx], [w]):
            yield carrier, np.concatenate([rows for _, rows in parts]), ids, carrier.project(q, ids, iterations=2)

    def true_plane_points(self, idx, w):
        """Sketch-plane points ON the true curve at span ``idx``, local ``w`` (parameter images
        projected onto the carrier's curve)."""
        return true_plane_points_of([self], [idx], [w])[0]

    def true_points(self, chord_tol):
        """3-D points ON the true curve at the chain's chord samples for ``chord_tol``: each
        sample's parameter image (``qcp``) projected onto the carrier's curve."""
        idx, w = self._sample_params(chord_tol)
        idx = np.concatenate([[0], idx])
        w = np.concatenate([[0.0], w])
        out = np.empty((len(idx), 3))
        for carrier, rows, ids, q in self.true_params(idx, w):
            out[rows] = carrier.space_points(q, ids)
        return out


def by_carrier(chains, idx_list, w_list):
    """Parameter images of spans ``idx_list[k]`` at local ``w_list[k]`` of ``chains[k]``, grouped
    by carrier for all chains: yields ``(carrier, [(k, rows)], ids, q)`` (rows of chain ``k``'s
    request, in ``q``'s order)."""
    groups = {}
    for k, (chain, idx, w) in enumerate(zip(chains, idx_list, w_list)):
        q = np.einsum("kj,kjd->kd", bezier_spans.bernstein_rows(3, w), chain.qcp[idx])
        for c, carrier in enumerate(chain.carriers):
            rows = np.nonzero(chain.span_carrier[idx] == c)[0]
            if rows.size:
                entry = groups.setdefault(id(carrier), (carrier, [], [], []))
                entry[1].append((k, rows))
                entry[2].append(chain.curve_ids[idx[rows]])
                entry[3].append(q[rows])
    for carrier, parts, ids, qs in groups.values():
        yield carrier, parts, np.concatenate(ids), np.vstack(qs)


def true_cut_ends(chains):
    """Give every cut end of the ``chains`` (``SpanChain.piece``'s ``cut_ends``; None entries are
    skipped) the parameter of the true point nearest the cut point, all ends of one carrier in one
    call of its ``foot_parameters`` (carriers without it are left as they are).

    De Casteljau cuts the spans and their parameter images at the same ``w``, but the image is the
    parameter Hermite of the nodes, not the parameter of the span's point: its projection onto the
    curve lies along the curve from the cut point (1e-4 on a cut span of a section of OCCT's bottle,
    tolerance 9e-6), and an offset would start its end there. The found parameter replaces the
    image's end control point, and the next control point moves with it (same end tangent)."""
    groups = {}
    for chain in chains:
        if chain is None or chain.qcp is None:
            continue
        for row, end, cut in ((0, 0, chain.cut_ends[0]), (chain.spans - 1, -1, chain.cut_ends[1])):
            carrier = chain.carriers[chain.span_carrier[row]] if cut else None
            if carrier is None or not hasattr(carrier, "foot_parameters") or not np.isfinite(chain.qcp[row]).all():
                continue
            groups.setdefault(id(carrier), (carrier, []))[1].append((chain, row, end))
    for carrier, ends in groups.values():
        q = carrier.foot_parameters(np.array([c.qcp[r, e] for c, r, e in ends]),
                                    np.array([c.curve_ids[r] for c, r, e in ends]),
                                    np.array([c.cp[r, e] for c, r, e in ends]))
        for (chain, row, end), qe in zip(ends, q):
            if np.isfinite(qe).all():
                chain.qcp[row, 1 if end == 0 else -2] += qe - chain.qcp[row, end]
                chain.qcp[row, end] = qe
        for chain, _row, _end in ends:
            chain.cut_ends = (False, False)


def span_steps(counts, first=1):
    """(span index, w) of ``counts[i]`` equal steps in each span ``i``, in order: ``w = (j + first)
    / counts[i]`` for ``j < counts[i]`` (``first = 1``: the steps after the span's start; 0: from it)."""
    idx = np.repeat(np.arange(len(counts)), counts)
    return idx, (np.arange(idx.size) - np.repeat(np.cumsum(counts) - counts, counts) + first) / counts[idx]


def samples_of(chains, chord_tol):
    """``chain.samples(chord_tol)`` of every chain, the chains of one degree (and with or
    without parameter images) evaluated together."""
    out = [None] * len(chains)
    groups = {}
    for k, c in enumerate(chains):
        groups.setdefault((c.degree, c.qcp is None, c.cp.shape[2]), []).append(k)
    for (degree, bare, _dim), members in groups.items():
        cp = np.concatenate([chains[k].cp for k in members])
        spans = np.array([chains[k].spans for k in members])
        first = np.concatenate([[0], np.cumsum(spans)[:-1]])  # each chain's first span
        counts = bezier_spans.chord_counts(cp, chord_tol)
        idx, w = span_steps(counts)
        at = np.concatenate([[0], np.cumsum(counts)])[first]  # where each chain's steps begin
        idx, w = np.insert(idx, at, first), np.insert(w, at, 0.0)  # each chain's start point first
        pts = np.einsum("kj,kjd->kd", bezier_spans.bernstein_rows(degree, w), cp[idx])
        q = None if bare else np.einsum("kj,kjd->kd", bezier_spans.bernstein_rows(3, w),
                                         np.concatenate([chains[k].qcp for k in members])[idx])
        start = np.concatenate([chains[k].breaks[:-1] for k in members])
        width = np.concatenate([np.diff(chains[k].breaks) for k in members])
        u = start[idx] + w * width[idx]
        ends = np.cumsum(np.add.reduceat(counts, first) + 1)
        for k, lo, hi in zip(members, np.r_[0, ends[:-1]], ends):
            out[k] = (u[lo:hi], pts[lo:hi], None if q is None else q[lo:hi])
    return out


def true_plane_points_of(chains, idx_list, w_list, iterations=2):
    """Sketch-plane points ON the true curves, one array per chain: the spans' parameter images
    projected by ``iterations`` Newton steps (``carrier.project_points``), one projection per
    carrier for all chains."""
    out = [np.empty((len(idx), chain.cp.shape[2])) for chain, idx in zip(chains, idx_list)]
    for carrier, parts, ids, q in by_carrier(chains, idx_list, w_list):
        pts = carrier.project_points(q, ids, iterations=iterations)[1]
        at = 0
        for k, rows in parts:
            out[k][rows] = pts[at:at + len(rows)]
            at += len(rows)
    return out
