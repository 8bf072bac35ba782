"""The regular (Morse) path of a patch section: levels away from every critical value.

The patch is cut into cells by its split lines; in each cell the section is a set of
disjoint smooth arcs between simple boundary crossings (Morse theory: a closed loop
would enclose an extremum of the height). The crossings are roots of univariate
polynomials ``F(x_k, t)``, ``F(s, y_l)``; each arc is traced from its crossing by a
predictor-corrector march (tangent ``(-F_t, F_s)``, Newton corrector along ``grad F``,
step halved when the angle or the correction is too large), vectorised with numpy
over all arcs of all planes at once, and ends at the nearest crossing of the cell
where it leaves. A consistency check (every crossing of a cell reached from exactly
its partner) sends doubtful cases to the exact path (``regular_sections`` returns
None for them).
"""
import numpy as np

from freecad_cagd.core.geom2d import segment_distances
from freecad_cagd.core.poly.dense import batch_real_roots
from freecad_cagd.core.sections.patch import newton_correction, powers

LAST_STEP = 1e-6  # a corrected point is accepted when its last Newton step was at most this (the
# error after a step is quadratic in it: ~1e-12 in the parameters), its tangent taken before the step


def _eval_rows(Fc, q, grad=True):
    """F, F_s, F_t for row-wise coefficient arrays ``Fc`` (k, P, Q) at points ``q`` (k, 2)."""
    S, dS = powers(q[:, 0], Fc.shape[1])
    T, dT = powers(q[:, 1], Fc.shape[2])
    FT = np.einsum("kpq,kq->kp", Fc, T)
    f = np.einsum("kp,kp->k", S, FT)
    if not grad:
        return f
    fs = np.einsum("kp,kp->k", dS, FT)
    ft = np.einsum("kp,kpq,kq->k", S, Fc, dT)
    return f, fs, ft


def _project(Fc, q, iterations=3):
    """Newton projection of ``q`` onto ``F = 0`` along the gradient (rows), and ``F, F_s, F_t``
    at the point the last step was taken from."""
    q = q.copy()
    for _ in range(iterations):
        values = _eval_rows(Fc, q)
        q -= newton_correction(*values)
    return q, values


class _Start:
    __slots__ = ("task", "cell", "crossing")

    def __init__(self, task, cell, crossing):
        self.task, self.cell, self.crossing = task, cell, crossing


def _all_crossings(tasks):
    """Crossings of F = 0 with the cell grids of all tasks (batched univariate roots).

    Per task: list of ((s, t), [cells]), or None when a grid segment lies in the curve
    or a crossing sits on a grid node (the exact path is needed then)."""
    rows, spans = [], []
    for geo, hf, d, xs, ys in tasks:
        lines = hf.line_cache(xs, ys)
        spans.append((len(rows), len(xs), len(ys)))
        rows.extend(n - d * w for n, w in zip(*lines))
    roots = [None] * len(rows)
    by_length = {}
    for i, row in enumerate(rows):
        by_length.setdefault(len(row), []).append(i)
    for idx in by_length.values():  # faces of different degrees: one batch per length
        for i, r in zip(idx, batch_real_roots(np.array([rows[i] for i in idx]))):
            roots[i] = r
    out = []
    for (geo, hf, d, xs, ys), (r0, nxl, nyl) in zip(tasks, spans):
        nx, ny = nxl - 1, nyl - 1
        cr = []
        for k in range(nxl + nyl):
            r = roots[r0 + k]
            if r is None:
                cr = None
                break
            if not r.size:
                continue
            vertical = k < nxl
            grid = ys if vertical else xs
            if np.min(np.abs(r[:, None] - np.asarray(grid)[None, :])) < 1e-12:
                cr = None
                break
            pos = np.searchsorted(grid, r) - 1
            for val, cell in zip(r.tolist(), pos.tolist()):
                if vertical:
                    cr.append(((xs[k], val), [(a, cell) for a in (k - 1, k) if 0 <= a < nx]))
                else:
                    l = k - nxl
                    cr.append(((val, ys[l]), [(cell, b) for b in (l - 1, l) if 0 <= b < ny]))
        out.append(cr)
    return out


