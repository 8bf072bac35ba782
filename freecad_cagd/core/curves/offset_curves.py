"""The trimmed offset as curves on the true offset: lines, arcs and B-splines.

Each part of an ``offsets.assemble.OffsetChain`` is made of stretches of one raw run each
(``OffsetChain.runs``: path, run, points, path positions):

* a stretch of a run offsetting a source piece lies on the true offset
  ``O(t) = P(t) + s d N(t)`` (``s`` the side): its points are the offset sampler's, within
  ``tol / 4`` of ``O`` as a polyline, each a point of ``O`` at its own parameter; its ends
  and its cuts between two samples are put on ``O`` (a cut projected by Gauss-Newton on
  ``|O(t) - X|``). Where those points lie within ``tol / 2`` of a line or a circle it is
  that line or arc (``primitives.recognise_points``); else it is the quintic B-spline
  fitted to them (``compact.fit_points``, within ``CHAIN_SHARE tol`` at every point; C2
  knots where the piece's third derivative may jump, ``Piece.joints``), plus the measured
  deviation of the offset points from their exact places where the piece interpolates its
  exact frames (``Piece.exact``; ``frame_interpolant.FrameInterpolant.deviation``, measured at
  check points of every sub-span when it was built); where no such form is found, a chain of cubic Hermite spans
  built from every ``NODE_STRIDE``-th point on :class:`OffsetCarrier` (``build.build_chains``:
  exact points and tangents of ``O``, checked against ``O`` within ``tol / 2``;
  ``O' = P' (1 - s d k)``), or its line or arc (``primitives.recognise``);
* a stretch of a straight or circular piece (``Piece.straight``, ``Piece.circle``) is its
  segment, or the arc of radius ``r -+ d`` about the same centre, exactly;
* a join arc or end cap is the arc of radius ``d`` about its centre, exactly;
* miter legs (and anything else: bridges, cutters) are straight segments, exactly.

``offset_curves(chains, distance, tol)``: per offset chain, per part, a list of
``primitives.Line``, ``primitives.Arc``, ``compact.CompactSpline`` or :class:`chain.SpanChain`
in order.
``written_offsets(chains, distance, tol)``: per offset chain, its curves in order as a sketch
writes them: a span chain as its compact B-spline (``compact.compact_forms``, within
``CHAIN_SHARE tol`` of the true offset, as the chain) where that has fewer poles.
"""

import math

import numpy as np

from freecad_cagd.core.offsets.pieces import exact_arrays, frame_quantities
from freecad_cagd.core.precision import CONFUSION

from . import bezier_spans
from .build import CHAIN_SHARE, CHECKS, build_chains
from .compact import FIRST_RATIO, compact_forms, fit_points
from .primitives import Arc, Line, recognise, recognise_points

GAUSS_NEWTON = 4  # steps projecting a stretch's points onto the true offset
SLIVER = 1e-3  # stretches shorter than this many tolerances (or CONFUSION) are rounding, not drawn
NEAR_SAMPLE = 0.25  # a sample stands in for a check point within this share of the check points' spacing
NODE_STRIDE = 64  # the chain starts from every 64th point and refines where the check asks: the
# offset's polyline is within tol / 4, so 64 of its steps turn by 64 sqrt(2 tol / R) (0.03 rad at
# tol = 1e-7 R), where a cubic Hermite span is orders of magnitude within tol / 2 and its check,
# at samples, costs no evaluation
EXACT_STRIDE = 8  # where a piece's exact frames stand beside fast ones that no interpolant measured, every
# 8th point of a stretch fitted directly is evaluated on the exact frames too
MAX_DEVIATION = 0.1  # a stretch fitted directly is left to the chain where its piece's interpolated frames
# may move its points by this share of the fit's tolerance (an interpolant within its estimate is 1e-12 of
# the size off)


