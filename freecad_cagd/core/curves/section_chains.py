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


def to_plane(points3d, level, normal):
    """Sketch-plane coordinates of 3-D points (projected onto the plane)."""
    n, e1, e2 = plane_frame(normal)
    p = np.asarray(points3d, float).reshape(-1, 3) - level * n
    return np.stack([p @ e1, p @ e2], axis=1)


def piece_chains(entries, normal, tol, pins=None):
    """(chains, polylines3d) of the pieces ``entries`` [(level, stack, uv (k, 2))].

    ``pins``: per entry None or the 3-D (start, end) points the piece's ends are moved to
    (cut points snapped onto a face edge, :meth:`SpanChain.pin`); the moves are recorded
    in ``check["pinned"]`` (largest move)."""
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
    chains = build_chains(carrier, [np.asarray(e[2], float) for e in entries], 0.5 * tol)
    for chain, d, ends in zip(chains, levels, pins or [None] * len(chains)):
        if ends is not None:
            moves = [chain.pin(e, to_plane(p, d, normal)[0], p) for e, p in enumerate(ends)]
            chain.check["pinned"] = max(moves)
    polylines = [lift(c.sample(0.5 * tol), d, normal) for c, d in zip(chains, levels)]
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
