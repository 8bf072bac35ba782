"""Section of Bezier patches by planes ``n . x = d``: the curve ``F = N - d W = 0`` on [0,1]^2.

``F(s, t) = n . (X, Y, Z)(s, t) - d W(s, t)`` is built exactly from the homogeneous
Bernstein coefficients of the patch (notes, section 4); its Bernstein coefficients
are ``W_ij (h_ij - d)`` with ``h_ij = n . P_ij``, so a patch whose control heights are
all strictly on one side of ``d`` is skipped (convex hull property).

Two paths, chosen per (patch, plane) with the critical values of the height
function (:mod:`freecad_cagd.core.sections.height`):

* *regular offsets* (``d`` farther than ``eps`` from every critical value): the
  patch is cut into cells by its split lines; in each cell the section is a set of
  disjoint smooth arcs between simple boundary crossings (Morse theory). The
  crossings are roots of univariate polynomials ``F(x_k, t)``, ``F(s, y_l)``; each
  arc is traced from its crossing by a predictor-corrector march (tangent
  ``(-F_t, F_s)``, Newton corrector along ``grad F``, step halved when the angle
  or the correction is too large), vectorised with numpy over all arcs of all
  planes at once, and ends at the nearest crossing of the cell where it leaves.
  A consistency check (every crossing of a cell reached from exactly its partner)
  sends doubtful cases to the exact path.
* *near-critical offsets* and degenerate patches: the exact topology engine
  :func:`freecad_cagd.core.topology.analyze` on ``F`` in the box [0,1]^2 (tangent
  points, saddles, tangencies with the edges), after dividing out the factors
  ``s``, ``1 - s``, ``t``, ``1 - t`` of an edge lying in the plane (that edge is
  then a section curve itself).

All output polylines are then densified: for each segment the midpoint is
projected onto ``F = 0`` and lifted; with 3-D sagitta ``e`` the segment is cut into
``ceil(sqrt(e / (0.15 tol)))`` parts (sagitta falls with the square of the length),
the new points again Newton-projected onto ``F = 0``. Output points therefore lie
on the surface (they are surface points) and on the plane up to rounding.
"""
from fractions import Fraction

import numpy as np

from freecad_cagd.core.poly.dense import batch_real_roots, eval2, power_rows
from freecad_cagd.core.sections.height import HeightFunction
from freecad_cagd.core.poly.basis import bernstein_to_power, bernstein_to_power_2d


class PatchGeometry:
    """Power-form coefficients of a patch, stacked [X, Y, Z, W] (4, p+1, q+1), from ``Pw``."""

    def __init__(self, Pw):
        from freecad_cagd.core.poly.dense import power_coefficients
        self.Pw = np.asarray(Pw, dtype=float)
        self.C = power_coefficients(np.moveaxis(self.Pw, -1, 0))
        self.degree = (self.Pw.shape[0] - 1, self.Pw.shape[1] - 1)

    def lift(self, uv):
        """3-D points of local parameters ``uv`` (k, 2)."""
        uv = np.asarray(uv, dtype=float).reshape(-1, 2)
        vals = np.stack([eval2(c, uv[:, 0], uv[:, 1]) for c in self.C], axis=-1)
        return vals[:, :3] / vals[:, 3:4]


# -- vectorised polynomial evaluation (one coefficient array per row) ------------------
def _powers(x, n):
    """x^0..x^(n-1) and their derivatives, rows (k, n)."""
    p = power_rows(x, n)
    dp = np.zeros((x.size, n))
    dp[:, 1:] = p[:, :-1] * np.arange(1, n)
    return p, dp


def _eval_rows(Fc, q, grad=True):
    """F, F_s, F_t for row-wise coefficient arrays ``Fc`` (k, P, Q) at points ``q`` (k, 2)."""
    S, dS = _powers(q[:, 0], Fc.shape[1])
    T, dT = _powers(q[:, 1], Fc.shape[2])
    FT = np.einsum("kpq,kq->kp", Fc, T)
    f = np.einsum("kp,kp->k", S, FT)
    if not grad:
        return f
    fs = np.einsum("kp,kp->k", dS, FT)
    ft = np.einsum("kp,kpq,kq->k", S, Fc, dT)
    return f, fs, ft


