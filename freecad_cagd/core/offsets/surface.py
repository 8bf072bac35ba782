"""Plane sections of the d-offset of a surface: the path of the centre of a ball tool.

A ball of radius ``d`` rolling on a surface ``S(u, v)`` has its centre on the offset
surface ``O(u, v) = S + s d N / |N|`` (``N = S_u x S_v``, ``s = +1`` on the side the
normal points to). Its section by the plane ``n . X = D`` is the zero set, in the
patch's parameter domain, of

    g(u, v) = n . (S(u, v) + s d N(u, v) / |N(u, v)|) - D,

traced here on a grid (marching squares, saddle cells decided by the centre value),
Newton-refined onto ``g = 0`` (``p <- p - g grad g / |grad g|^2``, central differences)
and densified until consecutive 3D points are within ``tol`` of the chord.

This is NOT the 2D offset of the section ``n . S = D``: the ball touches the surface
at points *off* the plane (wherever the normal is not parallel to the plane), so the
centre path in the plane comes from surface points of other sections; the two agree
only where the surface normal lies in the plane (e.g. a cylinder cut across its axis).

Where the surface is only C0 (interior knot lines of multiplicity >= degree, e.g. the
bilinear patches of the notes' die) the normal jumps: the offset is computed on each
smooth region separately (parameters nudged ``1e-9`` of the span inside, so one-sided
derivatives are used), and along each crease the ball rolls over the edge: its centre
is on ``E(t) + d slerp(N-(t), N+(t), lam)``, ``lam`` in [0, 1], traced the same way. On a
concave crease those points are closer than ``d`` to the surface and are trimmed
(by the distance test of ``core.offsets.trim``) together with overlapping offset parts.
A trimmed face offsets only its own region: the traces are clipped where their surface
points (a crease's: its edge point) leave the face's parameter loops (``clip_to_region``).
Not included: the ball rolling around the outer boundary of the face, and the
spheres about the points where several creases meet (a small gap there).
"""
import math

import numpy as np

from freecad_cagd.core.errors import InputError

NUDGE = 1e-9


class Sheet:
    """A piece ``X(a, b)`` (vectorised: arrays -> (k, 3)) of the offset surface on a rectangle;
    ``foot(ab) -> (k, 2)`` gives the surface parameters ``(u, v)`` its points offset (a face
    sheet's own parameters; a crease's edge point ``(k, t)`` or ``(t, k)``)."""

    def __init__(self, func, domain, label, foot=None):
        self.func, self.domain, self.label = func, domain, label
        self.foot = foot or (lambda ab: np.asarray(ab, float).reshape(-1, 2))

    def __call__(self, a, b):
        return np.asarray(self.func(np.asarray(a, float), np.asarray(b, float)), dtype=float).reshape(-1, 3)


def c0_breaks(knots, degree):
    """Interior knots of multiplicity >= degree (the surface is only C0 across them)."""
    U = np.asarray(knots, dtype=float)
    values, counts = np.unique(U[degree:len(U) - degree], return_counts=True)
    lo, hi = U[degree], U[len(U) - degree - 1]
    return [float(u) for u, m in zip(values, counts) if lo < u < hi and m >= degree]


def _unit_normals(surface, u, v):
    D = surface.derivatives(u, v, 1)
    N = np.cross(D[1][0], D[0][1])
    L = np.linalg.norm(N, axis=-1)
    if np.any(L == 0):
        raise InputError("the surface has a singular point (S_u x S_v = 0): its offset is undefined there")
    return D[0][0], N / L[..., None]


def _clamped(lo, hi):
    eps = NUDGE * (hi - lo)
    return lambda t: np.clip(t, lo + eps, hi - eps)


