"""Where the distance to the source drops below a level along polylines.

Along a polyline ``q(s)`` (``s`` its arc length) the distance ``f(s) = dist(q(s), C)``
to the source is continuous (1-Lipschitz). The set ``{s : f(s) < r}`` is a union of
intervals; they are found by sampling ``f`` at the vertices and at points at most
``h`` apart, then bisecting, between each pair of consecutive samples on either side of
``r``, for the point where ``f`` crosses ``r`` (``BISECTIONS`` halvings of the bracket).

What sampling can miss is bounded: ``{f < r}`` is the union of the open discs of radius
``r`` about the points of ``C``. A straight segment that comes within ``r - delta`` of
such a centre (``delta <= r``) crosses that disc along a chord of length
``2 sqrt(r^2 - (r - delta)^2) >= 2 sqrt(r delta)``; consecutive samples are at most ``h``
apart on each segment (vertices are samples), so one of them falls in the disc whenever
``2 sqrt(r delta) >= h``. With ``h = spacing(r, delta) = 2 sqrt(r delta)`` every stretch
where ``f`` goes below ``r - delta`` is found; shallower dips may not be.
"""
import math

import numpy as np

from freecad_cagd.core import budget

BISECTIONS = 40  # halvings of each bracket: its length shrinks by 2**-40
MAX_SAMPLES = 20_000_000  # distance samples the search may take


def spacing(level, depth):
    """The sample spacing ``2 sqrt(level depth)`` that finds every dip below ``level - depth``."""
    return 2.0 * math.sqrt(level * depth)


def arc_lengths(pts):
    """Cumulative arc length at the vertices of a polyline (0 at the first)."""
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])


def sample_count(polylines, h):
    """How many distance samples ``stretches_below`` takes along these polylines."""
    return int(sum(arc_lengths(pts)[-1] / h + len(pts) for pts in polylines))


def _samples(pts, L, h):
    """Arc lengths and points of the vertices plus points spaced at most ``h`` on each segment."""
    steps = np.maximum(np.ceil(np.diff(L) / h), 1).astype(int)
    seg = np.repeat(np.arange(len(steps)), steps)
    frac = (np.arange(steps.sum()) - np.repeat(np.cumsum(steps) - steps, steps)) / np.repeat(steps, steps)
    u = np.concatenate([frac, [1.0]])
    seg = np.concatenate([seg, [len(steps) - 1]])
    Q = pts[seg] + u[:, None] * (pts[seg + 1] - pts[seg])
    s = L[seg] + u * (L[seg + 1] - L[seg])
    return s, Q


def stretches_below(polylines, dist, level, h):
    """Per polyline, the arc-length intervals ``[(a, b), ...]`` where ``dist(q) < level``,
    found by samples at most ``h`` apart and bisection (``dist(points (k, 2)) -> (k,)``).
    An interval that reaches an end of its polyline starts (ends) there."""
    if level <= 0 or not polylines:
        return [[] for _ in polylines]
    budget.require_at_most(sample_count(polylines, h), MAX_SAMPLES, "distance samples along the raw offset pieces")
    lengths = [arc_lengths(pts) for pts in polylines]
    sampled = [_samples(pts, L, h) for pts, L in zip(polylines, lengths)]
    below = np.asarray(dist(np.vstack([Q for _, Q in sampled]))) < level
    cuts = np.cumsum([0] + [len(s) for s, _ in sampled])
    # brackets: consecutive samples on either side of the level (never across polylines)
    change = np.nonzero(below[1:] != below[:-1])[0]
    change = change[~np.isin(change + 1, cuts)]
    s_all = np.concatenate([s for s, _ in sampled])
    Q_all = np.vstack([Q for _, Q in sampled])
    inside = np.where(below[change], change, change + 1)  # the sample below the level
    outside = np.where(below[change], change + 1, change)
    Qi, Qo, si, so = Q_all[inside], Q_all[outside], s_all[inside], s_all[outside]
    for _ in range(BISECTIONS if len(change) else 0):
        budget.check("locating where the offset comes nearer than d")
        Qm, sm = 0.5 * (Qi + Qo), 0.5 * (si + so)
        low = np.asarray(dist(Qm)) < level
        Qi, si = np.where(low[:, None], Qm, Qi), np.where(low, sm, si)
        Qo, so = np.where(low[:, None], Qo, Qm), np.where(low, so, sm)
    crossing = 0.5 * (si + so)
    out = []
    for k, (s, _) in enumerate(sampled):
        lo, hi = cuts[k], cuts[k + 1]
        flags = below[lo:hi]
        mine = (change >= lo) & (change < hi)
        bounds = list(crossing[mine])
        if flags[0]:
            bounds.insert(0, s[0])
        if flags[-1]:
            bounds.append(s[-1])
        out.append(list(zip(bounds[0::2], bounds[1::2])))
    return out