class OffsetCarrier:
    """Offsets ``O(t) = P(t) + s d N(t)`` of source pieces: curve ``i`` is ``curves[i]`` =
    (piece, side) at distance ``distance``; parameters ``q = (t, 0)``.

    Its frames are the pieces' ``frames`` (``exact``: ``Piece.frames(exact=True)``, the exact
    frames where a piece interpolates them, ``exact_pieces``). The offset sampler's frames of
    each piece (``pieces.sample_frames``, cached on the piece) are the same frames (not for an
    exact carrier of an interpolating piece), so points of ``O`` already: a node at a sampled
    parameter takes its frame from there, and a span's check point takes the sample nearest to
    its guess when that sample lies within ``NEAR_SAMPLE`` of the spacing of the guesses
    (``check_points``) rather than a new evaluation."""
    monotone = True

    def __init__(self, curves, distance, exact=False):
        self.curves, self.distance, self.exact = list(curves), float(distance), exact
        self.known = [None if exact and piece.exact is not None else _sampled(piece) for piece, _side in self.curves]
        self.piece_of = _first_index([id(piece) for piece, _side in self.curves])
        self.sides = np.array([side for _piece, side in self.curves], float)

    def _frames(self, q, ids):
        """(O, O') at parameters ``q`` of curves ``ids`` (rows): sampled frames where ``t`` is a
        sample's parameter, new evaluations elsewhere (one per piece)."""
        P, N = np.empty((len(ids), 2)), np.empty((len(ids), 2))
        speed, kappa = np.empty(len(ids)), np.empty(len(ids))
        t = q[:, 0]
        miss = np.ones(len(ids), bool)
        for i in np.unique(ids):
            rows = np.nonzero(ids == i)[0]
            at, hit = self._sample_index(int(i), t[rows])
            if hit.any():
                for out, arr in zip((P, N, speed, kappa), self.known[int(i)][1:]):
                    out[rows[hit]] = arr[at[hit]]
                miss[rows[hit]] = False
        by_piece = self.piece_of[ids]
        for k in np.unique(by_piece[miss]):
            rows = np.nonzero(miss & (by_piece == k))[0]
            P[rows], D1, D2 = self.curves[int(k)][0].frames(t[rows], self.exact)
            N[rows], speed[rows], kappa[rows] = frame_quantities(D1, D2)
        side = self.sides[ids]
        O = P + (side * self.distance)[:, None] * N
        tangent = np.column_stack([N[:, 1], -N[:, 0]])  # P' / |P'| for the left normal N
        return O, (speed * (1.0 - side * self.distance * kappa))[:, None] * tangent

    def _sample_index(self, i, t):
        """(index of the sample at each parameter ``t``, whether it is exactly there)."""
        known = self.known[i]
        if known is None:
            return np.zeros(len(t), int), np.zeros(len(t), bool)
        kt = known[0]
        at = np.clip(np.searchsorted(kt, t), 0, len(kt) - 1)
        return at, kt[at] == t

    def points(self, q, ids):
        return self._frames(np.asarray(q, float), ids)[0]

    def jet(self, q, ids):
        O, dO = self._frames(np.asarray(q, float), ids)
        speed = np.maximum(np.hypot(dO[:, 0], dO[:, 1]), 1e-300)
        D = np.zeros((len(ids), 2))
        D[:, 0] = 1.0 / speed
        return O, dO / speed[:, None], D

    def project(self, q, ids, iterations=None):
        return np.array(q, float)  # every parameter is a point of the offset

    def project_points(self, q, ids, iterations=None):
        return self.project(q, ids), self.points(q, ids)

    def check_points(self, qa, qb, guess, ids):
        """True check points of the spans ``qa -> qb`` (see the class docstring): each guess
        moved to the sample strictly inside its span nearest to it where that sample is within
        ``NEAR_SAMPLE`` times the guesses' spacing ``|t_b - t_a| / (checks + 1)``, evaluated where
        none is. (Samples crowd where the curve bends and thin out where it is straight: the
        nearest one of a span may be far from its guess, and checks all taken in the crowd
        would miss the span's error elsewhere.)"""
        q = np.array(guess, float)
        checks = q.shape[1]
        for i in np.unique(ids):
            known = self.known[int(i)]
            if known is None:
                continue
            kt = known[0]
            rows = np.nonzero(ids == i)[0]
            lo, hi = np.minimum(qa[rows, 0], qb[rows, 0]), np.maximum(qa[rows, 0], qb[rows, 0])
            first, last = np.searchsorted(kt, lo, side="right"), np.searchsorted(kt, hi, side="left") - 1
            inside = last >= first
            if not inside.any():
                continue
            rows, first, last, lo, hi = rows[inside], first[inside], last[inside], lo[inside], hi[inside]
            t = q[rows, :, 0]
            j = np.minimum(np.maximum(np.searchsorted(kt, t), 1), len(kt) - 1)
            j = np.where(np.abs(kt[j - 1] - t) <= np.abs(kt[j] - t), j - 1, j)
            j = np.minimum(np.maximum(j, first[:, None]), last[:, None])
            near = np.abs(kt[j] - t) <= (NEAR_SAMPLE / (checks + 1)) * (hi - lo)[:, None]
            q[rows, :, 0] = np.where(near, kt[j], t)
        return q, self.points(q.reshape(-1, 2), np.repeat(ids, checks)).reshape(q.shape[0], checks, -1)