def offset_sheets(surface, distance, side=1):
    """The smooth sheets of ``S + side d N/|N|`` and the crease sheets (ball over C0 edges)."""
    (u0, u1), (v0, v1) = surface.domain
    ub = [u0] + c0_breaks(surface.knots_u, surface.degree_u) + [u1]
    vb = [v0] + c0_breaks(surface.knots_v, surface.degree_v) + [v1]
    sd = side * distance
    sheets = []
    for i in range(len(ub) - 1):
        for j in range(len(vb) - 1):
            cu, cv = _clamped(ub[i], ub[i + 1]), _clamped(vb[j], vb[j + 1])

            def face(a, b, cu=cu, cv=cv):
                P, N = _unit_normals(surface, cu(a), cv(b))
                return P + sd * N
            sheets.append(Sheet(face, ((ub[i], ub[i + 1]), (vb[j], vb[j + 1])), ("face", i, j)))
    for i in range(1, len(ub) - 1):  # creases u = ub[i]
        for j in range(len(vb) - 1):
            sheets.append(_crease(surface, sd, "u", ub[i], ub[i - 1], ub[i + 1], vb[j], vb[j + 1], (i, j)))
    for j in range(1, len(vb) - 1):  # creases v = vb[j]
        for i in range(len(ub) - 1):
            sheets.append(_crease(surface, sd, "v", vb[j], vb[j - 1], vb[j + 1], ub[i], ub[i + 1], (i, j)))
    return [s for s in sheets if s is not None]


def _slerp(n0, n1, lam):
    dot = np.clip(np.einsum("...k,...k->...", n0, n1), -1.0, 1.0)
    ang = np.arccos(dot)
    small = ang < 1e-12
    s = np.where(small, 1.0, np.sin(ang))
    w0 = np.where(small, 1.0 - lam, np.sin((1.0 - lam) * ang) / s)
    w1 = np.where(small, lam, np.sin(lam * ang) / s)
    return w0[..., None] * n0 + w1[..., None] * n1


def _crease(surface, sd, along, k, before, after, lo, hi, label):
    """The ball over the crease ``along = k``: parameters (t along the edge, lam in [0, 1])."""
    eps_b, eps_a = NUDGE * (k - before), NUDGE * (after - k)
    ct = _clamped(lo, hi)
    t = ct(np.linspace(lo, hi, 17))
    kk = np.full_like(t, k)
    pairs = ((kk - eps_b, t), (kk + eps_a, t)) if along == "u" else ((t, kk - eps_b), (t, kk + eps_a))
    try:
        jump = np.einsum("ij,ij->i", _unit_normals(surface, *pairs[0])[1], _unit_normals(surface, *pairs[1])[1])
    except InputError:
        jump = np.zeros(1)  # singular edge (e.g. a pole): keep the crease
    if np.all(jump > 1.0 - 1e-12):
        return None  # tangent-continuous across: no crease

    def func(t, lam):
        t = ct(t)
        if along == "u":
            P, n0 = _unit_normals(surface, np.full_like(t, k - eps_b), t)
            _, n1 = _unit_normals(surface, np.full_like(t, k + eps_a), t)
        else:
            P, n0 = _unit_normals(surface, t, np.full_like(t, k - eps_b))
            _, n1 = _unit_normals(surface, t, np.full_like(t, k + eps_a))
        return P + sd * _slerp(n0, n1, np.clip(lam, 0.0, 1.0))

    def foot(ab):
        t = np.asarray(ab, float).reshape(-1, 2)[:, 0]
        return np.column_stack([np.full_like(t, k), t] if along == "u" else [t, np.full_like(t, k)])
    return Sheet(func, ((lo, hi), (0.0, 1.0)), ("crease", along) + label, foot)


# ---------------------------------------------------------------- tracing g = 0

def _g(sheet, normal, offset, a, b):
    return sheet(a, b) @ normal - offset


def _project(sheet, normal, offset, ab, iterations=6):
    """Newton steps onto g = 0 along grad g (central differences), kept in the domain."""
    (a0, a1), (b0, b1) = sheet.domain
    ha, hb = 1e-7 * (a1 - a0), 1e-7 * (b1 - b0)
    p = np.array(ab, dtype=float).reshape(-1, 2)
    for _ in range(iterations):
        a, b = p[:, 0], p[:, 1]
        g = _g(sheet, normal, offset, a, b)
        ga = (_g(sheet, normal, offset, a + ha, b) - g) / ha
        gb = (_g(sheet, normal, offset, a, b + hb) - g) / hb
        n2 = ga * ga + gb * gb
        ok = n2 > 0
        step = np.where(ok, g / np.where(ok, n2, 1.0), 0.0)
        p[:, 0] = np.clip(a - step * ga, a0, a1)
        p[:, 1] = np.clip(b - step * gb, b0, b1)
    return p


