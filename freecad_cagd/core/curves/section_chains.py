"""Section pieces and components as chains (the tracer side of :mod:`freecad_cagd.core.curves`).

``piece_chains(entries, normal, tol)``: for section pieces given as parameter polylines
of true points on their patches (``entries``: (level, patch stack [X, Y, Z, W, N], uv)),
one cubic Hermite chain each, built on the patches' :class:`SectionCarrier` in the
plane's sketch coordinates and checked against the true curve within ``CHAIN_SHARE tol``
(all pieces of all patches and levels together).

``attach_chains(components, chains, level, normal)``: after joining, each component
whose pieces (``Component.parts``: (piece index, forward)) all carry a chain gets
``branches`` (chains split at corners, :func:`assemble.branches`), ``chain`` (all of
them in one chain: its ``to_bspline`` is the component's curve), ``plane`` and the
chord tolerance of its dense true ``points``.
"""
import numpy as np

from .assemble import branches, concatenate
from .build import CHAIN_SHARE, build_chains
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


def piece_chains(entries, normal, tol):
    """Chains (one per entry, None for a piece of fewer than two nodes) of the pieces
    ``entries`` [(level, stack, uv (k, 2))], within ``CHAIN_SHARE tol`` of the true curves."""
    if not entries:
        return []
    keys, stacks, patch_of = {}, [], []
    for _, stack, _ in entries:
        key = id(stack)
        if key not in keys:
            keys[key] = len(stacks)
            stacks.append(np.asarray(stack, float))
        patch_of.append(keys[key])
    carrier = SectionCarrier(_padded(stacks), patch_of, [e[0] for e in entries], normal)
    return build_chains(carrier, [np.array(e[2], float) for e in entries], CHAIN_SHARE * tol)


def bspline_3d(chain, level, normal):
    """The chain's B-spline (``to_bspline``) with its poles lifted to the plane (exact: affine)."""
    spline = chain.to_bspline()
    spline["poles"] = lift(np.array(spline["poles"]), level, normal).tolist()
    return spline


def attach_chains(components, chains, level, normal, tol):
    """Give components whose ``parts`` all carry chains (``chains[index]``) their ``branches``,
    ``chain``, ``plane`` (level, normal) and ``dense_tol`` (their ``points`` are then made
    on demand: true points at the chain's chords of ``DENSE_CHORD tol``)."""
    for comp in components:
        parts = getattr(comp, "parts", None)
        if not parts or any(chains[i] is None for i, _ in parts):
            continue
        oriented = [chains[i] if forward else chains[i].reversed() for i, forward in parts]
        closed = comp.kind == "closed"
        comp.branches = branches(oriented, closed)
        comp.chain = concatenate(comp.branches, closed=closed)
        comp.plane = (level, tuple(normal))
        comp.dense_tol = DENSE_CHORD * tol
    return components