def _first_index(keys):
    """For each key, the index of its first occurrence (an array)."""
    first = {}
    return np.array([first.setdefault(k, i) for i, k in enumerate(keys)], int)


def _sampled(piece):
    """The densest sampling ``(t, P, N, speed, kappa)`` cached on ``piece`` (None if none)."""
    best = None
    for _reach, data, _bounds in piece.cache.values():
        if best is None or len(data[0]) > len(best[0]):
            best = data
    return best


def _guess_params(path, run, pos):
    """Piece parameters at path positions ``pos`` of a stretch of ``run``: interpolated
    between the run's own vertices (and its first parameter at the vertex it starts from)."""
    m = len(path.V) - 1
    own = np.nonzero(path.vertex_run == run)[0]
    at, ts = own.astype(float), path.vertex_t[own]
    first = path.run_start.get(run)
    if first is not None and own[0] > 0 and path.vertex_run[own[0] - 1] != run:
        at, ts = np.concatenate([[own[0] - 1.0], at]), np.concatenate([[first], ts])
    ok = np.isfinite(ts)
    at, ts = at[ok], ts[ok]
    if not len(at):
        return None
    p = np.asarray(pos, float)
    if path.closed:  # a stretch after the seam has positions beyond the last vertex
        p = np.where(p > at[-1] + 0.5, p - m, p)
    return np.interp(p, at, ts)


def _split_at_seams(paths, records):
    """The stretches ``records`` with each one that passes the seam of its closed path (its
    positions run beyond the last vertex, ``m``, back onto the first) cut there in two: a run
    that covers the seam is the offset of a closed piece, whose parameter jumps there from
    the end of its domain back to its start, so each part gets a chain of its own."""
    out = []
    for path_id, run, pts, pos in records:
        path = paths[path_id]
        m = len(path.V) - 1
        p = np.asarray(pos, float)
        k = int(np.searchsorted(p, m, side="right"))  # the first position beyond the seam
        if not path.closed or k in (0, len(p)) or path.runs[run][0] != "piece":
            out.append((path_id, run, pts, pos))
            continue
        pts = np.asarray(pts, float)
        first_p, first_x = p[:k], pts[:k]
        if first_p[-1] != m:  # the seam vertex ends the first part and starts the second
            first_p, first_x = np.append(first_p, m), np.vstack([first_x, path.V[m]])
        out += [(path_id, run, first_x, first_p),
                (path_id, run, np.vstack([path.V[0], pts[k:]]), np.insert(p[k:] - m, 0, 0.0))]
    return out


def _project(piece, side, distance, X, t):
    """Gauss-Newton on ``|O(t) - X|^2`` from ``t`` (within the piece's domain)."""
    lo, hi = piece.domain
    for _ in range(GAUSS_NEWTON):
        P, D1, D2 = piece.frames(t)
        N, _speed, kappa = frame_quantities(D1, D2)
        O = P + side * distance * N
        dO = D1 * (1.0 - side * distance * kappa)[:, None]
        g = np.einsum("kd,kd->k", dO, dO)
        t = np.clip(t + np.einsum("kd,kd->k", X - O, dO) / np.where(g > 0, g, np.inf), lo, hi)
    return t


