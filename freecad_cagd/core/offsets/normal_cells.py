"""The grid cells where a double normal may pass, found block by block.

For grid points ``P_i`` with unit tangents ``T_i`` let ``g[i, j] = (P_j - P_i) . T_i``. A pair
``(a, b)`` is a double normal when ``g(a, b) = 0`` and ``g(b, a) = 0``; the cell ``(i, j)``
(grid points ``i, i + 1`` by ``j, j + 1``) may hold one when ``g`` takes both signs on its four
corners and so does ``g`` on the four corners of the cell ``(j, i)``.

Testing every cell costs ``n^2`` values (half a million on a 700-point grid, where a handful of
cells pass). Instead the points are cut into blocks of ``BLOCK`` cells. For a point ``i`` and a
block ``c`` whose points lie in the box of centre ``m`` and half-sizes ``(h_x, h_y)``,

    ``g[i, j] = P_j . T_i - P_i . T_i``  lies in  ``m . T_i - P_i . T_i +- (h_x |T_ix| + h_y |T_iy|)``

for every ``j`` of ``c`` (the extremes of a linear function on a box), so ``n x blocks`` bounds
give the range of ``g`` over each pair of blocks. Only the pairs of blocks whose ranges hold 0
both ways round (each widened by ``MARGIN`` of the coordinates' scale, which covers the
rounding of the values) are tested cell by cell, on the same values ``g`` as a full grid;
the others hold no sign change. Along a smooth curve that leaves the blocks on and next to
the diagonal (``g`` takes both signs wherever ``j`` passes ``i``) and those near true double
normals: a few percent of the grid.
"""
import numpy as np

BLOCK = 16  # cells per block
MARGIN = 1e-12  # widening of the block bounds, as a share of the largest |P| (rounding of g)


def sign_change_cells(P, T):
    """``(I, J)``: the cells ``(i, j)``, ``j >= i + 2`` (off the diagonal and its neighbours, where
    ``g`` vanishes at ``i = j`` up to rounding), of the grid ``P, T`` ((n, 2) each) where
    ``g`` changes sign on the corners of ``(i, j)`` and of ``(j, i)`` (module docstring), row
    by row (``I`` then ``J`` increasing)."""
    n = len(P)
    if n < 2:
        return np.zeros(0, int), np.zeros(0, int)
    c = np.einsum("ik,ik->i", P, T)  # P_i . T_i
    starts = np.arange(0, n - 1, BLOCK)
    pts = np.minimum(starts[:, None] + np.arange(BLOCK + 1)[None, :], n - 1)  # each block's points
    box_lo, box_hi = P[pts].min(axis=1), P[pts].max(axis=1)  # (nb, 2)
    mid, half = 0.5 * (box_lo + box_hi), 0.5 * (box_hi - box_lo)
    slack = np.abs(T) @ half.T + MARGIN * max(float(np.abs(P).max()), 1e-300)  # (n, nb)
    centre = T @ mid.T - c[:, None]
    lo = np.minimum.reduceat(centre - slack, starts, axis=0)  # over the points of each row block;
    hi = np.maximum.reduceat(centre + slack, starts, axis=0)  # reduceat's last block ends at n,
    lo = np.minimum(lo, (centre - slack)[pts[:, -1]])  # so the point a block shares with the
    hi = np.maximum(hi, (centre + slack)[pts[:, -1]])  # next is taken in as well
    holds = (lo <= 0) & (hi >= 0)  # (row block, column block)
    bi, bj = np.nonzero(np.triu(holds & holds.T))
    if not len(bi):
        return np.zeros(0, int), np.zeros(0, int)
    rows, cols = pts[bi], pts[bj]  # (m, B + 1)
    G = T[rows] @ P[cols].transpose(0, 2, 1) - c[rows][:, :, None]  # g[row, col]
    H = T[cols] @ P[rows].transpose(0, 2, 1) - c[cols][:, :, None]  # g[col, row]
    change = _cell_changes(G) & _cell_changes(H).transpose(0, 2, 1)
    m, a, b = np.nonzero(change)
    I, J = starts[bi[m]] + a, starts[bj[m]] + b
    keep = (I < n - 1) & (J < n - 1) & (J >= I + 2)
    I, J = I[keep], J[keep]
    order = np.argsort(I * n + J)
    return I[order], J[order]


def _cell_changes(G):
    """Per block (m, B + 1, B + 1) of values at cell corners: (m, B, B), whether a cell's four
    corners hold a value >= 0 and one <= 0."""
    up, down = G >= 0, G <= 0
    up, down = up[:, :-1] | up[:, 1:], down[:, :-1] | down[:, 1:]
    return (up[:, :, :-1] | up[:, :, 1:]) & (down[:, :, :-1] | down[:, :, 1:])