def _near_targets(targets, a, b):
    """Per row, the smallest distance of ``targets`` (k, m, 2; NaN = none) to segment a-b."""
    ab = b - a
    L2 = np.einsum("kc,kc->k", ab, ab)
    w = np.einsum("kmc,kc->km", targets - a[:, None, :], ab) / np.where(L2 > 0, L2, 1.0)[:, None]
    w = np.clip(w, 0.0, 1.0)
    dist = np.linalg.norm(targets - (a[:, None, :] + w[..., None] * ab[:, None, :]), axis=2)
    return np.nanmin(np.where(np.isnan(dist), np.inf, dist), axis=1)


def _trace_batch(Fc, boxes, p0, inward, targets, hmax=0.15, max_iter=4000):
    """March arcs of F = 0 from ``p0`` (k, 2) into ``boxes`` (k, 4: s0, s1, t0, t1).

    ``targets`` (k, m, 2): the other crossings of each arc's cell (NaN padded); a step
    whose chord passes within a quarter step of one is retried shorter, so an arc
    that leaves the cell and comes back within one step is not stepped over.
    Returns (paths: list of (m, 2) arrays ending with the last inside point,
    exits (k, 2) first point outside, ok (k,) bool)."""
    K = p0.shape[0]
    pos = p0.copy()
    f, fs, ft = _eval_rows(Fc, pos)
    tau = np.stack([-ft, fs], axis=-1)
    tau /= np.linalg.norm(tau, axis=1)[:, None]
    tau[np.einsum("kc,kc->k", tau, inward) < 0] *= -1
    h = np.full(K, hmax * 0.3)
    active = np.ones(K, bool)
    ok = np.ones(K, bool)
    exits = np.zeros((K, 2))
    rows, points = [np.arange(K)], [p0.copy()]  # the accepted inside points, step by step
    cos_max = np.cos(0.12)
    for _ in range(max_iter):
        idx = np.nonzero(active)[0]
        if idx.size == 0:
            break
        sub = Fc[idx]
        pred = pos[idx] + h[idx, None] * tau[idx]
        q, (f, fs, ft) = _project(sub, pred, iterations=3)
        corr = np.linalg.norm(q - pred, axis=1)
        gn = np.hypot(fs, ft)  # at the point before the last Newton step: that step is |f| / gn
        tn = np.stack([-ft, fs], axis=-1) / np.where(gn > 0, gn, 1.0)[:, None]
        dots = np.einsum("kc,kc->k", tn, tau[idx])
        tn[dots < 0] *= -1
        dots = np.abs(dots)
        dist = np.linalg.norm(q - pos[idx], axis=1)
        good = ((np.abs(f) <= LAST_STEP * gn) & (gn > 0) & (dots >= cos_max) & (corr <= 0.08 * h[idx])
                & (dist > 0.3 * h[idx]) & (dist < 1.7 * h[idx]))
        near = _near_targets(targets[idx], pos[idx], q)
        b = boxes[idx]
        inside_q = (q[:, 0] >= b[:, 0]) & (q[:, 0] <= b[:, 1]) & (q[:, 1] >= b[:, 2]) & (q[:, 1] <= b[:, 3])
        good &= ~(inside_q & (near < 0.25 * dist))
        acc = idx[good]
        rej = idx[~good]
        h[rej] *= 0.5
        dead = rej[h[rej] < 1e-11]
        ok[dead] = False
        active[dead] = False
        if acc.size:
            qa = q[good]
            b = boxes[acc]
            outside = (qa[:, 0] < b[:, 0]) | (qa[:, 0] > b[:, 1]) | (qa[:, 1] < b[:, 2]) | (qa[:, 1] > b[:, 3])
            exits[acc[outside]] = qa[outside]
            active[acc[outside]] = False
            rows.append(acc[~outside])
            points.append(qa[~outside])
            pos[acc] = qa
            tau[acc] = tn[good]
            h[acc] = np.minimum(h[acc] * 1.5, hmax)
    ok[active] = False
    rows, points = np.concatenate(rows), np.vstack(points)
    order = np.argsort(rows, kind="stable")  # per arc, in the order of the steps
    return np.split(points[order], np.cumsum(np.bincount(rows, minlength=K))[:-1]), exits, ok


