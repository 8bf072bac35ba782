"""Critical distances of a curve's offsets: where the d-offset stops being a faithful copy.

For a side ``s`` (+1 left, -1 right) of a curve with signed curvature ``k``:

* **cusp distance** ``min 1 / (s k)`` over the points with ``s k > 0``: the smallest
  radius of curvature on that side. For ``d`` beyond it ``O' = P'(1 - s d k)``
  vanishes twice and the offset grows two cusps and a swallowtail (for the
  parabola ``y = x^2`` on its concave side: ``1/2``, the notes' ``d > 1/2``).
* **collision distance** ``min |P(a) - P(b)| / 2`` over the *double normals* whose normal
  on that side at one end or the other points at the other end: pairs with
  ``(P(b) - P(a)) . P'(a) = 0 = (P(b) - P(a)) . P'(b)`` and ``s (P(b) - P(a)) . N(a) > 0`` or
  ``s (P(a) - P(b)) . N(b) > 0``. When ``d`` passes half that width, the raw offset
  ``P(a) + s d N(a)`` passes the midpoint and comes nearer than ``d`` to ``P(b)``, whichever
  way ``b``'s normal points (the offset of a hole's outline outwards meets the outer
  outline, whose own outward offset runs away: an annulus collides on both sides at half
  its width) - provided that the disc on that width is empty of other curve points (else
  other parts met earlier). Candidates are the cells of a grid of sample pairs where both
  functions change sign, refined by Newton; a pair on one chain must be joined by an arc
  longer than its width (the arc leaves and reaches the normal segment perpendicularly),
  which rules out the neighbouring samples of a polyline's kinks. An *end* ``E`` of an open
  chain has every direction for its normal (its offset is the circle about it): the pairs
  ``(E, P(b))`` with ``(P(b) - E) . P'(b) = 0`` and ``s (E - P(b)) . N(b) > 0`` count too (an end
  pointing at the middle of another stretch, which no double normal sees). And the raw
  offset's own end ``E + s d N(E)`` comes nearer than ``d`` to the curve once ``d`` exceeds the
  radius of the largest empty disc tangent at ``E`` on that side (``_end_contacts``): there the
  contact distance is least at the end of its range, not where it is stationary.
* **concave corners**: a corner of the input that turns towards side ``s`` gets
  trimmed at every ``d > 0``.

``first`` is the smallest of the cusp and collision distances: below it (with no concave
corner, and for chains that neither cross each other nor themselves) the trimmed offset equals
the raw one. For ``d`` below every ``r(t)``, the radius of the largest empty disc tangent at
``P(t)`` on that side, the raw offset keeps its distance ``d``; the least ``r`` is either where it
is stationary in ``t`` (contacts opposite each other: a double normal; the contact an end, whose
normal runs through the foot: an end pair; or a radius of curvature) or at an open end of ``t``'s
range (an end contact).
"""
import math

import numpy as np

from freecad_cagd.core.offsets.normal_cells import sign_change_cells
from freecad_cagd.core.offsets.pieces import exact_arrays, frame_quantities, maximise, sample_offset
from freecad_cagd.core.geom2d import turn_angle
from freecad_cagd.core.offsets.raw import CORNER_ANGLE, SIDES

GRID_POINTS = 700
MIN_GRID_POINTS = 200
GRID_TURN = 0.01  # radians the tangent turns per grid step on average, down to MIN_GRID_POINTS
MAX_NEWTON = 500
MAX_STALE = 40
END_CANDIDATES = 4  # local minima of an end's contact radius refined (``_end_contacts``)
NEWTON_BLOCK = 32  # cells whose Newton iterations run together
BREAK_GAP = 1e-9  # share of a bracket's part kept from a break, where the curvature may jump
NEWTON_STOP = 1e-12  # relative parameter step at which a Newton iteration stops: its points are then
# at the rounding of the frames (a few 1e-16 of the coordinates, which reach 1e4 of the parameters;
# an interpolant of exact frames is within about 1e-12 of its size), far below the 1e-9 the critical
# distances are asked for; the reported points (and the distances from them) are then evaluated on
# the exact frames, those of both sides in one evaluation (``critical_distances``)


