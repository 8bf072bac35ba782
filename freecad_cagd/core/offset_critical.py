"""Critical distances of a curve's offsets: where the d-offset stops being a faithful copy.

For a side ``s`` (+1 left, -1 right) of a curve with signed curvature ``k``:

* **cusp distance** ``min 1 / (s k)`` over the points with ``s k > 0``: the smallest
  radius of curvature on that side. For ``d`` beyond it ``O' = P'(1 - s d k)``
  vanishes twice and the offset grows two cusps and a swallowtail (for the
  parabola ``y = x^2`` on its concave side: ``1/2``, the notes' ``d > 1/2``).
* **collision distance** ``min |P(a) - P(b)| / 2`` over the *double normals* facing
  each other on that side: pairs with ``(P(b) - P(a)) . P'(a) = 0 = (P(b) - P(a)) . P'(b)``,
  ``s (P(b) - P(a)) . N(a) > 0`` and ``s (P(a) - P(b)) . N(b) > 0``. The offsets of the
  two parts first touch at the midpoint when ``d`` reaches half that width (the
  "bottleneck"; its centre is on the medial axis) - provided that the disc on that
  width is empty of other curve points (else other parts met earlier). Candidates are the cells of a
  grid of sample pairs where both functions change sign, refined by Newton; a pair
  on one chain must be joined by an arc longer than its width (the arc leaves and
  reaches the normal segment perpendicularly), which rules out the neighbouring
  samples of a polyline's kinks.
* **concave corners**: a corner of the input that turns towards side ``s`` gets
  trimmed at every ``d > 0``.

``first`` is the smallest of the cusp and collision distances: below it (and with
no concave corner) the trimmed offset equals the raw one.
"""
import math

import numpy as np

from .offset_curve import frame_quantities, maximise, sample_offset
from .offset_trim import CORNER_ANGLE, SIDES, _turn

GRID_POINTS = 700
MAX_NEWTON = 500
MAX_STALE = 40


def cusp_distance(chains, side, tol):
    """(smallest radius of curvature on ``side``, point) or (None, None) if the side never curves in."""
    best, where = 0.0, None
    for chain in chains:
        for piece in chain.pieces:
            s = sample_offset(piece, side, 0.0, tol)
            k = side * s.kappa
            i = int(np.argmax(k))
            if k[i] <= best:
                continue
            lo, hi = s.t[max(i - 1, 0)], s.t[min(i + 1, len(s.t) - 1)]
            t, kmax = maximise(lambda u: side * piece.curvature(u), lo, hi)
            if kmax < k[i]:
                t, kmax = s.t[i], k[i]
            if kmax > best:
                best, where = kmax, piece.point(t)
    if best <= 0.0:
        return None, None
    return 1.0 / best, where


def _grid(chains, tol):
    """About GRID_POINTS samples spread by arc length over all chains: arrays of
    (piece index, parameter), chain ids, points and unit tangents."""
    pieces, rows = [], []
    lengths = []
    for c, ch in enumerate(chains):
        for p in ch.pieces:
            s = sample_offset(p, 1, 0.0, tol)
            lengths.append((c, len(pieces), s))
            pieces.append(p)
    total = max(sum(float(np.hypot(*np.diff(s.P, axis=0).T).sum()) for _, _, s in lengths), 1e-300)
    step = total / GRID_POINTS
    run = 0.0
    chain_length = {}
    for n_piece, (c, k, s) in enumerate(lengths):
        cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(s.P, axis=0).T))])
        n = max(2, int(round(cum[-1] / step)) + 1)
        shared = n_piece > 0 and lengths[n_piece - 1][0] == c  # its start = the last piece's end
        if not shared:
            run += 0.0 if not rows else 10.0 * total  # chains far apart along the "arc"
        arcs = np.linspace(0.0, cum[-1], n)
        for a, t in zip(arcs, np.interp(arcs, cum, s.t)):
            if shared and a == 0.0:
                continue
            rows.append((c, k, t, run + a))
        run += cum[-1]
        chain_length[c] = chain_length.get(c, 0.0) + cum[-1]
    chain_ids = np.array([r[0] for r in rows])
    ids = np.array([r[1] for r in rows])
    ts = np.array([r[2] for r in rows])
    arc = np.array([r[3] for r in rows])
    # the length of a closed chain, for the way round its seam (0 for open chains)
    loop = np.array([chain_length[c] if chains[c].closed else 0.0 for c in chain_ids])
    P = np.empty((len(rows), 2))
    T = np.empty((len(rows), 2))
    bounds = np.searchsorted(ids, np.arange(len(pieces) + 1))  # rows come piece by piece
    for k, p in enumerate(pieces):
        sel = slice(bounds[k], bounds[k + 1])
        if bounds[k] == bounds[k + 1]:
            continue
        Pk, D1, _ = p.frames(ts[sel])
        P[sel] = Pk
        T[sel] = D1 / np.hypot(*D1.T)[:, None]
    return pieces, ids, ts, chain_ids, arc, loop, P, T


