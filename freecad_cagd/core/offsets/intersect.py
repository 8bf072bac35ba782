"""Crossings of raw offset paths: sweep and prune over chunk boxes, then exact segment pairs.

Each path is cut into chunks of ``size`` consecutive segments with their bounding boxes.
Sorting the chunks by ``xmin``, the chunks whose x-interval overlaps that of chunk ``i``
are the later-starting ones with ``xmin <= xmax_i`` (a ``searchsorted``); of those, the
pairs whose y-intervals also overlap are candidate pairs. Two segments ``A0 + alpha r``
and ``B0 + beta s`` cross where ``alpha = (B0 - A0) x s / (r x s)`` and
``beta = (B0 - A0) x r / (r x s)`` both lie in ``[0, 1)`` (``x``: the 2D cross product),
computed on coordinates divided by a power of two (exact) so that nothing overflows.
Where both segments lie on piece offsets, the crossing is refined by Newton on
``O_a(t1) = O_b(t2)`` with the exact offsets ``O = P + s d N``. Collinear segments that
overlap (the coinciding offsets of an edge two components share) cut each other at the end
vertices of one lying inside the other (``_overlap_ends``). The circles about open ends cut
the paths exactly (``circle_crossings``: a quadratic per segment), with no polygon of their
own.
"""
import math

import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.offsets.pieces import offset_point

MAX_CHUNK_PAIRS = 20_000_000  # bounding-box pairs the intersection search may examine
COLLINEAR = 1e-12  # relative: parallel segments this near one line overlap (``_overlap_ends``)
SIMPLE_TURN = 0.9 * math.pi  # a stretch of one path turning less than this (rounding margin) is simple


def _chunks(paths, size):
    """Per chunk of ``size`` consecutive segments: path id, first segment, last+1, bbox."""
    rows = []
    for k, p in enumerate(paths):
        m = len(p.V) - 1
        if m < 1:
            continue
        first = np.arange(0, m, size)
        last = np.minimum(first + size, m)
        # a chunk's vertices are first..last: reduce over [first, last + 1)
        box = [f.reduceat(p.V[:, c], first)[:len(first)] for c in (0, 1) for f in (np.minimum, np.maximum)]
        ends = [f(b, p.V[last, c]) for b, c, f in zip(box, (0, 0, 1, 1), (np.minimum, np.maximum) * 2)]
        rows.append(np.column_stack([np.full(len(first), k), first, last] + ends))
    return np.vstack(rows).astype(float) if rows else np.zeros((0, 7))


def _overlapping_chunks(ch):
    """Index pairs (i <= j) of chunks whose bounding boxes overlap: sweep and prune along x
    (chunks sorted by xmin; the candidates of a chunk start before its xmax), then y."""
    eps = 1e-12 * (1 + np.abs(ch[:, 3:]).max())
    order = np.argsort(ch[:, 3], kind="stable")
    xmin, xmax = ch[order, 3], ch[order, 4]
    hi = np.searchsorted(xmin, xmax + eps, side="right")
    lo = np.arange(len(order))
    counts = hi - lo  # candidates k in [lo, hi): itself and the later-starting ones
    budget.require_at_most(int(counts.sum()), MAX_CHUNK_PAIRS,
                           "candidate pairs of offset polyline chunks (the raw offsets overlap "
                           "almost everywhere)")
    a = np.repeat(lo, counts)
    b = a + (np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts))
    I, J = order[a], order[b]
    keep = (ch[I, 5] <= ch[J, 6] + eps) & (ch[J, 5] <= ch[I, 6] + eps)
    I, J = I[keep], J[keep]
    return np.minimum(I, J), np.maximum(I, J)


def _turning(path, scale):
    """Cumulative absolute turning angle of a path at its vertices (0 at the first; a vertex next
    to a zero-length segment turns by pi, as far as this bound is concerned), on coordinates
    divided by ``scale`` (no overflow)."""
    d = np.diff(path.V / scale, axis=0)
    cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    dot = np.einsum("ij,ij->i", d[:-1], d[1:])
    turn = np.where((cross == 0) & (dot <= 0), math.pi, np.abs(np.arctan2(cross, dot)))
    return np.concatenate([[0.0], np.cumsum(turn), [0.0]])[:len(path.V)]