def cusp_distance(chains, side, tol):
    """(smallest radius of curvature on ``side``, point) or (None, None) if the side never
    curves in.

    A curvature ``k`` that bends a chain of length ``L`` by less than ``tol`` over its
    whole length (sagitta ``k L^2 / 8 <= tol``) does not count: the chain is straight
    within the tolerance there, and such ``k`` (radii of 1e10 on a model of size 100)
    is rounding in the straight spans of a B-spline, not a radius of the curve. Found on the
    pieces' frames, its value and point then on the exact frames (``_exact_cusp``)."""
    where = _cusp_candidate(chains, side, tol)
    return _exact_cusp(where, side, _exact_rows([where] if where else []))


def _cusp_candidate(chains, side, tol):
    """``(piece, t)`` of ``cusp_distance``'s largest curvature on ``side``, on the pieces' frames,
    or None."""
    best, where = 0.0, None
    for chain in chains:
        samples = [sample_offset(piece, side, 0.0, tol) for piece in chain.pieces]
        length = sum(float(np.linalg.norm(np.diff(s.P, axis=0), axis=1).sum()) for s in samples)
        found = (0.0, None)
        for piece, s in zip(chain.pieces, samples):
            k = side * s.kappa
            i = int(np.argmax(k))
            if k[i] <= max(best, found[0]) or k[i] * length ** 2 / 8.0 <= 0.5 * tol:
                continue  # (a sampled bend below half the tolerance: straight, see above)
            lo, hi = s.t[max(i - 1, 0)], s.t[min(i + 1, len(s.t) - 1)]
            t, kmax = max((maximise(lambda u: _side_curvatures(piece, side, u), a, b)
                           for a, b in _smooth_brackets(piece, lo, hi)), key=lambda tk: tk[1])
            if kmax < k[i]:
                t, kmax = s.t[i], k[i]
            if kmax > found[0]:
                found = (kmax, (piece, t))
        if found[0] > best and found[0] * length ** 2 / 8.0 > tol:
            best, where = found
    return where


def _exact_cusp(where, side, rows):
    """``(1 / k, P)`` of the cusp candidate ``where`` from its exact frames ``rows`` (``_exact_rows``),
    or ``(None, None)``."""
    if where is None:
        return None, None
    P, D1, D2 = rows
    k = side * frame_quantities(D1, D2)[2][0]
    return (1.0 / k, P[0]) if k > 0 else (None, None)


def _exact_rows(requests):
    """``P, P', P''`` (each (k, 2)) on the exact frames at the ``(piece, t)`` of ``requests``: one
    evaluation for all (``_frames_at``)."""
    pieces, slot = [], {}
    for piece, _t in requests:
        if id(piece) not in slot:
            slot[id(piece)] = len(pieces)
            pieces.append(piece)
    return _frames_at(pieces, np.array([slot[id(p)] for p, _t in requests], int),
                      np.array([t for _p, t in requests], float), exact=True)


def _side_curvatures(piece, side, ts):
    """``side`` times the signed curvatures of ``piece`` at ``ts`` (one batched evaluation)."""
    P, D1, D2 = piece.frames(ts)
    return side * frame_quantities(D1, D2)[2]


def _smooth_brackets(piece, lo, hi):
    """``[lo, hi]`` cut at the piece's breaks inside it, a part that ends on a break ending
    ``BREAK_GAP`` of its length short of it: the curvature may jump at a break (two patches
    meeting G1 or C2 only), so the largest value of the part before it may be the limit from
    the left, which the evaluation at the break itself (the next span's) does not give. A part
    starting on a break is evaluated there on its own side already."""
    breaks = set(piece.breaks)
    ends = [lo] + [b for b in piece.breaks if lo < b < hi] + [hi]
    return [(a, b - BREAK_GAP * (b - a) if b in breaks else b) for a, b in zip(ends[:-1], ends[1:])]


