"""Distance from points to the source chains.

Every point ``O(t) = P(t) + s d N(t)`` of a raw offset is at distance ``d`` from its
foot ``P(t)``, hence at distance *at most* ``d`` from the source ``C``; it lies on the
trimmed offset (the boundary of ``{q : dist(q, C) >= d}``) exactly when no other point
of ``C`` is nearer. The distance is measured to the source's adaptive polylines (within
``tol / 4`` of the curves, like the raw offsets), as the minimum over their segments
``[A, B]`` of ``|q - A - u (B - A)|`` with ``u = clamp((q - A).(B - A) / |B - A|^2, 0, 1)``.

With sharp joins the offset bounds the dilation *and* the miter wedges (the kites
``C, a, m, b`` of ``offsets.raw``), so a point inside a wedge counts as nearer than ``d``:
``SharpDistance`` is ``min(dist(q, C), d - depth(q))`` with ``depth`` the distance from
``q`` to the nearer miter leg ``[a, m]``, ``[m, b]`` for ``q`` inside a kite (0 outside).
It is continuous (``d`` on the legs) and 1-Lipschitz like the distance itself.
"""
import numpy as np


GRID_CELLS = 512  # the bucket grid has at most this many cells along each axis
PAIR_BLOCK = 2_000_000  # point-segment pairs evaluated at once


class SourceDistance:
    """Distance from points to the union of the source chains (their adaptive polylines),
    exact where it is below ``reach`` and ``inf`` elsewhere.

    The segments are bucketed in a grid of square cells of side ``c >= reach``, each segment
    in every cell its bounding box meets. A segment within ``reach`` of a point meets the
    ``3 x 3`` cells about the point's cell, so the points of each cell are searched against
    those buckets only: the minimum over them is the minimum over all segments whenever it
    is below ``reach``."""

    def __init__(self, chains, tol, reach):
        segs = []
        for ch in chains:
            for s in ch.samples(tol):
                segs.append(np.column_stack([s.P[:-1], s.P[1:]]))
        self.seg = np.vstack(segs)
        A, B = self.seg[:, :2], self.seg[:, 2:]
        self.lo = np.minimum(A, B).min(axis=0)
        span = float((np.maximum(A, B).max(axis=0) - self.lo).max())
        self.cell = max(float(reach), span / GRID_CELLS)
        c0, c1 = (np.floor((f(A, B) - self.lo) / self.cell).astype(int) for f in (np.minimum, np.maximum))
        self.cells = np.floor(span / self.cell).astype(int) + 1  # cells along each axis
        nx, ny = (c1 - c0 + 1).T
        count = nx * ny
        seg = np.repeat(np.arange(len(count)), count)
        local = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        key = self._key(c0[seg, 0] + local // ny[seg], c0[seg, 1] + local % ny[seg])
        order = np.argsort(key, kind="stable")
        self.keys, self.bucket = key[order], seg[order]
        A, AB = self.seg[:, :2], self.seg[:, 2:] - self.seg[:, :2]
        self._ax, self._ay, self._bx, self._by = A[:, 0], A[:, 1], AB[:, 0], AB[:, 1]
        self._inv = 1.0 / np.maximum(np.einsum("ij,ij->i", AB, AB), 1e-300)
        # squared distances overflow beyond about 1e154: hypot then (slower, same value)
        self._huge = float(np.abs(self.seg).max()) + float(reach) > 1e150

    def _candidates(self, keys):
        """Start and count, in the sorted buckets, of the 3 x 3 cells about the cells ``keys``."""
        around = keys[:, None] + np.array([dx * (self.cells + 2) + dy for dx in (-1, 0, 1) for dy in (-1, 0, 1)])
        start = np.searchsorted(self.keys, around, side="left")
        return start, np.searchsorted(self.keys, around, side="right") - start

    def _key(self, ix, iy):
        return (ix + 1) * (self.cells + 2) + (iy + 1)

    def __call__(self, q):
        q = np.asarray(q, float).reshape(-1, 2)
        out = np.full(len(q), np.inf)
        c = np.floor((q - self.lo) / self.cell)
        near = np.all((c >= -1) & (c <= self.cells), axis=1)  # the others are beyond reach
        idx = np.nonzero(near)[0]
        if not len(idx):
            return out
        # the points grouped by cell: each group against the segments of its 3 x 3 cells
        keys = self._key(*c[idx].astype(int).T)
        order = np.argsort(keys, kind="stable")
        cells, first, members = np.unique(keys[order], return_index=True, return_counts=True)
        start, count = self._candidates(cells)
        for cell in range(len(cells)):
            n = count[cell]
            if not n.sum():
                continue
            s0 = start[cell][n > 0]
            n = n[n > 0]
            pos = np.repeat(s0 - np.cumsum(n) + n, n) + np.arange(n.sum())
            seg = np.unique(self.bucket[pos])
            rows = idx[order[first[cell]:first[cell] + members[cell]]]
            step = max(1, PAIR_BLOCK // len(seg))
            for k in range(0, len(rows), step):
                part = rows[k:k + step]
                out[part] = self._distance(q[part], seg)
        return out

    def _distance(self, q, seg):
        """Distances (points,) from ``q`` to the nearest of the segments ``seg``:
        ``|q - A - u AB|`` with ``u`` the clamped foot parameter."""
        bx, by = self._bx[seg], self._by[seg]
        dx = q[:, 0:1] - self._ax[seg]
        dy = q[:, 1:2] - self._ay[seg]
        u = np.clip((dx * bx + dy * by) * self._inv[seg], 0.0, 1.0)
        dx -= u * bx
        dy -= u * by
        if self._huge:
            return np.hypot(dx, dy).min(axis=1)
        dx *= dx
        dy *= dy
        dx += dy
        return np.sqrt(dx.min(axis=1))


class SharpDistance:
    """``SourceDistance`` with the miter wedges ``(C, a, m, b)`` counted as nearer than ``d``."""

    def __init__(self, source, wedges, distance):
        self.source, self.distance = source, distance
        self.kites = np.array(wedges, dtype=float).reshape(-1, 4, 2)

    def __call__(self, q):
        out = self.source(q)
        if not len(self.kites):
            return out
        q = np.asarray(q, float).reshape(-1, 2)
        K = self.kites
        edges = np.roll(K, -1, axis=1) - K  # C->a, a->m, m->b, b->C
        turn = np.sign(np.cross(edges[:, 0], edges[:, 1]))  # the kite's orientation
        block = max(1, int(2e6 // (4 * len(K))))
        for k in range(0, len(q), block):
            rel = q[k:k + block, None, None, :] - K[None]  # (points, kites, 4, 2)
            side = np.cross(edges[None], rel) * turn[None, :, None]  # > 0: inner side of each edge
            inside = np.all(side > 0, axis=2)
            legs = side[:, :, 1:3] / np.linalg.norm(edges[:, 1:3], axis=2)[None]
            depth = np.where(inside, legs.min(axis=2), 0.0).max(axis=1)
            out[k:k + block] = np.minimum(out[k:k + block], self.distance - depth)
        return out


def keep_tolerance(tol, distance):
    """How far below ``d`` a trimmed point's distance to the source may be (both polylines
    are within tol/4 of their curves)."""
    return max(0.5 * tol, 1e-12 * distance)
