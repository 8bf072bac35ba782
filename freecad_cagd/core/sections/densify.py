"""Densifying section polylines to the tolerance, on the true curve.

For each segment the midpoint is projected onto ``F = N - d W = 0`` (Newton along
``grad F``) and lifted; with 3-D sagitta ``e`` the segment is cut into
``ceil(sqrt(e / (0.15 tol)))`` parts (sagitta falls with the square of the length),
the new points again Newton-projected onto ``F = 0``. Output points therefore lie on
the surface (they are surface points) and on the plane up to rounding.
"""
import numpy as np

from freecad_cagd.core.sections.patch import powers


def _ev_group(C, q, grad=True):
    """Values (and first partials) of stacked power forms ``C`` (c, P, Q) at points ``q``
    (k, 2): (k, c) arrays."""
    S, dS = powers(q[:, 0], C.shape[1])
    T, dT = powers(q[:, 1], C.shape[2])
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
        g2 = fs * fs + ft * ft
        g2 = np.where(g2 > 1e-300, g2, np.inf)
        q -= np.stack([f * fs / g2, f * ft / g2], axis=-1)
    return q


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