def _grid(chains, tol):
    """Grid points spread by arc length over all chains (lengths from the adaptive samples,
    ``sample_offset`` at ``d = 0``, whose chords are within ``tol / 4``): as many as the chains'
    total turning (``Samples.turning``) over ``GRID_TURN``, between ``MIN_GRID_POINTS`` and
    ``GRID_POINTS``; arrays of (piece index, parameter), chain ids, points and unit tangents.
    Whether a cell of the grid holds a sign change of the double-normal functions depends on
    how far the tangents turn across it, not on the tolerance the samples follow (a section of
    the hammer face, 2,270 samples at tolerance 2.6e-4, turns by 3.4 rad: 345 grid points)."""
    pieces, rows = [], []
    lengths = []
    for c, ch in enumerate(chains):
        for p in ch.pieces:
            s = sample_offset(p, 1, 0.0, tol)
            lengths.append((c, len(pieces), s))
            pieces.append(p)
    total = max(sum(float(np.hypot(*np.diff(s.P, axis=0).T).sum()) for _, _, s in lengths), 1e-300)
    turning = sum(s.turning() for _, _, s in lengths)
    count = min(GRID_POINTS, max(MIN_GRID_POINTS, int(math.ceil(turning / GRID_TURN)))) \
        if math.isfinite(turning) else GRID_POINTS  # (no turning to size it by: the largest grid)
    step = total / count
    run = 0.0
    chain_length = {}
    for n_piece, (c, k, s) in enumerate(lengths):
        cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(s.P, axis=0).T))])
        n = max(2, int(round(cum[-1] / step)) + 1)
        shared = n_piece > 0 and lengths[n_piece - 1][0] == c  # its start = the last piece's end
        if not shared:
            run += 0.0 if not rows else 10.0 * total  # chains far apart along the "arc"
        arcs = np.linspace(0.0, cum[-1], n)[1 if shared else 0:]
        rows.append((np.full(len(arcs), c), np.full(len(arcs), k), np.interp(arcs, cum, s.t), run + arcs))
        run += cum[-1]
        chain_length[c] = chain_length.get(c, 0.0) + cum[-1]
    chain_ids, ids, ts, arc = (np.concatenate(col) for col in zip(*rows))
    # the length of a closed chain, for the way round its seam (0 for open chains)
    loop = np.array([chain_length.get(c, 0.0) if ch.closed else 0.0 for c, ch in enumerate(chains)])[chain_ids]
    P = np.empty((len(ts), 2))
    T = np.empty((len(ts), 2))
    bounds = np.searchsorted(ids, np.arange(len(pieces) + 1))  # rows come piece by piece
    for k, p in enumerate(pieces):
        sel = slice(bounds[k], bounds[k + 1])
        if bounds[k] == bounds[k + 1]:
            continue
        Pk, D1, _ = p.frames(ts[sel])
        P[sel] = Pk
        T[sel] = D1 / np.hypot(*D1.T)[:, None]
    return pieces, ids, ts, chain_ids, arc, loop, P, T


def _frames_at(pieces, pid, t, exact=False):
    """``P, P', P''`` (each (k, 2)) of the pieces ``pid`` at the parameters ``t`` (one batch per
    piece; ``exact``: see ``Piece.frames``, pieces that share an exact evaluator together)."""
    if len(pid) and (pid == pid[0]).all():
        out = pieces[pid[0]].frame_array(t, exact)
    else:
        out = np.empty((len(t), 3, 2))
        ks = np.unique(pid)
        rows = [pid == k for k in ks]
        arrays = exact_arrays([pieces[k] for k in ks], [t[m] for m in rows]) if exact else \
            [pieces[k].frame_array(t[m]) for k, m in zip(ks, rows)]
        for m, arr in zip(rows, arrays):
            out[m] = arr
    return out[:, 0], out[:, 1], out[:, 2]


def _pair_frames(pieces, pid_a, a, pid_b, b, exact=False):
    """``_frames_at`` of both ends of pairs in one batch: ``((P, Q), (P', Q'), (P'', Q''))``."""
    n = len(a)
    return tuple((x[:n], x[n:]) for x in _frames_at(pieces, np.concatenate([pid_a, pid_b]),
                                                     np.concatenate([a, b]), exact))


def _dot(u, v):
    """Row-wise dot products of 2-D vectors on the last axis (any leading shapes that broadcast)."""
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1]