def _marching(sheet, normal, offset, n):
    """Polylines (parameter points) of g = 0 from a (n+1) x (n+1) grid."""
    (a0, a1), (b0, b1) = sheet.domain
    A, B = np.meshgrid(np.linspace(a0, a1, n + 1), np.linspace(b0, b1, n + 1), indexing="ij")
    G = _g(sheet, normal, offset, A.ravel(), B.ravel()).reshape(A.shape)
    pos = G >= 0
    nodes = {}

    def node(key, p, q):
        if key not in nodes:
            ga, gb = G[p], G[q]
            w = ga / (ga - gb)
            nodes[key] = (A[p] + w * (A[q] - A[p]), B[p] + w * (B[q] - B[p]))
        return key
    links = {}

    def link(x, y):
        links.setdefault(x, []).append(y)
        links.setdefault(y, []).append(x)
    for i in range(n):
        for j in range(n):
            corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]
            edges = []
            for e in range(4):
                p, q = corners[e], corners[(e + 1) % 4]
                if pos[p] != pos[q]:
                    edges.append(node(("h", min(p, q), max(p, q)), p, q))
            if len(edges) == 2:
                link(edges[0], edges[1])
            elif len(edges) == 4:
                centre = _g(sheet, normal, offset, [0.5 * (A[i, j] + A[i + 1, j])],
                            [0.5 * (B[i, j] + B[i, j + 1])])[0]
                if (centre >= 0) == pos[i, j]:
                    link(edges[0], edges[1])
                    link(edges[2], edges[3])
                else:
                    link(edges[0], edges[3])
                    link(edges[1], edges[2])
    seen, lines = set(), []
    ends = [k for k, v in links.items() if len(v) == 1] + list(links)
    for start in ends:
        if start in seen:
            continue
        path, prev, cur = [start], None, start
        seen.add(start)
        while True:
            nxt = [k for k in links[cur] if k != prev and (k not in seen or (k == start and len(path) > 2))]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            path.append(cur)
            if cur == start:
                break
            seen.add(cur)
        lines.append((np.array([nodes[k] for k in path]), path[-1] == path[0] and len(path) > 2))
    return lines


def trace_sheet(sheet, normal, offset, tol, grid=32, levels=14):
    """``[(params (k, 2), points (k, 3), closed)]``: the curves ``n . X = D`` on one sheet."""
    normal = np.asarray(normal, dtype=float)
    out = []
    for ab, closed in _marching(sheet, normal, offset, grid):
        ab = _project(sheet, normal, offset, ab)
        X = sheet(ab[:, 0], ab[:, 1])
        fresh = np.ones(len(ab) - 1, dtype=bool)  # intervals not yet known to be fine
        for _ in range(levels):
            idx = np.nonzero(fresh)[0]
            if len(idx) == 0:
                break
            mid = _project(sheet, normal, offset, 0.5 * (ab[idx] + ab[idx + 1]), iterations=3)
            Xm = sheet(mid[:, 0], mid[:, 1])
            chord = X[idx + 1] - X[idx]
            L2 = np.maximum(np.einsum("ij,ij->i", chord, chord), 1e-300)
            u = np.clip(np.einsum("ij,ij->i", Xm - X[idx], chord) / L2, 0, 1)
            err = np.linalg.norm(Xm - X[idx] - u[:, None] * chord, axis=1)
            bad = err > 0.25 * tol
            if not bad.any():
                break
            pos = idx[bad] + 1  # insert before these
            ab = np.insert(ab, pos, mid[bad], axis=0)
            X = np.insert(X, pos, Xm[bad], axis=0)
            flag = np.zeros(len(fresh), dtype=bool)
            flag[idx[bad]] = True
            fresh = np.repeat(flag, np.where(flag, 2, 1))
        out.append((ab, X, closed))
    return out