def _project(Fc, q, iterations=3):
    """Newton projection of ``q`` onto ``F = 0`` along the gradient (rows)."""
    q = q.copy()
    for _ in range(iterations):
        f, fs, ft = _eval_rows(Fc, q)
        g2 = fs * fs + ft * ft
        g2 = np.where(g2 > 1e-300, g2, np.inf)
        q -= np.stack([f * fs / g2, f * ft / g2], axis=-1)
    return q


# -- regular offsets: crossings and traced arcs ------------------------------------------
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
    paths = [[p0[k].copy()] for k in range(K)]
    cos_max = np.cos(0.12)
    for _ in range(max_iter):
        idx = np.nonzero(active)[0]
        if idx.size == 0:
            break
        sub = Fc[idx]
        pred = pos[idx] + h[idx, None] * tau[idx]
        q = _project(sub, pred, iterations=4)
        corr = np.linalg.norm(q - pred, axis=1)
        f, fs, ft = _eval_rows(sub, q)
        gn = np.hypot(fs, ft)
        tn = np.stack([-ft, fs], axis=-1) / np.where(gn > 0, gn, 1.0)[:, None]
        dots = np.einsum("kc,kc->k", tn, tau[idx])
        tn[dots < 0] *= -1
        dots = np.abs(dots)
        dist = np.linalg.norm(q - pos[idx], axis=1)
        good = ((np.abs(f) <= 1e-10 * gn) & (gn > 0) & (dots >= cos_max) & (corr <= 0.08 * h[idx])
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
            for j, k in enumerate(acc):
                if outside[j]:
                    exits[k] = qa[j]
                    active[k] = False
                else:
                    paths[k].append(qa[j].copy())
            pos[acc] = qa
            tau[acc] = tn[good]
            h[acc] = np.minimum(h[acc] * 1.5, hmax)
    ok[active] = False
    return [np.array(p) for p in paths], exits, ok


def _segment_distance(points, a, b):
    """Distances of ``points`` (m, 2) to the segment a-b."""
    ab = b - a
    L2 = float(ab @ ab)
    if L2 == 0.0:
        return np.linalg.norm(points - a, axis=1)
    w = np.clip((points - a) @ ab / L2, 0.0, 1.0)
    return np.linalg.norm(points - (a + w[:, None] * ab), axis=1)


def regular_sections(tasks):
    """Sections at regular offsets for many (patch, plane) tasks at once.

    ``tasks``: list of (geometry: PatchGeometry, height: HeightFunction, d, xs, ys).
    Returns a list (one per task) of lists of param polylines (m, 2) (coarse), or None
    for a task that needs the exact path."""
    results = [[] for _ in tasks]
    failed = [False] * len(tasks)
    starts, rows, boxes, p0, inward, targets = [], [], [], [], [], []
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
                targets.append([q for cj, (q, cc) in enumerate(cr) if cj != ci and cell in cc])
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
        partner = {}
        for k, st in enumerate(starts):
            if failed[st.task]:
                continue
            if not ok[k]:
                failed[st.task] = True
                continue
            cr = task_crossings[st.task]
            cands = [ci for ci, (_, cells) in enumerate(cr) if st.cell in cells and ci != st.crossing]
            if not cands:
                failed[st.task] = True
                continue
            last = paths[k][-1]
            dist = [_segment_distance(np.array([cr[ci][0]]), last, exits[k])[0] for ci in cands]
            j = int(np.argmin(dist))
            step = np.linalg.norm(exits[k] - last)
            if dist[j] > max(1e-6, 0.5 * step):
                failed[st.task] = True
                continue
            partner[(st.task, st.cell, st.crossing)] = (cands[j], k)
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


# -- densification -----------------------------------------------------------------------
def _ev_group(C, q, grad=True):
    """Values (and first partials) of stacked power forms ``C`` (c, P, Q) at points ``q``
    (k, 2): (k, c) arrays."""
    S, dS = _powers(q[:, 0], C.shape[1])
    T, dT = _powers(q[:, 1], C.shape[2])
    M = np.tensordot(S, C, axes=(1, 1))
    v = np.einsum("kcq,kq->kc", M, T)
    if not grad:
        return v
    Ms = np.tensordot(dS, C, axes=(1, 1))
    return v, np.einsum("kcq,kq->kc", Ms, T), np.einsum("kcq,kq->kc", M, dT)


def project_group(C5, d, q, iterations=3):
    """Newton projection of ``q`` onto ``F = N - d W = 0`` (``d`` per row) along grad F;
    ``C5`` stacks the power forms [X, Y, Z, W, N]."""
    q = q.copy()
    WN = C5[3:5]
    for _ in range(iterations):
        v, vs, vt = _ev_group(WN, q)
        f = v[:, 1] - d * v[:, 0]
        fs = vs[:, 1] - d * vs[:, 0]
        ft = vt[:, 1] - d * vt[:, 0]
        q -= newton_correction(f, fs, ft)
    return q


def newton_correction(f, fs, ft):
    """The Newton step onto ``F = 0`` along ``grad F`` from values ``f`` and partials ``fs``,
    ``ft`` (rows): ``f grad F / |grad F|^2`` (zero where the gradient vanishes)."""
    g2 = fs * fs + ft * ft
    g2 = np.where(g2 > 1e-300, g2, np.inf)
    return np.stack([f * fs / g2, f * ft / g2], axis=-1)


def _lift_group(C5, q):
    v = _ev_group(C5[:4], q, grad=False)
    return v[:, :3] / v[:, 3:4]


def _densify_group(polylines, ds, C5, tol):
    """:func:`densify` for polylines of one patch (``ds``: the offset of each)."""
    m = [len(pl) - 1 for pl in polylines]
    A = np.vstack([pl[:-1] for pl in polylines])
    B = np.vstack([pl[1:] for pl in polylines])
    d = np.repeat(np.asarray(ds, float), m)
    own = np.repeat(np.arange(len(polylines)), m)
    seglen = np.linalg.norm(B - A, axis=1)
    lin = 0.5 * (A + B)
    mid = project_group(C5, d, lin)
    mid = np.where((np.linalg.norm(mid - lin, axis=1) <= seglen)[:, None], mid, lin)
    A3, B3, M3 = _lift_group(C5, A), _lift_group(C5, B), _lift_group(C5, mid)
    sag = np.linalg.norm(M3 - 0.5 * (A3 + B3), axis=1)
    nsub = np.clip(np.ceil(np.sqrt(sag / (0.15 * tol))), 1, 4000).astype(int)
    reps = nsub - 1
    total = int(reps.sum())
    sidx = np.repeat(np.arange(A.shape[0]), reps)
    w = (np.arange(total) - np.repeat(np.cumsum(reps) - reps, reps) + 1) / np.repeat(nsub, reps)
    a, b, c = A[sidx], B[sidx], mid[sidx]
    guess = (((1 - w) * (1 - 2 * w))[:, None] * a + (4 * w * (1 - w))[:, None] * c
             + (w * (2 * w - 1))[:, None] * b)
    new = project_group(C5, d[sidx], guess, iterations=2)
    new = np.where((np.linalg.norm(new - guess, axis=1) <= seglen[sidx])[:, None], new, guess)
    new3 = _lift_group(C5, new)
    # each segment's start A (key = segment index) then its new points (index + w)
    key = np.concatenate([np.arange(A.shape[0], dtype=float), sidx + w])
    order = np.argsort(key, kind="stable")
    allp = np.vstack([A, new])[order]
    all3 = np.vstack([A3, new3])[order]
    allown = np.concatenate([own, own[sidx]])[order]
    bounds = np.searchsorted(allown, np.arange(len(polylines) + 1))
    last = np.cumsum(m) - 1
    return [(np.vstack([allp[bounds[i]:bounds[i + 1]], B[last[i]:last[i] + 1]]),
             np.vstack([all3[bounds[i]:bounds[i + 1]], B3[last[i]:last[i] + 1]]))
            for i in range(len(polylines))]


def densify(polylines, keys, ds, stacks, tol):
    """Dense polylines: per segment, sagitta-driven subdivision (see module notes).

    ``polylines``: list of (m, 2) local parameter arrays; ``keys``: the patch of each
    (a key of ``stacks``: its [X, Y, Z, W, N] power forms, (5, P, Q)); ``ds``: the offset
    of each. Returns a list of (uv (k, 2), xyz (k, 3)), in the order given."""
    out = [None] * len(polylines)
    groups = {}
    for i, (pl, key) in enumerate(zip(polylines, keys)):
        if len(pl) >= 2:
            groups.setdefault(key, []).append(i)
        else:
            out[i] = (pl, _lift_group(stacks[key], np.asarray(pl, float).reshape(-1, 2)))
    for key, idx in groups.items():
        res = _densify_group([polylines[i] for i in idx], [ds[i] for i in idx], stacks[key], tol)
        for i, r in zip(idx, res):
            out[i] = r
    return out


# -- exact path -----------------------------------------------------------------------
def exact_bernstein(hf, d):
    """Exact (Fraction) Bernstein coefficients ``n . Pw_ij[:3] - d w_ij`` of F (nested lists).

    Doubles are dyadic rationals, so this is F of the given data with no rounding;
    coefficients below 1e-13 of the largest control height are set to 0 (an edge
    lying in the plane up to rounding of a rotated normal is then recognised)."""
    nq = [Fraction(float(c)) for c in hf.normal]
    dq = Fraction(float(d))
    scale = max(float(np.max(np.abs(hf.Nb))), abs(d) * float(np.max(np.abs(hf.Wb))), 1e-300)
    out = []
    for i in range(hf.Pw.shape[0]):
        row = []
        for j in range(hf.Pw.shape[1]):
            w = hf.Pw[i, j]
            v = sum((nq[k] * Fraction(float(w[k])) for k in range(3)), Fraction(0)) - dq * Fraction(float(w[3]))
            row.append(Fraction(0) if abs(float(v)) <= 1e-13 * scale else v)
        out.append(row)
    return out


def _bern_edge_factor(Fb):
    """Divide out of F (exact Bernstein lists) the edges lying in the curve.

    ``F(s, 0) = 0`` iff its row ``b_i0`` vanishes; then ``F = t G`` with
    ``G_ij = b_i(j+1) q / (j+1)`` (degree q-1), and likewise for ``s``, ``1 - s``,
    ``1 - t``. Returns (edges subset of {"s0","s1","t0","t1"}, G)."""
    edges = []
    while True:
        p, q = len(Fb) - 1, len(Fb[0]) - 1
        if all(v == 0 for row in Fb for v in row):
            return edges, Fb
        if p > 0 and all(v == 0 for v in Fb[0]):
            Fb = [[Fraction(p, i + 1) * v for v in Fb[i + 1]] for i in range(p)]
            edges.append("s0")
        elif p > 0 and all(v == 0 for v in Fb[p]):
            Fb = [[Fraction(p, p - i) * v for v in Fb[i]] for i in range(p)]
            edges.append("s1")
        elif q > 0 and all(row[0] == 0 for row in Fb):
            Fb = [[Fraction(q, j + 1) * row[j + 1] for j in range(q)] for row in Fb]
            edges.append("t0")
        elif q > 0 and all(row[q] == 0 for row in Fb):
            Fb = [[Fraction(q, q - j) * row[j] for j in range(q)] for row in Fb]
            edges.append("t1")
        else:
            return edges, Fb


_EDGE_LINES = {"s0": ((0.0, 0.0), (0.0, 1.0)), "s1": ((1.0, 0.0), (1.0, 1.0)),
               "t0": ((0.0, 0.0), (1.0, 0.0)), "t1": ((0.0, 1.0), (1.0, 1.0))}


def _boundary_touches(Fb):
    """Points of the square's boundary where F = 0 without crossing: corners with a zero
    corner coefficient, and double roots of the four edge polynomials (local s, t)."""
    from freecad_cagd.core.poly.dense import real_roots
    p, q = len(Fb) - 1, len(Fb[0]) - 1
    out = [(float(i), float(j)) for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)) if Fb[i * p][j * q] == 0]
    edges = {"t0": ([r[0] for r in Fb], lambda x: (x, 0.0)), "t1": ([r[q] for r in Fb], lambda x: (x, 1.0)),
             "s0": (list(Fb[0]), lambda x: (0.0, x)), "s1": (list(Fb[p]), lambda x: (1.0, x))}
    for coeffs, point in edges.values():
        c = np.array(bernstein_to_power([float(v) for v in coeffs]), float)
        scale = np.max(np.abs(c))
        if scale == 0.0 or len(c) < 3:
            continue
        roots = real_roots(c)
        dc = c[1:] * np.arange(1, len(c))
        for r in roots if roots is not None else []:
            if 1e-9 < r < 1 - 1e-9 and abs(np.polyval(dc[::-1], r)) <= 1e-6 * scale:
                out.append(point(float(r)))
    return out