def _newton_double_normals(pieces, pid_a, a, pid_b, b):
    """Newton on ``F = ((Q - P) . P', (Q - P) . Q') = 0`` (``P = P(a)``, ``Q = Q(b)``) for many
    starting pairs at once (each stops on its own: converged, singular or left its domain).
    Returns ``ok`` and, at the solutions, ``a, b`` and ``P, P', Q, Q'`` (the pieces' frames:
    the reported pair is evaluated on the exact ones by ``critical_distances``)."""
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    dom_a = np.array([pieces[k].domain for k in pid_a]).reshape(-1, 2)
    dom_b = np.array([pieces[k].domain for k in pid_b]).reshape(-1, 2)
    ok = np.ones(len(a), dtype=bool)
    active = ok.copy()
    for _ in range(12):
        idx = np.nonzero(active)[0]
        if len(idx) == 0:
            break
        (P, Q), (P1, Q1), (P2, Q2) = _pair_frames(pieces, pid_a[idx], a[idx], pid_b[idx], b[idx])
        D = Q - P
        F0, F1 = _dot(D, P1), _dot(D, Q1)
        J00, J01 = -_dot(P1, P1) + _dot(D, P2), _dot(Q1, P1)
        J10, J11 = -_dot(P1, Q1), _dot(Q1, Q1) + _dot(D, Q2)
        det = J00 * J11 - J01 * J10
        singular = det == 0
        det = np.where(singular, 1.0, det)
        s0 = (J01 * F1 - J11 * F0) / det  # J (s0, s1) = -F by Cramer's rule
        s1 = (J10 * F0 - J00 * F1) / det
        a[idx] += s0
        b[idx] += s1
        outside = ((a[idx] < dom_a[idx, 0]) | (a[idx] > dom_a[idx, 1])
                   | (b[idx] < dom_b[idx, 0]) | (b[idx] > dom_b[idx, 1]))
        failed = singular | outside
        ok[idx[failed]] = False
        done = np.maximum(np.abs(s0), np.abs(s1)) <= NEWTON_STOP * (1 + np.abs(a[idx]) + np.abs(b[idx]))
        active[idx[failed | done]] = False
    P, P1, Q, Q1 = (np.full((len(a), 2), np.nan) for _ in range(4))
    idx = np.nonzero(ok)[0]  # still inside the domains
    (P[idx], Q[idx]), (P1[idx], Q1[idx]), _ = _pair_frames(pieces, pid_a[idx], a[idx], pid_b[idx], b[idx])
    D = Q[idx] - P[idx]
    scale = np.hypot(*D.T) * np.maximum(np.hypot(*P1[idx].T), np.hypot(*Q1[idx].T))
    ok[idx] = (np.abs(_dot(D, P1[idx])) <= 1e-8 * scale) & (np.abs(_dot(D, Q1[idx])) <= 1e-8 * scale)
    return ok, a, b, P, P1, Q, Q1  # not converged: no double normal in that cell


def _double_normal_cells(chains, tol):
    """The side-independent part of the collision search: the grid (``_grid``), the dense
    source samples and the cells ``(I, J)`` of the grid where both ``g1[i, j] = (P_j - P_i) . T_i``
    and ``g2[i, j] = (P_j - P_i) . T_j`` change sign (``normal_cells.sign_change_cells``: as
    ``g2 = -g1^T``, the cell ``(i, j)`` of ``g2`` changes sign exactly when the cell ``(j, i)`` of
    ``g1`` does), above the diagonal's neighbours, on chain steps."""
    grid = _grid(chains, tol)
    pieces, chain_ids, P, T = grid[0], grid[3], grid[6], grid[7]
    dense = np.vstack([sample_offset(p, 1, 0.0, tol).P for p in pieces])
    step_ok = chain_ids[:-1] == chain_ids[1:]
    I, J = sign_change_cells(P, T)
    keep = step_ok[I] & step_ok[J]
    return grid, dense, (I[keep], J[keep])


def _g1(P, T, a, b):
    """``g1[a, b] = (P_b - P_a) . T_a`` of one pair of grid rows."""
    return float((P[b] - P[a]) @ T[a])


def _exact_collision(where, side, tol, rows, found):
    """``(distance, (P, Q))`` of ``_collision_candidate``'s ``where`` from the exact frames ``rows``
    at its two points: half their distance for a pair, the contact radius of an end (its exact
    normal) for a contact; ``found`` where the exact contact leaves the tangent line's band."""
    P, D1, _ = rows
    if where[0] == "pair":
        return float(np.linalg.norm(P[1] - P[0])) / 2, (P[0], P[1])
    N = side * np.array([-D1[0, 1], D1[0, 0]]) / np.hypot(*D1[0])
    radius = float(_contact_radii(P[1], P[0], N, tol))
    return (radius, (P[0], P[1])) if math.isfinite(radius) else found