def _arc(centre, radius, pts, tol):
    """The arc about ``centre`` of ``radius`` from the angle of the first of ``pts`` to that of the
    last (counter-clockwise from the smaller), or None when it is no longer than a sliver (a
    stretch that folds back ends where it began: its polyline is longer than its arc)."""
    ang = np.unwrap(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))
    a0, a1 = (ang[0], ang[-1]) if ang[-1] >= ang[0] else (ang[-1], ang[0])
    return Arc(centre, radius, a0, a1) if (a1 - a0) * radius > _sliver(tol) else None


def offset_curves(chains, distance, tol):
    """See the module docstring."""
    out, stretches = [], []
    for chain in chains:
        per_part = []
        for records in chain.runs:
            shapes = []
            for path_id, run, pts, pos in _split_at_seams(chain.paths, records):
                if np.hypot(*np.diff(pts, axis=0).T).sum() <= _sliver(tol):
                    continue  # a stretch of rounding (a cut on a run's end)
                path = chain.paths[path_id]
                kind, piece, side = path.runs[run]
                if kind == "piece" and piece is not None and (piece.straight or piece.circle is not None):
                    shapes.append(_exact_offset(piece, side, distance, np.asarray(pts, float), tol))
                    continue
                if kind == "piece" and piece is not None:
                    t = _guess_params(path, run, pos)
                    if t is not None:
                        stretches.append(_Stretch((len(out), len(per_part), len(shapes)), piece, side, t,
                                                  np.asarray(pts, float), np.asarray(pos, float), chain.closed and
                                                  len(chain.parts) == 1 and len(records) == 1))
                        shapes.append(None)  # its curve, made below with all the others
                        continue
                if kind == "arc" and run in path.centres:
                    shapes.append(_arc(path.centres[run], distance, np.asarray(pts, float), tol))
                else:
                    shapes.append(_line(pts, tol))
            per_part.append(shapes)
        out.append(per_part)
    for st, shape in zip(stretches, _stretch_curves(stretches, distance, tol)):
        c, p, s = st.slot
        out[c][p][s] = shape
    return [[_merged([x for x in shapes if x is not None], tol) for shapes in per_part] for per_part in out]


class _Stretch:
    """A stretch of the offset of one source piece: its ``slot`` (chain, part, shape), the
    ``piece`` and ``side``, the piece parameters ``t`` of its points ``pts`` (samples of the true
    offset where their path position ``pos`` is a whole number; cuts between samples
    elsewhere) and whether it is a whole ``closed`` offset curve."""

    def __init__(self, slot, piece, side, t, pts, pos, closed):
        self.slot, self.piece, self.side, self.t, self.pts, self.pos = slot, piece, side, t, pts, pos
        self.closed = bool(closed)


def _stretch_curves(stretches, distance, tol):
    """The curve of each stretch: its true points (:func:`_on_offset`) fitted directly
    (:func:`_fitted_stretches`) where that succeeds, else the chain of cubic Hermite spans
    built from every ``NODE_STRIDE``-th of them (:func:`_chain_curves`); None for a stretch
    within rounding of one point."""
    for st in stretches:
        st.t, st.pts = _on_offset(st, distance)
    shapes = _fitted_stretches(stretches, distance, tol)
    rest = [k for k, shape in enumerate(shapes) if shape is None]
    for k, shape in zip(rest, _chain_curves([stretches[k] for k in rest], distance, tol)):
        shapes[k] = shape
    return [None if shape is _DROPPED else shape for shape in shapes]


_DROPPED = object()  # a stretch within rounding of one point: nothing is drawn


def _on_offset(st, distance):
    """(parameters, points) of a stretch, all on the true offset: its cuts between samples
    projected onto it (Gauss-Newton on ``|O(t) - X|``), its ends and cuts evaluated there (its
    first point may be the vertex its run starts from, shared with the run before)."""
    t, pts = np.array(st.t, float), np.array(st.pts, float)
    cut = np.nonzero(st.pos % 1.0 != 0.0)[0]
    if cut.size:
        t[cut] = _project(st.piece, st.side, distance, pts[cut], t[cut])
    fresh = np.unique(np.concatenate([[0], cut, [len(t) - 1]]))
    pts[fresh] = _offset_points(st.piece, st.side, distance, t[fresh])
    return t, pts


def _offset_points(piece, side, distance, t):
    """``O(t) = P(t) + s d N(t)`` of ``piece``."""
    P, D1, D2 = piece.frames(t)
    return P + side * distance * frame_quantities(D1, D2)[0]


