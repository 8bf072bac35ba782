"""Section of a patch by a plane through its implicit equation (notes: "x = A -> H(A, y, z) = 0").

In an orthonormal frame of the plane ``n . X = d`` (origin ``d n``, axes
``e1``, ``e2``) the section of the algebraic surface ``H = 0`` is the plane
curve ``G(a, b) = H(d n + a e1 + b e2) = 0``; its topology and traced edges
come from ``core.topology`` in the box of the patch's control net (convex hull
property). ``H = 0`` is larger than the patch, so each traced point ``X`` is
trimmed by the inversion formulas: it is kept when ``(s, t) = (U(X), V(X))`` lies
in ``[0, 1]^2`` and ``P(s, t) = X`` (within tolerance); where a polyline leaves
the patch it ends at the exact crossing of the plane with that patch edge (a
root of the edge's univariate height polynomial), by bisection if none is near. The result has the form of the
parametric path's ``patch.exact_section``: polylines in the patch's
local parameters, isolated and singular points there, messages.
"""
import numpy as np

from freecad_cagd.core.implicit.inversion import polish
from freecad_cagd.core.poly.exact import context, fq, to_fraction, total_degree

_CACHE = {}


def _implicit_data(patch, entry):
    """``(H, inversion)`` from a database entry, or computed once per patch (cached by its net)."""
    if entry is not None:
        return entry.equation_poly(), entry.inverse()
    key = np.asarray(patch.Pw).tobytes()
    if key not in _CACHE:
        from freecad_cagd.core.implicit.implicitize import implicitize_patch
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


EXACT_RESTRICTION_DEGREE = 8


def restrict_to_plane(H, origin, e1, e2):
    """``{(i, j): coefficient}`` of ``G(a, b) = H(origin + a e1 + b e2)``, scaled to a largest coefficient 1.

    ``H`` (rational coefficients) is composed exactly with the frame's float
    values. For ``deg H <= 8`` (bilinear quadrics, planes, revolution equations)
    ``G`` is handed to the topology engine exactly (Fractions): rounding it is not
    harmless near a nearly degenerate conic, where a relative change of 1e-16
    merges or splits branches. Above that (a bicubic's degree 18) the exact
    coefficients have thousands of digits and the topology engine becomes far
    slower than with floats (measured: one bicubic patch-plane took 50 s with
    float coefficients, and had not finished in a few minutes with exact ones), so
    ``G`` is rounded to floats there.
    """
    ctx = context(("a", "b"))
    a, b = ctx.gens()
    G = H.compose(*[fq(o) + fq(u) * a + fq(v) * b for o, u, v in zip(origin, e1, e2)])
    if G.is_zero():
        return {}
    coeffs = G.coeffs()
    scale = max(abs(c) for c in coeffs)
    convert = to_fraction if total_degree(H) <= EXACT_RESTRICTION_DEGREE else float
    return {tuple(int(e) for e in m): convert(c / scale) for m, c in zip(G.monoms(), coeffs)}


def _speed(patch):
    """Bound on ``|dP/ds|, |dP/dt|`` from the control net (degree times the largest leg)."""
    P = patch.poles
    return max(float(np.max(np.linalg.norm(np.diff(P, axis=0), axis=-1))) * P.shape[0],
               float(np.max(np.linalg.norm(np.diff(P, axis=1), axis=-1))) * P.shape[1], 1e-300)


def _boundary_crossings(patch, normal, offset):
    """Points ``(s, t)`` where the plane crosses the patch's four edges (``None`` if an edge lies in it)."""
    from freecad_cagd.core.poly.dense import real_roots
    from freecad_cagd.core.sections.height import HeightFunction
    hf = HeightFunction(patch.Pw, normal)
    F = hf.N - offset * hf.W
    found = []
    for coeffs, place in ((F[0, :], lambda r: (0.0, r)), (F.sum(axis=0), lambda r: (1.0, r)),
                          (F[:, 0], lambda r: (r, 0.0)), (F.sum(axis=1), lambda r: (r, 1.0))):
        roots = real_roots(coeffs)
        if roots is None:
            return None
        for r in roots:
            point = np.array(place(float(r)))
            if all(np.linalg.norm(point - q) > 1e-7 for q in found):
                found.append(point)
    return found


def _consistent(polylines, crossings, singular):
    """Every polyline end is a boundary crossing, a singular point, or meets another end (graph
    vertices split a branch into edges; loops close); and every crossing is used."""
    if crossings is None:
        return True
    special = [np.array(p) for p, _ in singular]
    ends = [(k, end) for k, pl in enumerate(polylines) for end in (pl[0], pl[-1])]
    used = [False] * len(crossings)
    for k, (_, end) in enumerate(ends):
        dists = [np.linalg.norm(end - c) for c in crossings]
        if dists and min(dists) < 1e-6:
            used[int(np.argmin(dists))] = True
        elif not any(np.linalg.norm(end - q) < 1e-6 for q in special) and not any(
                j != k and np.linalg.norm(end - other) < 1e-6 for j, (_, other) in enumerate(ends)):
            return False
    return all(used)