def is_simple_open(path):
    """Whether an open path turns by less than ``SIMPLE_TURN`` in all, so that it cannot cross
    itself (see ``_drop_simple_runs``)."""
    return not path.closed and len(path.V) >= 2 and \
        float(_turning(path, _power_of_two_scale([path]))[len(path.V) - 2]) < SIMPLE_TURN


def _drop_simple_runs(paths, ch, I, J):
    """The chunk pairs without those of one path whose stretch from the first chunk to the
    second turns by less than ``pi`` in all (``SIMPLE_TURN``): a polyline turning by less
    than ``pi`` does not cross itself (a self-crossing closes a loop, which turns by ``2 pi``,
    at most ``pi`` of that at the crossing), so its segments need no comparing."""
    same = ch[I, 0] == ch[J, 0]
    if not same.any():
        return I, J
    scale = _power_of_two_scale(paths)
    cum = {int(k): _turning(paths[int(k)], scale) for k in np.unique(ch[I[same], 0])}
    lo = np.minimum(ch[I, 1], ch[J, 1]).astype(int)  # the earlier chunk's first segment
    hi = np.maximum(ch[I, 2], ch[J, 2]).astype(int)  # the later chunk's end vertex
    turn = np.full(len(I), np.inf)
    for k, c in cum.items():
        sel = np.nonzero(same & (ch[I, 0] == k))[0]
        turn[sel] = c[hi[sel] - 1] - c[lo[sel]]  # at the inner vertices lo + 1 .. hi - 1
    keep = ~(same & (turn < SIMPLE_TURN))
    return I[keep], J[keep]


def segment_intersections(paths, size=4, live=None):
    """All crossings ``(k1, i1, a1, k2, i2, a2)`` of segments of the paths (``a``: fraction along
    the segment, in [0, 1)); neighbouring segments of one path are not compared. With ``live``,
    only the crossings on at least one of the first ``live`` paths are sought."""
    ch = _chunks(paths, size)
    if len(ch) == 0:
        return []
    I, J = _overlapping_chunks(ch)
    if live is not None:
        mine = np.minimum(ch[I, 0], ch[J, 0]) < live
        I, J = I[mine], J[mine]
    I, J = _drop_simple_runs(paths, ch, I, J)
    # all segment pairs of the overlapping chunk pairs at once: (pairs, size, size) grids
    off = np.arange(size)
    ia = (ch[I, 1].astype(int)[:, None, None] + off[None, :, None]) + 0 * off[None, None, :]
    ib = (ch[J, 1].astype(int)[:, None, None] + off[None, None, :]) + 0 * off[None, :, None]
    valid = (ia < ch[I, 2].astype(int)[:, None, None]) & (ib < ch[J, 2].astype(int)[:, None, None])
    valid &= ~((I == J)[:, None, None] & (ib <= ia))
    ka = np.broadcast_to(ch[I, 0].astype(int)[:, None, None], ia.shape)[valid]
    kb = np.broadcast_to(ch[J, 0].astype(int)[:, None, None], ib.shape)[valid]
    ia, ib = ia[valid], ib[valid]
    # neighbouring segments of the same path share a vertex: skip them
    same = ka == kb
    m_of = np.array([len(p.V) - 1 for p in paths])
    closed = np.array([p.closed for p in paths])
    gap = np.abs(ia - ib)
    neighbour = same & ((gap <= 1) | (closed[ka] & (gap == m_of[ka] - 1)))
    ka, ia, kb, ib = ka[~neighbour], ia[~neighbour], kb[~neighbour], ib[~neighbour]
    out = []
    scale = _power_of_two_scale(paths)  # crossings are scale-invariant: no overflow at d = 1e300
    V = [p.V / scale for p in paths]
    code = ka * len(paths) + kb
    for c in np.unique(code):
        budget.check("intersecting the raw offsets")
        kk = (int(c) // len(paths), int(c) % len(paths))
        sel = code == c
        A0, A1 = V[kk[0]][ia[sel]], V[kk[0]][ia[sel] + 1]
        B0, B1 = V[kk[1]][ib[sel]], V[kk[1]][ib[sel] + 1]
        r, s_, qp = A1 - A0, B1 - B0, B0 - A0
        den = r[:, 0] * s_[:, 1] - r[:, 1] * s_[:, 0]
        ok = np.abs(den) > 1e-300
        den_safe = np.where(ok, den, 1.0)
        alpha = (qp[:, 0] * s_[:, 1] - qp[:, 1] * s_[:, 0]) / den_safe
        beta = (qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0]) / den_safe
        hit = ok & (alpha >= 0) & (alpha < 1) & (beta >= 0) & (beta < 1)
        for n in np.nonzero(hit)[0]:
            out.append((int(kk[0]), int(ia[sel][n]), float(alpha[n]),
                        int(kk[1]), int(ib[sel][n]), float(beta[n])))
        out += _overlap_ends(kk, ia[sel], ib[sel], A0, r, B0, s_, den, m_of, closed)
    return list(dict.fromkeys(out))  # an overlap's vertex is found from both segments at it