def join_polylines(lines, gap):
    """Join polylines ``[(points (k, 3), closed)]`` whose ends meet within ``gap``."""
    todo = [(np.asarray(p), c) for p, c in lines if len(p) >= 2]
    done = [(p, True) for p, c in todo if c]
    todo = [p for p, c in todo if not c]
    while todo:
        cur = todo.pop(0)
        grown = True
        while grown:
            grown = False
            for k, p in enumerate(todo):
                for cand in (p, p[::-1]):
                    if np.linalg.norm(cand[0] - cur[-1]) <= gap:
                        cur = np.vstack([cur, cand[1:]])
                    elif np.linalg.norm(cand[-1] - cur[0]) <= gap:
                        cur = np.vstack([cand[:-1], cur])
                    else:
                        continue
                    todo.pop(k)
                    grown = True
                    break
                if grown:
                    break
        length = float(np.linalg.norm(np.diff(cur, axis=0), axis=1).sum())
        closed = len(cur) > 3 and np.linalg.norm(cur[0] - cur[-1]) <= gap and length > 10 * gap
        if closed:
            cur[-1] = cur[0]
        done.append((cur, closed))
    return done


def focal_distance(surface, side=1, grid=24):
    """Smallest radius of curvature of ``surface`` on ``side`` (where the offset gets cusps),
    from the principal curvatures (eigenvalues of I^-1 II) on a grid per smooth region; None if
    the surface never curves towards that side."""
    (u0, u1), (v0, v1) = surface.domain
    ub = [u0] + c0_breaks(surface.knots_u, surface.degree_u) + [u1]
    vb = [v0] + c0_breaks(surface.knots_v, surface.degree_v) + [v1]
    best = 0.0
    for i in range(len(ub) - 1):
        for j in range(len(vb) - 1):
            cu, cv = _clamped(ub[i], ub[i + 1]), _clamped(vb[j], vb[j + 1])
            U, V = np.meshgrid(cu(np.linspace(ub[i], ub[i + 1], grid)), cv(np.linspace(vb[j], vb[j + 1], grid)))
            D = surface.derivatives(U.ravel(), V.ravel(), 2)
            Su, Sv, Suu, Suv, Svv = D[1][0], D[0][1], D[2][0], D[1][1], D[0][2]
            N = np.cross(Su, Sv)
            N /= np.maximum(np.linalg.norm(N, axis=-1), 1e-300)[:, None]
            E, F, G = (np.einsum("ij,ij->i", a, b) for a, b in ((Su, Su), (Su, Sv), (Sv, Sv)))
            L, M, Nn = (side * np.einsum("ij,ij->i", a, N) for a in (Suu, Suv, Svv))
            det = E * G - F * F
            ok = det > 1e-10 * np.median(det)  # away from degenerate points (poles)
            E, F, G, L, M, Nn, det = (q[ok] for q in (E, F, G, L, M, Nn, det))
            # principal curvatures w.r.t. side * N (II taken with that normal): positive
            # where the surface bends towards the offset side; focal distance 1 / k there
            H = (E * Nn - 2 * F * M + G * L) / (2 * det)  # mean curvature
            K = (L * Nn - M * M) / det                    # Gauss curvature
            kmax = H + np.sqrt(np.maximum(H * H - K, 0.0))
            best = max(best, float(kmax.max()))
    return None if best <= 0 else 1.0 / best


