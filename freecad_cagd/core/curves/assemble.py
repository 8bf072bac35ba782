"""Chains of one section component: concatenation, and branches split at corners.

A component (a wire of the section) is a sequence of chains, one per patch piece,
oriented along the wire. Where two consecutive chains meet with the same tangent
direction (the surface is G1 across the patch edge) they belong to one branch;
where the tangents differ by more than ``CORNER_ANGLE`` (two faces meeting at an
angle) a new branch starts. Concatenation only shifts the breaks, so it is lossless.
"""
import numpy as np

from .chain import SpanChain

CORNER_ANGLE = 1e-6  # radians


def concatenate(chains, closed=False):
    """One :class:`SpanChain` running through ``chains`` in order (same degree)."""
    if len(chains) == 1 and chains[0].closed == closed:
        return chains[0]
    cps, breaks, owner, ids, qcp, carriers = [], [0.0], [], [], [], []
    worst, tol = 0.0, 0.0
    for c in chains:
        cps.append(c.cp)
        breaks.extend((c.breaks[1:] - c.breaks[0] + breaks[-1]).tolist())
        owner.append(c.span_carrier + len(carriers))
        carriers.extend(c.carriers)
        ids.append(c.curve_ids)
        qcp.append(c.qcp if c.qcp is not None else np.full((c.spans, 4, 2), np.nan))
        worst = max(worst, c.check.get("max_error", 0.0))
        tol = max(tol, c.check.get("tol", 0.0))
    check = dict(chains[0].check, max_error=worst, tol=tol)
    return SpanChain(np.concatenate(cps), breaks, closed, carriers, np.concatenate(owner), np.concatenate(ids),
                     np.concatenate(qcp), check)  # its truth: made on demand from the spans


def _turn(a, b):
    """Angle between the end tangent of ``a`` and the start tangent of ``b``."""
    return float(np.arccos(np.clip(a.end_tangent() @ b.start_tangent(), -1.0, 1.0)))


def branches(chains, closed):
    """Branches of a component (list of :class:`SpanChain`) split at corners.

    For a closed component whose start is no corner, the branch through the start is
    one chain; a closed component without corners is one closed branch."""
    if not chains:
        return []
    corner = [_turn(a, b) > CORNER_ANGLE for a, b in zip(chains[:-1], chains[1:])]
    groups, cur = [], [chains[0]]
    for c, is_corner in zip(chains[1:], corner):
        if is_corner:
            groups.append(cur)
            cur = [c]
        else:
            cur.append(c)
    groups.append(cur)
    if closed:
        smooth_seam = _turn(chains[-1], chains[0]) <= CORNER_ANGLE
        if len(groups) == 1:
            return [concatenate(groups[0], closed=smooth_seam)]
        if smooth_seam:
            groups[0] = groups.pop() + groups[0]
    return [concatenate(g) for g in groups]