def _fitted_stretches(stretches, distance, tol):
    """Per stretch, a line or an arc within ``tol / 2`` of its points
    (``primitives.recognise_points``), else its compact B-spline fitted to them
    (``compact.fit_points`` within ``CHAIN_SHARE tol``, less the deviation below), or None
    where neither is found or the exact check fails; ``_DROPPED`` when its points lie within
    twice the sliver of each other. Its points lie on the offset of the piece's frames, the
    exact frames where those are exact; where a piece interpolates its exact frames
    (``Piece.exact``) the interpolant's measured deviation at this distance
    (``FrameInterpolant.deviation``: its largest at the check points of its sub-spans; for other
    fast frames, measured at every ``EXACT_STRIDE``-th point: ``_deviations``) is added to the
    fit's error; a stretch whose deviation is above ``MAX_DEVIATION`` of its share is left
    to the chain, which is checked and built on the exact frames."""
    share = CHAIN_SHARE * tol
    deviation = _deviations(stretches, distance)
    out, fits, fitted = [None] * len(stretches), [], []
    for k, st in enumerate(stretches):
        if np.hypot(*np.diff(st.pts, axis=0).T).sum() <= 2 * _sliver(tol):
            out[k] = _DROPPED
            continue
        if deviation[k] > MAX_DEVIATION * share:
            continue
        shape = recognise_points(st.pts, st.closed, 0.5 * tol - deviation[k])
        if shape is not None:
            out[k] = shape
            continue
        fits.append((st.pts, _inside(st.piece.breaks, st.t)[FIRST_RATIO - 1::FIRST_RATIO], _inside(st.piece.joints, st.t),
                     st.closed))
        fitted.append(k)
    for k, form in zip(fitted, fit_points(fits, share - deviation[fitted].max(), 0.25 * tol) if fits else []):
        if form is not None:
            form.error += deviation[k]
            out[k] = form
    return out


def _deviations(stretches, distance):
    """Per stretch, how far its points may lie from the same points on the exact frames: 0 where
    its piece's frames are exact; its interpolant's measured deviation where the piece has one
    (``FrameInterpolant.deviation``); else (exact frames beside some other fast ones) the largest
    distance at every ``EXACT_STRIDE``-th point and the last, one evaluation per piece for both
    sides (pieces that share an exact evaluator together: ``exact_arrays``)."""
    dev = np.zeros(len(stretches))
    by_piece = {}
    for k, st in enumerate(stretches):
        if st.piece.exact is not None and st.piece.interpolant is not None:
            dev[k] = st.piece.interpolant.deviation(distance)
        elif st.piece.exact is not None:
            by_piece.setdefault(id(st.piece), []).append(k)
    if not by_piece:
        return dev
    groups = list(by_piece.values())
    rows = [[np.unique(np.append(np.arange(0, len(stretches[k].t), EXACT_STRIDE), len(stretches[k].t) - 1))
             for k in ks] for ks in groups]
    arrays = exact_arrays([stretches[ks[0]].piece for ks in groups],
                          [np.concatenate([stretches[k].t[r] for k, r in zip(ks, rs)]) for ks, rs in zip(groups, rows)])
    for ks, rs, F in zip(groups, rows, arrays):
        N = frame_quantities(F[:, 1], F[:, 2])[0]
        P = F[:, 0]
        start = 0
        for k, r in zip(ks, rs):
            sl = slice(start, start + len(r))
            gap = np.hypot(*(P[sl] + stretches[k].side * distance * N[sl] - stretches[k].pts[r]).T)
            dev[k] = gap.max() if np.isfinite(gap).all() else np.inf
            start += len(r)
    return dev


def _inside(params, t):
    """Indices into ``t`` (monotone) of the samples at ``params`` strictly inside it (the
    sampler puts a sample at every break of its piece), in order."""
    sign = 1.0 if t[-1] >= t[0] else -1.0
    ts, inner = sign * t, sign * np.asarray(params, float)
    inner = np.sort(inner[(inner > ts[0]) & (inner < ts[-1])])
    return np.unique(np.clip(np.searchsorted(ts, inner), 1, len(t) - 2))