def regular_sections(tasks):
    """Sections at regular offsets for many (patch, plane) tasks at once.

    ``tasks``: list of (geometry: PatchGeometry, height: HeightFunction, d, xs, ys).
    Returns a list (one per task) of lists of param polylines (m, 2) (coarse), or None
    for a task that needs the exact path."""
    results = [[] for _ in tasks]
    failed = [False] * len(tasks)
    starts, rows, boxes, p0, inward, targets, candidates = [], [], [], [], [], [], []
    task_crossings = _all_crossings(tasks)
    for ti, (geo, hf, d, xs, ys) in enumerate(tasks):
        Fc = hf.N - d * hf.W
        cr = task_crossings[ti]
        if cr is None:
            failed[ti] = True
            continue
        for ci, (pt, cells) in enumerate(cr):
            for cell in cells:
                a, b = cell
                box = (xs[a], xs[a + 1], ys[b], ys[b + 1])
                if pt[0] == box[0]:
                    dirn = (1.0, 0.0)
                elif pt[0] == box[1]:
                    dirn = (-1.0, 0.0)
                elif pt[1] == box[2]:
                    dirn = (0.0, 1.0)
                else:
                    dirn = (0.0, -1.0)
                starts.append(_Start(ti, cell, ci))
                others = [cj for cj, (_q, cc) in enumerate(cr) if cj != ci and cell in cc]
                candidates.append(others)
                targets.append([cr[cj][0] for cj in others])
                rows.append(Fc)
                boxes.append(box)
                p0.append(pt)
                inward.append(dirn)
    if starts:
        P = max(r.shape[0] for r in rows)
        Q = max(r.shape[1] for r in rows)
        Fcs = np.zeros((len(rows), P, Q))  # zero-padded power forms (mixed degrees)
        for k, r in enumerate(rows):
            Fcs[k, :r.shape[0], :r.shape[1]] = r
        width = max(1, max(len(t) for t in targets))
        tarr = np.full((len(targets), width, 2), np.nan)
        for k, t in enumerate(targets):
            if t:
                tarr[k, :len(t)] = t
        paths, exits, ok = _trace_batch(Fcs, np.array(boxes, float), np.array(p0, float), np.array(inward),
                                        tarr)
        # the crossing each arc ends at: the one of its cell nearest its last step's chord
        last = np.array([p[-1] for p in paths])
        reach = segment_distances(tarr, last[:, None, :], exits[:, None, :])  # (k, width), NaN: padding
        reach = np.where(np.isnan(reach), np.inf, reach)
        nearest = np.argmin(reach, axis=1)
        gap = reach[np.arange(len(starts)), nearest]
        step = np.linalg.norm(exits - last, axis=1)
        partner = {}
        for k, st in enumerate(starts):
            if failed[st.task]:
                continue
            if not ok[k] or not candidates[k] or gap[k] > max(1e-6, 0.5 * step[k]):
                failed[st.task] = True
                continue
            partner[(st.task, st.cell, st.crossing)] = (candidates[k][nearest[k]], k)
        for (ti, cell, ci), (cj, k) in partner.items():
            if failed[ti]:
                continue
            back = partner.get((ti, cell, cj))
            if back is None or back[0] != ci:
                failed[ti] = True
                continue
            if ci < cj:
                end = np.array(task_crossings[ti][cj][0], float)
                results[ti].append(np.vstack([paths[k], end[None, :]]))
    return [None if failed[i] else results[i] for i in range(len(tasks))]