def _newton_double_normal(pa, a, pb, b):
    for _ in range(12):
        P, P1, P2 = pa.derivs(a)
        Q, Q1, Q2 = pb.derivs(b)
        D = Q - P
        F = np.array([D @ P1, D @ Q1])
        J = np.array([[-P1 @ P1 + D @ P2, Q1 @ P1], [-P1 @ Q1, Q1 @ Q1 + D @ Q2]])
        try:
            step = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            return None
        a, b = a + step[0], b + step[1]
        if not (pa.domain[0] <= a <= pa.domain[1] and pb.domain[0] <= b <= pb.domain[1]):
            return None
        if np.abs(step).max() <= 1e-14 * (1 + abs(a) + abs(b)):
            break
    P, P1, _ = pa.derivs(a)
    Q, Q1, _ = pb.derivs(b)
    D = Q - P
    scale = np.linalg.norm(D) * max(np.linalg.norm(P1), np.linalg.norm(Q1))
    if abs(D @ P1) > 1e-8 * scale or abs(D @ Q1) > 1e-8 * scale:
        return None  # not converged: no double normal in this cell
    return a, b


def collision_distance(chains, side, tol):
    """(half the narrowest facing double-normal width on ``side``, (P, Q)) or (None, None)."""
    pieces, ids, ts, chain_ids, arc, loop, P, T = _grid(chains, tol)
    dense = np.vstack([sample_offset(p, 1, 0.0, tol).P for p in pieces])
    D = P[None, :, :] - P[:, None, :]                     # D[i, j] = P_j - P_i
    g1 = np.einsum("ijk,ik->ij", D, T)
    g2 = np.einsum("ijk,jk->ij", D, T)
    step_ok = chain_ids[:-1] == chain_ids[1:]

    def changes(g):
        c = np.stack([g[:-1, :-1], g[1:, :-1], g[:-1, 1:], g[1:, 1:]])
        return (c.min(axis=0) <= 0) & (c.max(axis=0) >= 0)
    cells = changes(g1) & changes(g2) & step_ok[:, None] & step_ok[None, :]
    cells &= np.triu(np.ones_like(cells, dtype=bool), k=2)
    size = float(np.ptp(P, axis=0).max()) or 1.0
    best, pair = math.inf, None
    I, J = np.nonzero(cells)
    # facing each other on this side (sampled normals N = (-T_y, T_x)) before any Newton
    Dij = P[J] - P[I]
    face_i = side * (Dij[:, 1] * T[I, 0] - Dij[:, 0] * T[I, 1]) > 0
    face_j = side * (Dij[:, 0] * T[J, 1] - Dij[:, 1] * T[J, 0]) > 0
    I, J = I[face_i & face_j], J[face_i & face_j]
    approx = np.hypot(*(P[J] - P[I]).T)
    spacing = float(np.hypot(*np.diff(P, axis=0).T).max()) if len(P) > 1 else 0.0
    # narrowest first; stop when no cell can beat the best, after MAX_STALE cells without
    # improvement or MAX_NEWTON cells (a circle has a whole family of double normals)
    stale = 0  # valid candidates since the last real improvement (a family of double normals)
    for n in np.argsort(approx)[:MAX_NEWTON]:
        i, j = I[n], J[n]
        if approx[n] / 2 > best + 2 * spacing or stale > MAX_STALE:
            break
        pa, pb = pieces[ids[i]], pieces[ids[j]]
        sol = None
        if ids[i] == ids[i + 1] and ids[j] == ids[j + 1]:
            sol = _newton_double_normal(pa, 0.5 * (ts[i] + ts[i + 1]), pb, 0.5 * (ts[j] + ts[j + 1]))
        if sol is None:  # across pieces (polylines) or a family (parallel lines): the best
            a, b = min(((a, b) for a in (i, i + 1) for b in (j, j + 1)),   # sample pair
                       key=lambda ab: abs(g1[ab]) + abs(g2[ab]))
            if max(abs(g1[a, b]), abs(g2[a, b])) > 2 * spacing:
                continue
            Pa, Pb, Ta, Tb = P[a], P[b], T[a], T[b]
        else:
            Pa, Ta, _ = pa.derivs(sol[0])
            Pb, Tb, _ = pb.derivs(sol[1])
        width = float(np.linalg.norm(Pb - Pa))
        along = abs(arc[j] - arc[i])
        if chain_ids[i] == chain_ids[j] and loop[i] > 0:
            along = min(along, loop[i] - along)
        if width <= 1e-9 * size or along <= width:
            continue  # a facing pair of one chain is joined by an arc longer than their distance
        Na = np.array([-Ta[1], Ta[0]])
        Nb = np.array([-Tb[1], Tb[0]])
        if side * (Pb - Pa) @ Na > 0 and side * (Pa - Pb) @ Nb > 0:
            # only a double normal whose ball is empty is where the offsets first meet
            centre = 0.5 * (Pa + Pb)
            margin = max(10 * tol, 1e-9 * size) if sol is not None else 2 * spacing  # grid pairs
            if np.hypot(*(dense - centre).T).min() < width / 2 - margin:
                continue
            stale = 0 if width / 2 < best - tol else stale + 1
            if width / 2 < best:
                best, pair = width / 2, (Pa, Pb)
    if pair is None:
        return None, None
    return best, pair