def _chain_curves(stretches, distance, tol):
    """Per stretch, the chain of cubic Hermite spans on :class:`OffsetCarrier` from every
    ``NODE_STRIDE``-th of its points (and the last), checked on the exact frames
    (:func:`_exactly_checked`), as a line or an arc where it is one within ``tol / 2``."""
    if not stretches:
        return []
    curves = [(st.piece, st.side) for st in stretches]
    nodes = []
    for st in stretches:
        keep = np.unique(np.append(np.arange(0, len(st.t), NODE_STRIDE), len(st.t) - 1))
        nodes.append(np.column_stack([st.t[keep], np.zeros(len(keep))]))
    built = _exactly_checked(build_chains(OffsetCarrier(curves, distance), nodes, 0.5 * tol), curves, distance,
                             nodes, 0.5 * tol)
    out = []
    for st, chain in zip(stretches, built):
        if chain is None:  # its nodes were one point
            out.append(_line(st.pts, tol))
            continue
        if np.hypot(*np.diff(chain.cp, axis=1).reshape(-1, 2).T).sum() <= 2 * _sliver(tol):
            out.append(_DROPPED)  # its control polygon (no shorter than it, and up to a few % longer
            continue  # for so short a chain) is within twice the sliver: the stretch between two cuts
            # within rounding of each other, projected onto the offset (OCC rejects edges below 1e-7)
        chain.closed = st.closed
        shape = recognise(chain, 0.5 * tol)
        out.append(shape if shape is not None else chain)
    return out


def _exactly_checked(chains, curves, distance, nodes, tol):
    """The chains built on the pieces' frames, checked again on the exact frames where a piece
    interpolates them (``Piece.exact``; otherwise they are the exact frames already): per span,
    its two ends and ``CHECKS`` points at equal parameter steps between them are evaluated
    exactly (one call per piece for all chains); their distances to the span (Newton foot
    points from their chord positions) are its error. A chain within ``tol`` takes the exact
    carrier, those true points and the larger of both errors in its check; one that is not is
    built again on the exact frames from its ``nodes``."""
    if all(piece.exact is None for piece, _side in curves):
        return chains
    live = [k for k, c in enumerate(chains) if c is not None]
    if not live:
        return chains
    carrier = OffsetCarrier(curves, distance, exact=True)
    w = np.arange(1, CHECKS + 1) / (CHECKS + 1.0)
    params = []
    for k in live:
        t = chains[k].qcp[:, [0, 3], 0]  # each span's end parameters
        params.append(np.hstack([t[:, :1], t[:, :1] + w * (t[:, 1:] - t[:, :1]), t[:, 1:]]))  # (m, CHECKS + 2)
    q = np.concatenate([p.reshape(-1) for p in params])
    ids = np.repeat([chains[k].curve_ids[0] for k in live], [p.size for p in params])
    truth = carrier.points(np.column_stack([q, np.zeros(len(q))]), ids)
    out, start = list(chains), 0
    for k, p in zip(live, params):
        chain = chains[k]
        pts = truth[start:start + p.size].reshape(p.shape + (2,))
        start += p.size
        inner = pts[:, 1:-1]
        err = np.maximum(bezier_spans.chord_foot_distances(chain.cp, inner).max(axis=1),
                         np.maximum(np.hypot(*(pts[:, 0] - chain.cp[:, 0]).T),
                                    np.hypot(*(pts[:, -1] - chain.cp[:, -1]).T)))
        if not err.max() <= tol:
            out[k] = build_chains(OffsetCarrier([curves[k]], distance, exact=True), [nodes[k]], tol)[0]
            continue
        chain.carriers = [carrier]
        chain.truth = np.vstack([pts[:, 0], pts[-1:, -1], inner.reshape(-1, 2)])
        chain.check["max_error"] = max(chain.check["max_error"], float(err.max()))
    return out


def _exact_offset(piece, side, distance, pts, tol):
    """The stretch ``pts`` of the offset of a straight or circular piece, exactly: the segment
    between its ends, or the arc about the piece's centre of radius ``|r - s d o|`` (``o`` = +1
    for a counter-clockwise arc, whose left normal points at the centre) between the angles of
    its ends."""
    if piece.straight:
        return _line(pts, tol)
    centre, radius, turn = piece.circle
    return _arc(centre, abs(radius - side * distance * turn), pts, tol)