def _overlap_ends(kk, ia, ib, A0, r, B0, s, den, m_of, closed):
    """Cuts where two collinear segments overlap: each end vertex of one lying strictly inside the
    other, ``A0 + alpha r`` with ``alpha = (V - A0) . r / r . r`` in (0, 1), as crossings ``(k1, i1,
    a1, k2, i2, a2)`` at that vertex (position ``i + 0`` on its own path; the end of an open path
    is no cut). Parallel segments never cross, so the raw offsets of two components that share an
    edge (they coincide there) would otherwise meet without a cut: a piece running from inside the
    near set onto the shared offset would be kept or dropped whole. Collinear means parallel and
    both ends of each on the line of the other to ``COLLINEAR`` of the (scaled) coordinates."""
    rr, ss = np.einsum("kd,kd->k", r, r), np.einsum("kd,kd->k", s, s)
    parallel = (np.abs(den) <= COLLINEAR * np.sqrt(rr * ss)) & (rr > 0) & (ss > 0)
    if not parallel.any():
        return []
    scale = 1.0 + np.abs(A0).max(axis=1) + np.abs(B0).max(axis=1)

    def off(P, O, d, dd):  # distances of the points P from the lines O + t d
        return np.abs((P - O)[:, 0] * d[:, 1] - (P - O)[:, 1] * d[:, 0]) / np.sqrt(np.maximum(dd, 1e-300))
    line = parallel & (off(B0, A0, r, rr) <= COLLINEAR * scale) & (off(B0 + s, A0, r, rr) <= COLLINEAR * scale)
    ka, kb = int(kk[0]), int(kk[1])

    def vertex(k, v):  # vertex v of path k as a position: a closed path's last is its first
        return v if v < m_of[k] else (0 if closed[k] else None)
    out = []
    for n in np.nonzero(line)[0]:
        i, j = int(ia[n]), int(ib[n])
        for end in (0, 1):  # B's end vertices inside A's segment
            a, vb = float((B0[n] + end * s[n] - A0[n]) @ r[n] / rr[n]), vertex(kb, j + end)
            if vb is not None and 0.0 < a < 1.0:
                out.append((ka, i, a, kb, vb, 0.0))
        for end in (0, 1):  # A's inside B's
            b, va = float((A0[n] + end * r[n] - B0[n]) @ s[n] / ss[n]), vertex(ka, i + end)
            if va is not None and 0.0 < b < 1.0:
                out.append((ka, va, 0.0, kb, j, b))
    return out


def _power_of_two_scale(paths, reach=0.0):
    """A power of two near the largest coordinate of the paths, or ``reach`` if larger (dividing
    by it is exact)."""
    top = max([float(np.abs(p.V).max()) for p in paths if len(p.V)] + [reach])
    return 2.0 ** math.frexp(top)[1] if top > 0 and math.isfinite(top) else 1.0


