"""Section pieces and components as chains (the tracer side of :mod:`freecad_cagd.core.curves`).

``piece_chains(entries, normal, tol)``: for section pieces given as parameter polylines
of true points on their patches (``entries``: (level, patch stack [X, Y, Z, W, N], uv)),
one cubic Hermite chain each, built on the patches' :class:`SectionCarrier` in the
plane's sketch coordinates and checked against the true curve within ``tol / 2``
(all pieces of all patches and levels together), and the 3-D polyline each gives for
joining (its chord samples within ``tol / 2``, lifted to the plane).

``attach_chains(components, tol)``: after joining, each component that came from
chained pieces gets ``branches`` (chains split at corners, :func:`assemble.branches`)
and ``chain`` (all of them in one chain: its ``to_bspline`` is the component's curve);
its dense ``points`` are then made on demand (true points at chords of ``0.15 tol``).
"""
import numpy as np

from .assemble import branches, concatenate
from .build import build_chains
from .section_carrier import SectionCarrier, plane_frame

DENSE_CHORD = 0.15  # chord tolerance of a component's dense points, relative to tol


def _padded(stacks):
    P = max(s.shape[1] for s in stacks)
    Q = max(s.shape[2] for s in stacks)
    out = np.zeros((len(stacks), 5, P, Q))
    for i, s in enumerate(stacks):
        out[i, :, :s.shape[1], :s.shape[2]] = s
    return out


def lift(points2d, level, normal):
    """3-D points of sketch-plane points on the plane ``normal . x = level``."""
    n, e1, e2 = plane_frame(normal)
    p = np.asarray(points2d, float)
    return level * n + p[:, :1] * e1 + p[:, 1:2] * e2


def _slide(carrier, q, ids, targets, iterations=8):
    """Move parameters ``q`` along their true curves to the points nearest ``targets`` (3-D):
    ``q += dq/du (T . (target - P))``, projected back onto the curve."""
    for _ in range(iterations):
        _, T, D = carrier.jet(q, ids)
        gap = targets - carrier.space_points(q, ids)
        along = np.einsum("kd,kd->k", T @ carrier.axes.T, gap)
        q = carrier.project(q + D * along[:, None], ids)
    return q, np.linalg.norm(targets - carrier.space_points(q, ids), axis=1)


def piece_chains(entries, normal, tol, ends=None):
    """(chains, polylines3d) of the pieces ``entries`` [(level, stack, uv (k, 2))].

    ``ends``: per entry None or the 3-D (start, end) points of a piece cut by a trimming
    boundary (snapped onto the face edge): the piece's end parameters are first slid along
    the true curve to the points nearest them, the remaining gap (edge to surface) is
    recorded in ``check["edge_gap"]``, and the joining polyline ends at the snapped points."""
    if not entries:
        return [], []
    keys, stacks, patch_of = {}, [], []
    for _, stack, _ in entries:
        key = id(stack)
        if key not in keys:
            keys[key] = len(stacks)
            stacks.append(np.asarray(stack, float))
        patch_of.append(keys[key])
    levels = [e[0] for e in entries]
    carrier = SectionCarrier(_padded(stacks), patch_of, levels, normal)
    uvs = [np.array(e[2], float) for e in entries]
    ends = ends or [None] * len(entries)
    cut = [i for i, e in enumerate(ends) if e is not None]
    gaps = {}
    if cut:
        ids = np.repeat(cut, 2)
        q = np.array([uvs[i][j] for i in cut for j in (0, -1)])
        q, gap = _slide(carrier, q, ids, np.array([p for i in cut for p in ends[i]]))
        for k, i in enumerate(cut):
            uvs[i][0], uvs[i][-1] = q[2 * k], q[2 * k + 1]
            gaps[i] = float(max(gap[2 * k], gap[2 * k + 1]))
    chains = build_chains(carrier, uvs, 0.5 * tol)
    polylines = [lift(c.sample(0.5 * tol), d, normal) for c, d in zip(chains, levels)]
    for i, gap in gaps.items():
        chains[i].check["edge_gap"] = gap
        polylines[i][0], polylines[i][-1] = ends[i]
    return chains, polylines


def bspline_3d(chain, level, normal):
    """The chain's B-spline (``to_bspline``) with its poles lifted to the plane (exact: affine)."""
    spline = chain.to_bspline()
    spline["poles"] = lift(np.array(spline["poles"]), level, normal).tolist()
    return spline


def attach_chains(components, tol, level, normal):
    """Give components whose ``parts`` are all chains their ``branches``, ``chain`` and
    ``plane`` (level, normal)."""
    for comp in components:
        parts = getattr(comp, "parts", None)
        if not parts or any(c is None for c, _ in parts):
            continue
        oriented = [c if forward else c.reversed() for c, forward in parts]
        closed = comp.kind == "closed"
        comp.branches = branches(oriented, closed)
        comp.chain = concatenate(comp.branches, closed=closed)
        comp.dense_tol = DENSE_CHORD * tol
        comp.plane = (level, normal)
    return components