def _line(pts, tol):
    """The segment between the first and last of ``pts``, or None when they are one point."""
    return Line(pts[0], pts[-1]) if np.linalg.norm(pts[-1] - pts[0]) > _sliver(tol) else None


def _sliver(tol):
    """The length below which a stretch is rounding and is not drawn: ``SLIVER tol``, and never
    less than ``precision.CONFUSION`` (a shorter edge is degenerate in OpenCASCADE; the gap
    left between its neighbours is below what it resolves)."""
    return max(SLIVER * tol, CONFUSION)


def _merged(shapes, tol):
    """Consecutive arcs of one circle (the offsets of the pieces of one arc) as one arc, a
    whole circle when they go all round; consecutive collinear lines as one line."""
    out = []
    for shape in shapes:
        prev = out[-1] if out else None
        kind = getattr(shape, "kind", None)
        if prev is not None and kind == "arc" and getattr(prev, "kind", None) == "arc" and \
                np.linalg.norm(prev.centre - shape.centre) <= tol and abs(prev.radius - shape.radius) <= tol:
            joined = _join_arcs(prev, shape, tol)
            if joined is not None:
                out[-1] = joined
                continue
        if prev is not None and kind == "line" and getattr(prev, "kind", None) == "line":
            a, b = prev.start, shape.end
            ab = b - a
            L = float(np.linalg.norm(ab))
            mid = prev.end - a
            if L > 0 and abs(mid[0] * ab[1] - mid[1] * ab[0]) / L <= 0.5 * tol and 0 < mid @ ab / L < L:
                out[-1] = Line(a, b)
                continue
        out.append(shape)
    return out


def _join_arcs(first, second, tol):
    """The arc running through ``first`` then ``second`` (each counter-clockwise from ``a0``
    to ``a1``) when they meet end to start either way round, else None."""
    def meets(a, b):
        return abs(math.remainder(a - b, 2 * math.pi)) * first.radius <= tol
    sweep = (first.a1 - first.a0) + (second.a1 - second.a0)
    if meets(first.a1, second.a0):
        a0 = first.a0
    elif meets(second.a1, first.a0):
        a0 = second.a0
    else:
        return None
    if abs(sweep - 2 * math.pi) * first.radius <= tol:
        sweep = 2 * math.pi
    return Arc(first.centre, first.radius, a0, a0 + sweep) if sweep <= 2 * math.pi else None


def written_offsets(chains, distance, tol):
    """Per offset chain, its shapes in order, each span chain as its compact form where that is
    smaller (see the module docstring); all chains' compact forms fitted together."""
    per_chain = [[s for shapes in parts for s in shapes] for parts in offset_curves(chains, distance, tol)]
    spans = [s for shapes in per_chain for s in shapes if getattr(s, "kind", None) is None]
    compact = dict(zip(map(id, spans), compact_forms(spans, CHAIN_SHARE * tol)))
    return [[compact.get(id(s)) or s for s in shapes] for shapes in per_chain]


def offset_check(shapes, tol):
    """How written offset ``shapes`` were checked against the true offset: ``{"certified": False,
    "points_per_span": CHECKS, "fitted_to_points": n, "max_error": e, "tol": CHAIN_SHARE tol}``.
    ``n`` B-splines were fitted to the offset sampler's true points and checked at every one
    of them (within ``CHAIN_SHARE tol``); the span chains were checked at ``CHECKS`` points per
    span (``build``, within ``tol / 2``) and their compact forms at their fitting samples.
    ``e`` is the largest distance found at any of those points, 0 without any; a line or an
    arc is within ``tol / 2`` of the true points it was recognised from. Sampled, not
    certified."""
    errors = [s.check["max_error"] if hasattr(s, "check") else s.error
              for s in shapes if getattr(s, "kind", None) in (None, "bspline")]
    return {"certified": False, "points_per_span": CHECKS,
            "fitted_to_points": sum(bool(getattr(s, "to_points", False)) for s in shapes),
            "max_error": float(max(errors, default=0.0)), "tol": CHAIN_SHARE * tol}