def exact_section(hf, d, param_tol, analyze=None):
    """Section of one patch at offset ``d`` through the exact topology engine.

    F's Bernstein coefficients are taken exactly (:func:`exact_bernstein`), edges
    lying in the plane are divided out and returned as straight parameter pieces, the
    cofactor goes (in exact power form) to ``analyze`` on the box [0,1]^2. Boundary
    points where the plane touches the patch without a curve through them (a corner,
    an edge tangency) are isolated points. Returns (polylines (param), isolated
    [(s, t)], singular [((s, t), branches)], messages: the tracer's fallbacks)."""
    if analyze is None:
        from freecad_cagd.core.topology import analyze
    Fb = exact_bernstein(hf, d)
    if all(v == 0 for row in Fb for v in row):
        return [], [], [], ["a patch lies in the plane (its section is a region; not drawn)"]
    edges, G = _bern_edge_factor(Fb)
    polylines = [np.array(_EDGE_LINES[e], float) for e in edges]
    isolated, singular, messages = [], [], []
    if len(G) > 1 or len(G[0]) > 1:
        Gp = bernstein_to_power_2d(G)
        poly = {(i, j): c for i, row in enumerate(Gp) for j, c in enumerate(row) if c != 0}
        if poly and any(k != (0, 0) for k in poly):
            topo = analyze(poly, box=(0.0, 1.0, 0.0, 1.0))
            for _eid, pl in topo.trace(param_tol):
                pl = np.asarray(pl, float)
                if len(pl) >= 2:
                    polylines.append(pl)
            isolated = [tuple(p) for p in topo.isolated_points]
            isolated += [tuple(p) for p, k in topo.singular_points if k == 0 and tuple(p) not in isolated]
            singular = [(tuple(p), k) for p, k in topo.singular_points if k > 0]
            messages = list(topo.messages)  # the tracer's fallbacks (arcs closed by chords)
    if edges:
        polylines = _split_edges_at(polylines, len(edges))
    else:
        ends = np.array([pl[i] for pl in polylines for i in (0, -1)]).reshape(-1, 2)
        for pt in _boundary_touches(Fb):
            if not len(ends) or np.min(np.linalg.norm(ends - np.array(pt), axis=1)) > 1e-7:
                if all(np.hypot(pt[0] - x, pt[1] - y) > 1e-9 for x, y in isolated):
                    isolated.append(pt)
    return polylines, isolated, singular, messages


def _split_edges_at(polylines, n_edges):
    """Cut the straight edge pieces (first ``n_edges``) at end points of the other pieces on them."""
    ends = [pl[0] for pl in polylines[n_edges:]] + [pl[-1] for pl in polylines[n_edges:]]
    out = []
    for a, b in polylines[:n_edges]:
        ab = b - a
        ws = [0.0, 1.0]
        for e in ends:
            w = float((e - a) @ ab / (ab @ ab))
            if 1e-9 < w < 1 - 1e-9 and np.linalg.norm(a + w * ab - e) < 1e-9:
                ws.append(w)
        ws = sorted(set(ws))
        pts = a + np.array(ws)[:, None] * ab
        for k in range(len(pts) - 1):
            seg = np.linspace(pts[k], pts[k + 1], 9)
            out.append(seg)
    return out + polylines[n_edges:]


def height_of(Pw, normal):
    """The :class:`HeightFunction` of a patch's ``Pw`` for ``normal`` (what :func:`exact_section` takes)."""
    return HeightFunction(Pw, normal)