def trace_sheets(sheets, normal, offset, tol, grid=32, contains=None):
    """``[(points (k, 3), closed)]``: the curves ``n . X = D`` traced on every sheet; with
    ``contains(u, v) -> bool array`` (a trimmed face's region in its surface's parameters) only
    their parts whose surface points (``Sheet.foot``) lie in it (``clip_to_region``)."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    if not math.isfinite(offset):
        raise InputError("the plane offset must be finite")
    lines = []
    for sheet in sheets:
        for ab, X, closed in trace_sheet(sheet, n, offset, tol, grid):
            if contains is None:
                lines.append((X, closed))
            else:
                lines.extend(clip_to_region(sheet, n, offset, ab, X, closed, contains))
    return lines


def clip_to_region(sheet, normal, offset, ab, X, closed, contains, bisections=30):
    """The parts of one traced curve (sheet parameters ``ab``, points ``X``) whose surface points
    lie in the region ``contains``: runs of consecutive inside points, each end extended to where
    the curve leaves the region, found by bisection on the parameter segment between the last
    point inside and the first outside (to ``2^-bisections`` of it) and projected onto ``g = 0``
    (the trace's chords are within ``tol / 4``, so the segment is that close to the curve in
    the plane, and the crossing moves by as little). A closed curve wholly inside stays closed;
    one that leaves the region opens there, its runs across the seam joined."""
    inside = np.asarray(contains(*sheet.foot(ab).T), bool).reshape(-1)
    if inside.all():
        return [(X, closed)]
    if not inside.any():
        return []
    m = len(ab)
    if closed:  # start at a point outside, so that no run crosses the seam
        k = int(np.nonzero(~inside)[0][0])
        order = np.r_[np.arange(k, m - 1), np.arange(0, k + 1)]
        ab, X, inside = ab[order], X[order], inside[order]
    starts = np.nonzero(inside & ~np.r_[False, inside[:-1]])[0]
    ends = np.nonzero(inside & ~np.r_[inside[1:], False])[0]
    before = starts[starts > 0]  # runs entered from the point before them
    after = ends[ends < len(ab) - 1]  # runs left towards the point after them
    pairs = np.vstack([np.column_stack([before, before - 1]), np.column_stack([after, after + 1])])
    lo, hi = ab[pairs[:, 0]].copy(), ab[pairs[:, 1]].copy()  # inside, outside
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        ok = np.asarray(contains(*sheet.foot(mid).T), bool).reshape(-1)
        lo[ok], hi[~ok] = mid[ok], mid[~ok]
    lo = _project(sheet, normal, offset, lo, iterations=2)
    edge = dict(zip(map(tuple, pairs.tolist()), sheet(lo[:, 0], lo[:, 1])))
    out = []
    for a, b in zip(starts, ends):
        parts = [X[a:b + 1]]
        if (a, a - 1) in edge:
            parts.insert(0, edge[(a, a - 1)][None])
        if (b, b + 1) in edge:
            parts.append(edge[(b, b + 1)][None])
        run = np.vstack(parts)
        if len(run) >= 2:
            out.append((run, False))
    return out


def section_of_offset(lines, tol):
    """The traced curves joined across sheet boundaries: [(points (k, 3), closed)]."""
    joined = join_polylines(lines, 2.0 * tol)
    # crease pieces shorter than the tolerance are swallowed by the joins around them
    return [(X, c) for X, c in joined if c or np.linalg.norm(np.diff(X, axis=0), axis=1).sum() > 4 * tol]


def trimmed_section_of_offset(lines, distance, tol, distance_to_surface, frame):
    """The section (``lines`` from ``trace_sheets``), joined, cut at its self-crossings, keeping the parts at distance >= d - tol from the
    surface (``distance_to_surface(points (k, 3)) -> (k,)``), like the 2D trimming of
    ``core.offsets.trim``: the true ball-centre path where offset parts overlap (concave
    creases, regions where d exceeds a radius of curvature). ``frame = (origin, e1, e2)``
    gives the plane's 2D coordinates. Returns ``OffsetChain``s in 3D and messages."""
    from freecad_cagd.core.offsets.raw import RawPath
    from freecad_cagd.core.offsets.trim import trim
    origin, e1, e2 = (np.asarray(v, dtype=float) for v in frame)
    raw = section_of_offset(lines, tol)
    paths = []
    for X, closed in raw:
        path = RawPath(closed)
        path.add_run("sheet", np.column_stack([(X - origin) @ e1, (X - origin) @ e2]))
        paths.append(path.finish())
    if not paths:
        return [], ["the plane misses the offset surface"]

    def dist(q2):
        q2 = np.asarray(q2, float).reshape(-1, 2)
        return distance_to_surface(origin + q2[:, :1] * e1 + q2[:, 1:] * e2)
    chains = trim(paths, dist, distance, tol)
    for ch in chains:
        ch.parts = [(origin + p[:, :1] * e1 + p[:, 1:] * e2, k) for p, k in ch.parts]
        ch.corners = [origin + c[0] * e1 + c[1] * e2 for c in ch.corners]
    messages = [] if chains else ["every part of the offset-surface section is closer than d to the surface"]
    return chains, messages