def _collision_candidate(chains, side, tol, cells=None):
    """The collision distance on the pieces' frames: ``(half the narrowest facing double-normal
    width on side or an end's contact radius (see the module docstring), (P, Q), slack,
    from_grid, where)``, ``(None, None, slack, False, None)`` if none. ``slack`` is how far the
    distance may lie above the true one by the search's own approximation: twice the grid
    spacing when a candidate was a grid pair not refined by Newton (across pieces, or a family
    of double normals), else 0; ``from_grid``: the distance is such a pair's (sampled, within
    ``slack``); ``where`` = ``("pair" or "contact", [(piece, t), (piece, t)])`` of the two points
    (an end first for a contact), which ``_exact_collision`` evaluates on the exact frames.
    ``cells``: ``_double_normal_cells(chains, tol)`` if already computed (for the other side)."""
    grid, dense, (I, J) = cells or _double_normal_cells(chains, tol)
    pieces, ids, ts, chain_ids, arc, loop, P, T = grid
    size = float(np.ptp(P, axis=0).max()) or 1.0
    best, pair, where = math.inf, None, None
    # one end's normal on this side pointing at the other (sampled N = (-T_y, T_x)) before any Newton
    Dij = P[J] - P[I]
    face_i = side * (Dij[:, 1] * T[I, 0] - Dij[:, 0] * T[I, 1]) > 0
    face_j = side * (Dij[:, 0] * T[J, 1] - Dij[:, 1] * T[J, 0]) > 0
    I, J = I[face_i | face_j], J[face_i | face_j]
    approx = np.hypot(*(P[J] - P[I]).T)
    steps = np.hypot(*np.diff(P, axis=0).T)[chain_ids[:-1] == chain_ids[1:]]  # within chains only
    spacing = float(steps.max()) if len(steps) else 0.0
    sampled = False  # whether a candidate was a grid pair (its width within 2 spacing)
    from_grid = False  # whether the best is one
    # narrowest first; stop when no cell can beat the best, after MAX_STALE cells without
    # improvement or MAX_NEWTON cells (a circle has a whole family of double normals)
    stale = 0  # valid candidates since the last real improvement (a family of double normals)
    order = np.argsort(approx)[:MAX_NEWTON]
    inside = (ids[I[order]] == ids[I[order] + 1]) & (ids[J[order]] == ids[J[order] + 1])
    solved = {}  # Newton from the cell centres, NEWTON_BLOCK cells of ``order`` at a time

    def newton(pos):
        if pos not in solved:
            block = np.arange(pos, min(pos + NEWTON_BLOCK, len(order)))
            block = block[inside[block]]
            i_, j_ = I[order[block]], J[order[block]]
            res = _newton_double_normals(pieces, ids[i_], 0.5 * (ts[i_] + ts[i_ + 1]),
                                         ids[j_], 0.5 * (ts[j_] + ts[j_ + 1]))
            for m, q in enumerate(block):
                solved[q] = (res[1][m], res[2][m], res[3][m], res[4][m], res[5][m], res[6][m]) \
                    if res[0][m] else None
        return solved[pos]
    for pos, n in enumerate(order):
        i, j = I[n], J[n]
        if approx[n] / 2 > best + 2 * spacing or stale > MAX_STALE:
            break
        sol = newton(pos) if inside[pos] else None
        if sol is None:  # across pieces (polylines) or a family (parallel lines): the best
            a, b = min(((a, b) for a in (i, i + 1) for b in (j, j + 1)),   # sample pair
                       key=lambda ab: abs(_g1(P, T, *ab)) + abs(_g1(P, T, *ab[::-1])))  # |g2[a, b]| = |g1[b, a]|
            if max(abs(_g1(P, T, a, b)), abs(_g1(P, T, b, a))) > 2 * spacing:
                continue
            sampled = True
            Pa, Pb, Ta, Tb = P[a], P[b], T[a], T[b]
            at = [(pieces[ids[a]], ts[a]), (pieces[ids[b]], ts[b])]
        else:
            Pa, Ta, Pb, Tb = sol[2:]
            at = [(pieces[ids[i]], sol[0]), (pieces[ids[j]], sol[1])]
        width = float(np.linalg.norm(Pb - Pa))
        along = abs(arc[j] - arc[i])
        if chain_ids[i] == chain_ids[j] and loop[i] > 0:
            along = min(along, loop[i] - along)
        if width <= 1e-9 * size or along <= width:
            continue  # a facing pair of one chain is joined by an arc longer than their distance
        Na = np.array([-Ta[1], Ta[0]])
        Nb = np.array([-Tb[1], Tb[0]])
        if side * (Pb - Pa) @ Na > 0 or side * (Pa - Pb) @ Nb > 0:
            if width / 2 >= best:  # no improvement, whether its disc is empty or not
                stale += 1
                continue
            margin = max(10 * tol, 1e-9 * size) if sol is not None else 2 * spacing  # grid pairs
            if not _empty_ball(dense, Pa, Pb, margin):
                continue
            stale = 0 if width / 2 < best - tol else stale + 1
            best, pair, from_grid, where = width / 2, (Pa, Pb), sol is None, ("pair", at)
    for E, Q, at in _end_pairs(chains, grid, side, size, best, spacing):
        if np.linalg.norm(Q - E) / 2 < best and _empty_ball(dense, E, Q, max(10 * tol, 1e-9 * size)):
            best, pair, from_grid, where = float(np.linalg.norm(Q - E)) / 2, (E, Q), False, ("pair", at)
    for radius, E, Y, at in _end_contacts(chains, grid, side, tol):
        if radius < best:
            best, pair, from_grid, where = radius, (E, Y), False, ("contact", at)
    slack = 2.0 * spacing if sampled else 0.0
    if pair is None:
        return None, None, slack, False, None
    return best, pair, slack, from_grid, where


