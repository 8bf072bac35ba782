"""Common zeros of two bivariate polynomials on [0, 1]^2 by Bernstein subdivision.

A box is dropped when the Bernstein coefficients of either polynomial on it have one
strict sign (convex hull property: no zero there); the boxes left are halved by de
Casteljau, breadth first and vectorised over a whole level, and the survivors are
polished by 2-D Newton. The result is approximate (float), with a flag saying whether
Newton settled in its box.
"""
import numpy as np

from freecad_cagd.core.poly.dense import bernstein_to_power_matrix, diff_s, diff_t, eval2

_INVERSES = {}
MAX_BOXES = 4096  # a pair with more boxes left than this stops refining them


def _power_to_bernstein_matrix(n):
    """Float matrix ``B`` with ``b = B @ a`` (Bernstein from power coefficients), cached."""
    if n not in _INVERSES:
        _INVERSES[n] = np.linalg.inv(bernstein_to_power_matrix(n))
    return _INVERSES[n]


def _split_batch(b, axis):
    """De Casteljau halving of a stack of Bernstein arrays ``b`` (k, n, m) along ``axis``
    (1 = s, 2 = t): returns (left, right) stacks."""
    b = np.moveaxis(b, axis, 1)
    n = b.shape[1]
    left, right = [b[:, 0]], [b[:, -1]]
    work = b
    for _ in range(n - 1):
        work = 0.5 * (work[:, :-1] + work[:, 1:])
        left.append(work[:, 0])
        right.append(work[:, -1])
    return np.moveaxis(np.stack(left, 1), 1, axis), np.moveaxis(np.stack(right[::-1], 1), 1, axis)


def _keep(b):
    """Boxes where the Bernstein coefficients (k, n, m) do not all have one strict sign."""
    flat = b.reshape(b.shape[0], -1)
    return ~(np.all(flat > 0, axis=1) | np.all(flat < 0, axis=1))


def common_zeros(g1, g2, min_box=1.0 / 1024):
    """Approximate common zeros in [0,1]^2 of two power-form polynomials.

    Breadth-first Bernstein subdivision, vectorised over all boxes of a level (boxes
    where G1 or G2 has one strict sign are dropped), down to boxes of ``min_box``;
    then Newton from each remaining box centre (the box centre itself when Newton
    does not settle in the box), duplicates merged. Returns [(s, t, converged,
    box size)]."""
    return common_zeros_of([(g1, g2)], min_box)[0]


def _bernstein(c):
    return _power_to_bernstein_matrix(c.shape[0] - 1) @ c @ _power_to_bernstein_matrix(c.shape[1] - 1).T


def common_zeros_of(pairs, min_box=1.0 / 1024):
    """:func:`common_zeros` of every pair ``(g1, g2)``: the pairs of one pair of shapes are
    subdivided together (each box keeps its pair's index; a pair with more than
    ``MAX_BOXES`` boxes left stops refining at that size, as it would alone)."""
    out = [None] * len(pairs)
    groups = {}
    for k, (g1, g2) in enumerate(pairs):
        groups.setdefault((g1.shape, g2.shape), []).append(k)
    for members in groups.values():
        b1 = np.stack([_bernstein(pairs[k][0]) for k in members])
        b2 = np.stack([_bernstein(pairs[k][1]) for k in members])
        owner, lo, size = np.arange(len(members)), np.zeros((len(members), 2)), 1.0
        final = []  # (owner, lo, size) of the boxes Newton starts from
        while True:
            keep = _keep(b1) & _keep(b2)
            b1, b2, lo, owner = b1[keep], b2[keep], lo[keep], owner[keep]
            stop = np.bincount(owner, minlength=len(members)) > MAX_BOXES
            if size <= min_box:
                stop[:] = True
            done = stop[owner]
            final.append((owner[done], lo[done], size))
            b1, b2, lo, owner = b1[~done], b2[~done], lo[~done], owner[~done]
            if not len(lo):
                break
            half = 0.5 * size
            for axis, col in ((1, 0), (2, 1)):
                l1, r1 = _split_batch(b1, axis)
                l2, r2 = _split_batch(b2, axis)
                shift = np.zeros(2)
                shift[col] = half
                b1, b2 = np.concatenate([l1, r1]), np.concatenate([l2, r2])
                lo = np.concatenate([lo, lo + shift])
                owner = np.concatenate([owner, owner])
            size = half
        for j, k in enumerate(members):
            boxes = [(lo_[own == j], sz) for own, lo_, sz in final if np.any(own == j)]
            out[k] = _polished(pairs[k][0], pairs[k][1], *boxes[0]) if boxes else []
    return out


def _polished(g1, g2, lo, size):
    """Newton from the centres of the boxes ``lo`` (k, 2) of side ``size`` (see common_zeros)."""
    scale = np.abs(g1).max() + np.abs(g2).max()
    c = lo + 0.5 * size
    s, t = newton_polish(g1, g2, c[:, 0], c[:, 1])
    ok = ((np.abs(s - c[:, 0]) <= 2 * size) & (np.abs(t - c[:, 1]) <= 2 * size)
          & (np.abs(eval2(g1, s, t)) + np.abs(eval2(g2, s, t)) <= 1e-9 * scale))
    s, t = np.where(ok, s, c[:, 0]), np.where(ok, t, c[:, 1])
    out = []
    for p in zip(s, t, ok):
        if all(np.hypot(p[0] - q[0], p[1] - q[1]) > 1e-6 for q in out):
            out.append((float(p[0]), float(p[1]), bool(p[2]), size))
    return out


def one_signed(c):
    """True when the power form ``c`` has Bernstein coefficients of one strict sign on [0,1]^2."""
    b = _bernstein(c)
    return bool(np.all(b > 0) or np.all(b < 0))


def newton_polish(g1, g2, s, t):
    """2-D Newton on (G1, G2) = 0 from the points (s, t) (arrays); steps over 1e-2 stop a point."""
    s = np.array(s, dtype=float)
    t = np.array(t, dtype=float)
    d1s, d1t, d2s, d2t = diff_s(g1), diff_t(g1), diff_s(g2), diff_t(g2)
    live = np.ones(s.shape, bool)
    for _ in range(6):
        f1, f2 = eval2(g1, s, t), eval2(g2, s, t)
        a, b, c, d = eval2(d1s, s, t), eval2(d1t, s, t), eval2(d2s, s, t), eval2(d2t, s, t)
        det = a * d - b * c
        with np.errstate(all="ignore"):
            ds = (d * f1 - b * f2) / det
            dt = (a * f2 - c * f1) / det
        step_ok = np.isfinite(ds) & np.isfinite(dt) & (np.hypot(ds, dt) <= 1e-2)
        live &= step_ok
        s = np.where(live, s - np.where(live, ds, 0.0), s)
        t = np.where(live, t - np.where(live, dt, 0.0), t)
    return s, t
