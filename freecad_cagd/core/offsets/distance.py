"""Distance from points to the source chains.

Every point ``O(t) = P(t) + s d N(t)`` of a raw offset is at distance ``d`` from its
foot ``P(t)``, hence at distance *at most* ``d`` from the source ``C``; it lies on the
trimmed offset (the boundary of ``{q : dist(q, C) >= d}``) exactly when no other point
of ``C`` is nearer. The distance is measured to the source's adaptive polylines (within
``tol / 4`` of the curves, like the raw offsets), as the minimum over their segments
``[A, B]`` of ``|q - A - u (B - A)|`` with ``u = clamp((q - A).(B - A) / |B - A|^2, 0, 1)``.
"""
import numpy as np


class SourceDistance:
    """Distance from points to the union of the source chains (their adaptive polylines)."""

    def __init__(self, chains, tol):
        segs = []
        for ch in chains:
            for s in ch.samples(tol):
                segs.append(np.column_stack([s.P[:-1], s.P[1:]]))
        self.seg = np.vstack(segs)
        self.points = np.vstack([self.seg[:, :2], self.seg[-1:, 2:]])

    def __call__(self, q):
        q = np.asarray(q, float).reshape(-1, 2)
        A, B = self.seg[:, :2], self.seg[:, 2:]
        AB = B - A
        L2 = np.maximum(np.einsum("ij,ij->i", AB, AB), 1e-300)
        out = np.empty(len(q))
        block = max(1, int(2e6 // max(len(A), 1)))
        for k in range(0, len(q), block):
            Q = q[k:k + block, None, :]
            u = np.clip(np.einsum("qij,ij->qi", Q - A, AB) / L2, 0.0, 1.0)
            D = Q - A - u[..., None] * AB
            out[k:k + block] = np.hypot(D[..., 0], D[..., 1]).min(axis=1)  # no overflow at 1e300
        return out


def keep_tolerance(tol, distance):
    """How far below ``d`` a trimmed point's distance to the source may be (both polylines
    are within tol/4 of their curves)."""
    return max(0.5 * tol, 1e-12 * distance)