def _end_contacts(chains, grid, side, tol):
    """``(r, E, Y, [(piece, t_E), (piece, t_Y)])`` for each end ``E`` of an open chain: ``r`` the radius of the largest disc
    tangent to the chain at ``E`` on ``side`` that holds no curve point, ``Y`` the point it
    touches. The circle tangent at ``E`` (unit normal ``N`` on that side) through a point ``Y``
    with ``h = (Y - E) . N > 0`` has radius ``f(Y) = |Y - E|^2 / (2 h)``; ``r = min f`` over the
    curves, leaving out the points with ``h <= tol``: within the tolerance of ``E``'s tangent line,
    which moving them by ``tol`` would reach (``r`` infinite), they fix no radius (a nearly straight
    chain's own points, kinked by 1e-6 rad, give radii of 1e11). The offset's end ``E + d N`` comes nearer than ``d`` to the curve once ``d > r``: a
    least distance that no double normal gives (at an end the contact distance need not be
    stationary). ``f`` at the grid points; from each of its ``END_CANDIDATES`` least local minima
    per end, Newton on ``g = 2 (D . Y') h - |D|^2 (Y' . N)`` (``D = Y - E``; ``f' = g / (2 h^2)``),
    ``g' = 2 (|Y'|^2 + D . Y'') h - |D|^2 (Y'' . N)``, all together, each kept within the two grid
    steps about its start (a minimum on another chain's end is its bracket's end); the least of
    that and the grid value. Near ``E`` along its own chain ``f`` tends to the radius of curvature
    there, which the cusp distance bounds already: the grid points within one step of ``E`` are
    left out (``g`` vanishes at ``E`` itself, where Newton from them would go)."""
    pieces, ids, ts, chain_ids, arc, loop, P, T = grid
    ends = []  # (grid row, (piece, t)) of each end of an open chain
    for c, chain in enumerate(chains):
        if not chain.closed:
            first, last = np.nonzero(chain_ids == c)[0][[0, -1]]  # the grid rows at its ends
            ends += [(first, (chain.pieces[0], chain.pieces[0].domain[0])),
                     (last, (chain.pieces[-1], chain.pieces[-1].domain[1]))]
    if not ends:
        return []
    rows_e = np.array([e for e, _ in ends])
    E_all = P[rows_e]  # (the grid's frames at the chains' ends: an interpolant is exact at its spans' ends)
    N_all = side * np.column_stack([-T[rows_e, 1], T[rows_e, 0]])
    f = _contact_radii(P[None, :, :], E_all[:, None, :], N_all[:, None, :], tol)  # (ends, grid)
    grid_row = np.arange(len(ts))
    f[np.abs(grid_row[None, :] - rows_e[:, None]) <= 1] = np.inf  # E itself (f = 0 / 0) and its
    # neighbours, whose brackets hold it
    inf_col = np.full((len(ends), 1), np.inf)
    low = np.isfinite(f) & (f <= np.hstack([inf_col, f[:, :-1]])) & (f <= np.hstack([f[:, 1:], inf_col]))
    ranked = np.argsort(np.where(low, f, np.inf), axis=1, kind="stable")[:, :END_CANDIDATES]
    e_of = np.repeat(np.arange(len(ends)), ranked.shape[1])
    j = ranked.reshape(-1)
    keep = low[e_of, j]
    if not keep.any():
        return []
    e_of, j = e_of[keep], j[keep]
    f_grid = f[e_of, j]
    E, N = E_all[e_of], N_all[e_of]
    lo, hi = np.maximum(j - 1, 0), np.minimum(j + 1, len(ts) - 1)
    lo, hi = np.where(ids[lo] == ids[j], lo, j), np.where(ids[hi] == ids[j], hi, j)
    a, b = ts[lo], ts[hi]
    u = ts[j].astype(float)
    for _ in range(8):
        Y, Y1, Y2 = _frames_at(pieces, ids[j], u)
        D = Y - E
        h, DD, DY1 = _dot(D, N), _dot(D, D), _dot(D, Y1)
        g = 2 * DY1 * h - DD * _dot(Y1, N)
        dg = 2 * (_dot(Y1, Y1) + _dot(D, Y2)) * h - DD * _dot(Y2, N)
        step = np.where(dg != 0, g / np.where(dg != 0, dg, 1.0), 0.0)
        new = np.clip(u - step, a, b)
        done = np.abs(new - u) <= NEWTON_STOP * (1 + np.abs(new))
        u = new
        if done.all():
            break
    Y = _frames_at(pieces, ids[j], u)[0]
    r = _contact_radii(Y, E, N, tol)
    better = r <= f_grid  # Newton that left the grid value for worse keeps the grid point
    u, Y, r = np.where(better, u, ts[j]), np.where(better[:, None], Y, P[j]), np.minimum(r, f_grid)
    best = [mine[np.argmin(r[mine])] for mine in (np.nonzero(e_of == k)[0] for k in range(len(ends))) if len(mine)]
    return [(float(r[m]), E[m], Y[m], [ends[e_of[m]][1], (pieces[ids[j[m]]], u[m])]) for m in best]


