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
    def bern(c):
        return _power_to_bernstein_matrix(c.shape[0] - 1) @ c @ _power_to_bernstein_matrix(c.shape[1] - 1).T
    b1, b2 = bern(g1)[None], bern(g2)[None]
    lo = np.zeros((1, 2))
    size = 1.0
    while True:
        keep = _keep(b1) & _keep(b2)
        b1, b2, lo = b1[keep], b2[keep], lo[keep]
        if not len(lo) or size <= min_box or len(lo) > 4096:
            break
        half = 0.5 * size
        for axis, col in ((1, 0), (2, 1)):
            l1, r1 = _split_batch(b1, axis)
            l2, r2 = _split_batch(b2, axis)
            shift = np.zeros(2)
            shift[col] = half
            b1, b2 = np.concatenate([l1, r1]), np.concatenate([l2, r2])
            lo = np.concatenate([lo, lo + shift])
        size = half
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
    b = _power_to_bernstein_matrix(c.shape[0] - 1) @ c @ _power_to_bernstein_matrix(c.shape[1] - 1).T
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