def section_patch_implicit(patch, normal, offset, tol, database_entry=None):
    """Section of ``patch`` by ``normal . X = offset`` through ``H`` (see module docstring).

    ``tol`` is a parameter-space tolerance (as for the parametric path); model
    distances use ``tol`` times the patch's speed bound. Plane coordinates are
    centred and scaled on the control net (box about ``[-1, 1]^2``) for the
    topology engine. Should the topology engine fail on ``G``, the exact
    parametric path answers instead and a message says so; so it does when the
    result fails a check against the exact crossings of the plane with the
    patch's four edges (every polyline end must be such a crossing, a singular
    point, or close its loop, and every crossing must be used). Returns
    ``(polylines [(k, 2) local (s, t)], isolated [(s, t)], singular [((s, t), branches)], messages)``.
    """
    from freecad_cagd.core.topology import analyze
    H, inversion = _implicit_data(patch, database_entry)
    origin, e1, e2 = plane_frame(normal, offset)
    # centre and scale the plane coordinates on the patch's control net: box ~ [-1, 1]^2
    poles = patch.poles.reshape(-1, 3)
    ab = np.c_[(poles - origin) @ e1, (poles - origin) @ e2]
    centre = 0.5 * (ab.max(axis=0) + ab.min(axis=0))
    half = max(0.5 * float(np.ptp(ab, axis=0).max()), 1e-300)
    origin = origin + centre[0] * e1 + centre[1] * e2
    e1, e2 = e1 * half, e2 * half
    G = restrict_to_plane(H, origin, e1, e2)
    if not G:
        return [], [], [], ["a patch lies in the plane (its section is a region; not drawn)"]
    if all(m == (0, 0) for m in G):
        return [], [], [], []
    size = float(np.ptp(poles, axis=0).max()) or 1.0
    tol3 = tol * _speed(patch)
    ext = (ab - centre) / half
    margin = 1e-3
    box = (ext[:, 0].min() - margin, ext[:, 0].max() + margin, ext[:, 1].min() - margin, ext[:, 1].max() + margin)
    try:
        topo = analyze(G, box=box)
        traced = topo.trace(tol3 / half)
    except Exception as exc:  # the exact parametric path, with the reason stated
        return _parametric(patch, normal, offset, tol, "implicit section failed on a patch (%s)" % exc)
    close = max(10.0 * tol3, 1e-6 * size)  # other sheets of H = 0 lie much farther away

    def to3d(pl):
        pl = np.atleast_2d(pl)
        return origin + pl[:, :1] * e1 + pl[:, 1:2] * e2

    def on_patch(pts):
        # traced points are within tolerance of, not on, the surface: the inversion formulas
        # (ill-conditioned on nearly planar patches) are followed by Gauss-Newton to the foot point
        st = polish(patch, pts, inversion(pts), iterations=4)
        inside = np.all((st >= -1e-9) & (st <= 1 + 1e-9), axis=1)
        dist = np.linalg.norm(patch.evaluate(np.clip(st[:, 0], 0, 1), np.clip(st[:, 1], 0, 1)) - pts, axis=1)
        return st, inside & (dist <= close)

    crossings = _boundary_crossings(patch, normal, offset)

    def crossing(p_in, p_out, st_in):
        """Where the polyline leaves the patch: the nearest exact edge crossing (roots of the
        plane's equation on the four edges), else bisection on the chord."""
        if crossings:
            near = min(crossings, key=lambda c: np.linalg.norm(c - st_in))
            if np.linalg.norm(near - st_in) <= 0.05:
                return near
        for _ in range(40):
            mid = 0.5 * (p_in + p_out)
            if on_patch(to3d(mid))[1][0]:
                p_in = mid
            else:
                p_out = mid
            if np.linalg.norm(p_out - p_in) * half <= 1e-3 * tol3:
                break
        return np.clip(on_patch(to3d(p_in))[0][0], 0.0, 1.0)

    polylines = []
    for _eid, pl in traced:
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
                run.insert(0, crossing(pl[k], pl[k - 1], run[0]))
            if j + 1 < len(pl):
                run.append(crossing(pl[j], pl[j + 1], run[-1]))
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
    if not _consistent(polylines, crossings, singular):
        return _parametric(patch, normal, offset, tol, "implicit section of a patch inconsistent with the "
                           "plane's crossings of the patch edges")
    return polylines, isolated, singular, list(topo.messages)  # the tracer's fallbacks (chord closings)


def _parametric(patch, normal, offset, tol, reason):
    from freecad_cagd.core.sections.exact_path import exact_section
    from freecad_cagd.core.sections.patch import height_of
    pls, iso, sing, msgs = exact_section(height_of(patch.Pw, normal), offset, tol)
    return pls, iso, sing, msgs + [reason + ": parametric path used"]