def _contact_radii(Y, E, N, tol):
    """``|Y - E|^2 / (2 h)``, ``h = (Y - E) . N``, for points ``Y``, ends ``E`` and normals ``N``
    that broadcast on their leading axes; ``inf`` where ``h <= tol``."""
    D = Y - E
    h = _dot(D, N)
    return np.where(h > tol, _dot(D, D) / (2.0 * np.where(h > tol, h, 1.0)), np.inf)


def _empty_ball(dense, A, B, margin):
    """Whether the disc on the diameter ``A B`` holds no source sample deeper than ``margin``:
    only then do the offsets first meet at its centre (else other parts met earlier)."""
    return np.hypot(*(dense - 0.5 * (A + B)).T).min() >= np.linalg.norm(B - A) / 2 - margin


def _end_pairs(chains, grid, side, size, best, spacing):
    """``(E, Q, [(piece, t_E), (piece, b)])`` for each end ``E`` of an open chain and each foot ``Q = P(b)`` of a normal through
    it, ``(Q - E) . P'(b) = 0``, whose normal on ``side`` points at ``E`` and which lies farther
    from ``E`` along its own chain than from it in the plane: sign changes of ``(P_j - E) . T_j``
    along the grid (only those whose sampled half-width could beat ``best``, facing ``E`` at a
    sample, and not the cells at ``E``'s own sample, where ``h`` vanishes at ``E``), refined together per piece by Newton on ``h(t) = (P(t) - E) . P'(t)``,
    ``h' = |P'|^2 + (P - E) . P''``, within the grid step (each foot until its own step is
    rounding)."""
    pieces, ids, ts, chain_ids, arc, loop, P, T = grid
    ends = [r for c, chain in enumerate(chains) if not chain.closed
            for r in (np.nonzero(chain_ids == c)[0][[0, -1]])]
    if not ends:
        return []
    ends = np.array(ends)
    N = np.column_stack([-T[:, 1], T[:, 0]])
    D = P[None, :, :] - P[ends][:, None, :]  # (ends, grid, 2): all ends at once
    h = _dot(D, T)
    facing = side * _dot(D, N) < 0
    width = np.hypot(D[..., 0], D[..., 1])
    along = np.where(chain_ids[None, :] == chain_ids[ends][:, None], np.abs(arc[None, :] - arc[ends][:, None]), np.inf)
    cell = np.arange(len(ts) - 1)
    own = (cell[None, :] >= ends[:, None] - 1) & (cell[None, :] <= ends[:, None])  # the cells at E itself:
    # h(E) = 0 there, its foot is E
    narrow = np.minimum(width[:, :-1], width[:, 1:])
    cand = (~own & (ids[:-1] == ids[1:]) & (np.sign(h[:, :-1]) * np.sign(h[:, 1:]) <= 0) & (facing[:, :-1] | facing[:, 1:])
            & (narrow / 2 < best + 2 * spacing) & (np.maximum(along[:, :-1], along[:, 1:]) > narrow))
    which, j = np.nonzero(cand)
    if not len(j):
        return []
    e_of = ends[which]
    E = P[e_of]
    lo, hi = ts[j], ts[j + 1]
    t = 0.5 * (lo + hi)
    active = np.ones(len(t), bool)  # a foot stops once its step (clipped to its cell) is rounding
    for _ in range(12):
        k = np.nonzero(active)[0]
        if not len(k):
            break
        Q, D1, D2 = _frames_at(pieces, ids[j[k]], t[k])
        dh = np.einsum("kd,kd->k", D1, D1) + np.einsum("kd,kd->k", Q - E[k], D2)
        step = np.einsum("kd,kd->k", Q - E[k], D1) / np.where(dh != 0, dh, np.inf)
        new = np.clip(t[k] - step, lo[k], hi[k])
        active[k[np.abs(new - t[k]) <= NEWTON_STOP * (1 + np.abs(new))]] = False
        t[k] = new
    Q, D1, _ = _frames_at(pieces, ids[j], t)
    width = np.hypot(*(Q - E).T)
    along = np.where(chain_ids[j] == chain_ids[e_of], np.abs(arc[j] - arc[e_of]), np.inf)
    N = np.column_stack([-D1[:, 1], D1[:, 0]])
    ok = ((width > 1e-9 * size) & (along > width) & (side * np.einsum("kd,kd->k", E - Q, N) > 0)
          & (np.abs(np.einsum("kd,kd->k", Q - E, D1)) <= 1e-8 * width * np.hypot(*D1.T)))
    return [(E[k], Q[k], [(pieces[ids[e_of[k]]], ts[e_of[k]]), (pieces[ids[j[k]]], t[k])]) for k in np.nonzero(ok)[0]]