def _refine_crossing(pa, i, a, pb, j, b, distance):
    """Newton on ``O_a(t1) - O_b(t2) = 0`` when both segments lie on piece offsets."""
    X0 = pa.V[i] + a * (pa.V[i + 1] - pa.V[i])
    ra, rb = pa.runs[pa.seg_run[i]], pb.runs[pb.seg_run[j]]
    if ra[0] != "piece" or rb[0] != "piece":
        return X0
    ta, tb = pa.seg_t[i], pb.seg_t[j]
    if not (np.all(np.isfinite(ta)) and np.all(np.isfinite(tb))):
        return X0
    t1 = ta[0] + a * (ta[1] - ta[0])
    t2 = tb[0] + b * (tb[1] - tb[0])
    lo1, hi1 = sorted(ta)
    lo2, hi2 = sorted(tb)
    w1, w2 = hi1 - lo1, hi2 - lo2
    for _ in range(8):
        O1, V1 = offset_point(ra[1], t1, ra[2], distance)
        O2, V2 = offset_point(rb[1], t2, rb[2], distance)
        J = np.column_stack([V1, -V2])
        det = np.linalg.det(J)
        if abs(det) < 1e-300:
            return X0
        step = np.linalg.solve(J, O2 - O1)
        t1, t2 = t1 + step[0], t2 + step[1]
        if not (lo1 - w1 <= t1 <= hi1 + w1 and lo2 - w2 <= t2 <= hi2 + w2):
            return X0
    O1, _ = offset_point(ra[1], t1, ra[2], distance)
    O2, _ = offset_point(rb[1], t2, rb[2], distance)
    if np.linalg.norm(O1 - O2) > 1e-9 * (1 + np.abs(O1).max()) or \
            np.linalg.norm(O1 - X0) > 10 * np.linalg.norm(pa.V[i + 1] - pa.V[i]):
        return X0
    return 0.5 * (O1 + O2)


def circle_crossings(paths, circles):
    """Crossings ``(k, i, a)`` of the segments of the paths with the circles (``centre``,
    ``radius``): on segment ``A + a r`` the roots in ``[0, 1)`` of ``|A - c + a r|^2 = R^2``, a
    quadratic ``r.r a^2 + 2 r.(A - c) a + |A - c|^2 - R^2`` solved without cancellation (the
    root of larger size from the sign of the middle coefficient, the other as the product over
    it), on coordinates divided by a power of two (exact; no overflow). A tangent segment
    (no real root) touches and does not cut."""
    out = []
    if not circles:
        return out
    scale = _power_of_two_scale(paths, max(float(np.abs(c.centre).max()) + c.radius for c in circles))
    C = np.array([c.centre for c in circles]) / scale
    R = np.array([c.radius for c in circles]) / scale
    for k, path in enumerate(paths):
        budget.check("cutting the raw offsets by the end circles")
        V = path.V / scale
        if len(V) < 2:
            continue
        A, r = V[:-1, None, :] - C[None], (V[1:] - V[:-1])[:, None, :]
        a = np.einsum("sd,sd->s", r[:, 0], r[:, 0])[:, None]
        b = 2.0 * np.einsum("scd,scd->sc", np.broadcast_to(r, A.shape), A)
        c = np.einsum("scd,scd->sc", A, A) - R[None] ** 2
        disc = b * b - 4.0 * a * c
        ok = (disc > 0) & (a > 0)
        root = np.sqrt(np.where(ok, disc, 0.0))
        big = -0.5 * (b + np.where(b >= 0, root, -root))
        with np.errstate(divide="ignore", invalid="ignore"):
            pair = np.stack([big / a, c / big])
        hit = ok[None] & np.isfinite(pair) & (pair >= 0) & (pair < 1)
        for n, i, _c in zip(*np.nonzero(hit)):
            out.append((k, int(i), float(pair[n, i, _c])))
    return out


def crossing_cuts(paths, distance, circles=(), live=None):
    """Per path, the sorted cuts ``(position, node id, point)`` at all crossings of the paths
    and with the ``circles`` (position = segment index + fraction along it); node ids number
    the crossings. With ``live``, only the first ``live`` paths are cut by the circles, and
    crossings of two later paths are not sought (those only cut, they are never kept)."""
    crossings = segment_intersections(paths, live=live)
    cuts = [[] for _ in paths]
    for node, (k1, i, a, k2, j, b) in enumerate(crossings):
        X = _refine_crossing(paths[k1], i, a, paths[k2], j, b, distance)
        cuts[k1].append((i + a, node, X))
        cuts[k2].append((j + b, node, X))
    cut_paths = paths if live is None else paths[:live]
    for node, (k, i, a) in enumerate(circle_crossings(cut_paths, circles), start=len(crossings)):
        V = paths[k].V
        cuts[k].append((i + a, node, V[i] + a * (V[i + 1] - V[i])))
    for c in cuts:
        c.sort(key=lambda e: e[0])
    return cuts
