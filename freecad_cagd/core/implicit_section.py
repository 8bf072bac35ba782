"""Section of a patch by a plane through its implicit equation (notes: "x = A -> H(A, y, z) = 0").

In an orthonormal frame of the plane ``n . X = d`` (origin ``d n``, axes
``e1``, ``e2``) the section of the algebraic surface ``H = 0`` is the plane
curve ``G(a, b) = H(d n + a e1 + b e2) = 0``; its topology and traced edges
come from ``core.topology`` in the box of the patch's control net (convex hull
property). ``H = 0`` is larger than the patch, so each traced point ``X`` is
trimmed by the inversion formulas: it is kept when ``(s, t) = (U(X), V(X))`` lies
in ``[0, 1]^2`` and ``P(s, t) = X`` (within tolerance); where a polyline leaves
the patch the crossing is found by bisection. The result has the form of the
parametric path's ``patch_section.exact_section``: polylines in the patch's
local parameters, isolated and singular points there, messages.
"""
import numpy as np

from .implicit_poly import context, fq

_CACHE = {}


def _implicit_data(patch, entry):
    """``(H, inversion)`` from a database entry, or computed once per patch (cached by its net)."""
    if entry is not None:
        return entry.equation_poly(), entry.inverse()
    key = np.asarray(patch.Pw).tobytes()
    if key not in _CACHE:
        from .implicitize import implicitize_patch
        res = implicitize_patch(patch)
        _CACHE[key] = (res.equation, res.inversion)
    return _CACHE[key]


def plane_frame(normal, offset):
    """``(origin, e1, e2)`` of the plane ``n . X = offset`` (``n`` normalised here)."""
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    e1 = np.cross(n, helper)
    e1 /= np.linalg.norm(e1)
    return offset * n, e1, np.cross(n, e1)


def restrict_to_plane(H, origin, e1, e2):
    """``{(i, j): float}`` of ``G(a, b) = H(origin + a e1 + b e2)``, scaled to a largest coefficient 1."""
    ctx = context(("a", "b"))
    a, b = ctx.gens()
    G = H.compose(*[fq(o) + fq(u) * a + fq(v) * b for o, u, v in zip(origin, e1, e2)])
    coeffs = {tuple(int(e) for e in m): float(c) for m, c in zip(G.monoms(), G.coeffs())}
    scale = max((abs(c) for c in coeffs.values()), default=0.0)
    return {m: c / scale for m, c in coeffs.items()} if scale else {}


def _speed(patch):
    """Bound on ``|dP/ds|, |dP/dt|`` from the control net (degree times the largest leg)."""
    P = patch.poles
    return max(float(np.max(np.linalg.norm(np.diff(P, axis=0), axis=-1))) * P.shape[0],
               float(np.max(np.linalg.norm(np.diff(P, axis=1), axis=-1))) * P.shape[1], 1e-300)


def section_patch_implicit(patch, normal, offset, tol, database_entry=None):
    """Section of ``patch`` by ``normal . X = offset`` through ``H`` (see module docstring).

    ``tol`` is a parameter-space tolerance (as for the parametric path); model
    distances use ``tol`` times the patch's speed bound. Returns
    ``(polylines [(k, 2) local (s, t)], isolated [(s, t)], singular [((s, t), branches)], messages)``.
    """
    from .topology import analyze
    H, inversion = _implicit_data(patch, database_entry)
    origin, e1, e2 = plane_frame(normal, offset)
    G = restrict_to_plane(H, origin, e1, e2)
    if not G:
        return [], [], [], ["a patch lies in the plane (its section is a region; not drawn)"]
    if all(m == (0, 0) for m in G):
        return [], [], [], []
    size = float(np.ptp(patch.poles.reshape(-1, 3), axis=0).max()) or 1.0
    tol3 = tol * _speed(patch)
    ab = np.c_[(patch.poles.reshape(-1, 3) - origin) @ e1, (patch.poles.reshape(-1, 3) - origin) @ e2]
    margin = 1e-3 * size
    box = (ab[:, 0].min() - margin, ab[:, 0].max() + margin, ab[:, 1].min() - margin, ab[:, 1].max() + margin)
    topo = analyze(G, box=box)
    close = 10.0 * tol3 + 1e-9 * size

    def to3d(pl):
        pl = np.atleast_2d(pl)
        return origin + pl[:, :1] * e1 + pl[:, 1:2] * e2

    def on_patch(pts):
        st = inversion(pts)
        inside = np.all((st >= -1e-9) & (st <= 1 + 1e-9), axis=1)
        dist = np.linalg.norm(patch.evaluate(np.clip(st[:, 0], 0, 1), np.clip(st[:, 1], 0, 1)) - pts, axis=1)
        return st, inside & (dist <= close)

    def crossing(p_in, p_out):
        for _ in range(40):
            mid = 0.5 * (p_in + p_out)
            if on_patch(to3d(mid))[1][0]:
                p_in = mid
            else:
                p_out = mid
            if np.linalg.norm(p_out - p_in) <= 1e-3 * tol3:
                break
        return np.clip(on_patch(to3d(p_in))[0][0], 0.0, 1.0)

    polylines = []
    for _eid, pl in topo.trace(tol3):
        pl = np.asarray(pl, float)
        st, ok = on_patch(to3d(pl))
        k = 0
        while k < len(pl):
            if not ok[k]:
                k += 1
                continue
            j = k
            while j + 1 < len(pl) and ok[j + 1]:
                j += 1
            run = [np.clip(st[i], 0.0, 1.0) for i in range(k, j + 1)]
            if k > 0:
                run.insert(0, crossing(pl[k], pl[k - 1]))
            if j + 1 < len(pl):
                run.append(crossing(pl[j], pl[j + 1]))
            if len(run) >= 2:
                polylines.append(np.array(run))
            k = j + 1
    isolated, singular = [], []
    for point in topo.isolated_points:
        st, ok = on_patch(to3d(np.array(point, float)))
        if ok[0]:
            isolated.append(tuple(np.clip(st[0], 0, 1)))
    for point, branches in topo.singular_points:
        st, ok = on_patch(to3d(np.array(point, float)))
        if ok[0]:
            singular.append((tuple(np.clip(st[0], 0, 1)), branches))
    return polylines, isolated, singular, []