def corner_turns(chains):
    """``(point, turning angle)`` of the corners of the chains (turn beyond ``CORNER_ANGLE``)."""
    out = []
    for chain in chains:
        n = len(chain.pieces)
        for k in range(n if chain.closed else n - 1):
            a, b = chain.pieces[k], chain.pieces[(k + 1) % n]
            _, Da, _ = a.derivs(a.domain[1])
            _, Db, _ = b.derivs(b.domain[0])
            phi = turn_angle(Da / np.linalg.norm(Da), Db / np.linalg.norm(Db))
            if abs(phi) > CORNER_ANGLE:
                out.append((a.end(), phi))
    return out


def concave_corners(chains, side, tol, turns=None):
    """Corner points of the chains that turn towards ``side`` (trimmed at every d > 0);
    ``turns``: ``corner_turns(chains)`` if already computed."""
    return [point for point, phi in (corner_turns(chains) if turns is None else turns) if side * phi > 0]


def critical_distances(chains, side="both", tol=1e-7):
    """Per side, a dict: ``side``, ``cusp`` (+ ``cusp_at``), ``collision`` (+ ``collision_between``),
    ``concave_corners`` (points), ``first`` = min(cusp, collision) (None = never) and
    ``first_slack`` (``_collision_candidate``'s slack; ``collision_sampled``: the collision distance is a
    grid pair's, within that slack)."""
    out = []
    cells, turns = _double_normal_cells(chains, tol), corner_turns(chains)
    found = [(s, _cusp_candidate(chains, s, tol), _collision_candidate(chains, s, tol, cells)) for s in SIDES[side]]
    requests = [r for _s, cusp_at, coll in found for r in ([cusp_at] if cusp_at else []) + (coll[4][1] if coll[4] else [])]
    P, D1, D2 = _exact_rows(requests)  # the reported points of both sides, exactly, in one evaluation
    start = 0
    for s, cusp_at, (coll, pair, slack, from_grid, where) in found:
        if cusp_at:
            cusp, at = _exact_cusp(cusp_at, s, (P[start:start + 1], D1[start:start + 1], D2[start:start + 1]))
            start += 1
        else:
            cusp, at = None, None
        if where:
            sl = slice(start, start + 2)
            coll, pair = _exact_collision(where, s, tol, (P[sl], D1[sl], D2[sl]), (coll, pair))
            start += 2
        else:
            coll, pair, from_grid = None, None, False
        corners = concave_corners(chains, s, tol, turns)
        finite = [v for v in (cusp, coll) if v is not None]
        out.append({
            "side": "left" if s > 0 else "right",
            "cusp": cusp, "cusp_at": None if at is None else [float(v) for v in at],
            "collision": coll,
            "collision_between": None if pair is None else [[float(v) for v in p] for p in pair],
            "concave_corners": [[float(v) for v in c] for c in corners],
            "first": min(finite) if finite else None,
            "first_slack": slack,
            "collision_sampled": from_grid,
        })
    return out