def concave_corners(chains, side, tol):
    """Corner points of the chains that turn towards ``side`` (trimmed at every d > 0)."""
    out = []
    for chain in chains:
        n = len(chain.pieces)
        for k in range(n if chain.closed else n - 1):
            a, b = chain.pieces[k], chain.pieces[(k + 1) % n]
            _, Da, _ = a.derivs(a.domain[1])
            _, Db, _ = b.derivs(b.domain[0])
            phi = _turn(Da / np.linalg.norm(Da), Db / np.linalg.norm(Db))
            if abs(phi) > CORNER_ANGLE and side * phi > 0:
                out.append(a.end())
    return out


def critical_distances(chains, side="both", tol=1e-7):
    """Per side, a dict: ``side``, ``cusp`` (+ ``cusp_at``), ``collision`` (+ ``collision_between``),
    ``concave_corners`` (points) and ``first`` = min(cusp, collision) (None = never)."""
    out = []
    for s in SIDES[side]:
        cusp, at = cusp_distance(chains, s, tol)
        coll, pair = collision_distance(chains, s, tol)
        corners = concave_corners(chains, s, tol)
        finite = [v for v in (cusp, coll) if v is not None]
        out.append({
            "side": "left" if s > 0 else "right",
            "cusp": cusp, "cusp_at": None if at is None else [float(v) for v in at],
            "collision": coll,
            "collision_between": None if pair is None else [[float(v) for v in p] for p in pair],
            "concave_corners": [[float(v) for v in c] for c in corners],
            "first": min(finite) if finite else None,
        })
    return out

