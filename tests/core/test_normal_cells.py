"""The block-pruned sign-change cells of the double-normal search against every cell of the grid.

Truth: ``g[i, j] = (P_j - P_i) . T_i`` evaluated on the whole n x n grid and every cell tested
directly (``g`` takes both signs on its corners, and on those of the transposed cell), off the
diagonal and its neighbours. Grids:
a circle (a whole family of double normals), an ellipse, two parallel segments facing each
other, a wiggly closed curve and random walks (fixed seeds), with grid sizes that leave a
partial last block. The parameters are jittered (fixed seed): on an exactly symmetric grid some
``g`` are zero up to rounding, and their sign is then the rounding of the formula used.
"""
import math

import numpy as np
import pytest

from freecad_cagd.core.offsets.normal_cells import BLOCK, sign_change_cells


def brute_cells(P, T):
    g = np.array([[(P[j] - P[i]) @ T[i] for j in range(len(P))] for i in range(len(P))])
    up, down = g >= 0, g <= 0
    up, down = up[:-1] | up[1:], down[:-1] | down[1:]
    change = (up[:, :-1] | up[:, 1:]) & (down[:, :-1] | down[:, 1:])
    change &= change.T
    return {(i, j) for i, j in zip(*np.nonzero(change)) if j >= i + 2}


def tangents(P, closed):
    D = np.gradient(np.vstack([P[-2:-1], P, P[1:2]]) if closed else P, axis=0)
    D = D[1:-1] if closed else D
    return D / np.hypot(*D.T)[:, None]


def curve(name, n):
    t = np.linspace(0.0, 2 * math.pi, n) + np.random.default_rng(n).uniform(0, 1e-3, n)
    if name == "circle":
        return np.column_stack([3 * np.cos(t), 3 * np.sin(t)]), True
    if name == "ellipse":
        return np.column_stack([5 * np.cos(t), 2 * np.sin(t)]), True
    if name == "wiggle":
        r = 4 + 0.8 * np.cos(7 * t)
        return np.column_stack([r * np.cos(t), r * np.sin(t)]), True
    if name == "parallel":
        m = n // 2
        s = np.linspace(0.0, 10.0, m)
        return np.vstack([np.column_stack([s, np.zeros(m)]),
                          np.column_stack([s[::-1] + 0.37, np.full(n - m, 2.0)[:m]])]), False
    rng = np.random.default_rng(int(name[4:]))
    return np.cumsum(rng.normal(size=(n, 2)), axis=0), False


@pytest.mark.parametrize("name", ["circle", "ellipse", "wiggle", "parallel", "walk1", "walk2", "walk3"])
@pytest.mark.parametrize("n", [2, BLOCK + 1, 3 * BLOCK + 5, 201])
def test_block_pruned_cells_are_every_cell_of_the_full_grid(name, n):
    P, closed = curve(name, n)
    n = len(P)
    T = tangents(P, closed)
    I, J = sign_change_cells(P, T)
    got = list(zip(I.tolist(), J.tolist()))
    assert got == sorted(got)  # row by row
    assert set(got) == brute_cells(P, T)
    if name in ("circle", "ellipse") and n > 100:
        assert len(got) > 0  # the diameters pass through cells
