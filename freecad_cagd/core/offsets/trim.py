"""Trimmed d-offsets: the boundary of ``{q : dist(q, C) >= d}`` on the chosen side(s).

The raw offset ``O = P + s d N`` (``core.offsets.pieces``) of a curve ``C`` develops

* *local* self-intersections: where ``d`` exceeds the radius of curvature on that
  side, ``O' = P'(1 - s d k)`` changes direction; the offset gets two cusps and a
  swallowtail loop between them;
* *global* ones: where two parts of ``C`` are closer than ``2d`` their offsets cross.

Every point of ``O`` is at distance *at most* ``d`` from ``C`` (it is at distance
``d`` from its own foot point), and the points of ``O`` at distance *exactly* ``d``
make up the boundary of the dilation ``{dist >= d}``. So the offset is trimmed by:

1. building, per chain of pieces and side, the raw offset polyline with its joins at
   corners (``offsets.raw``);
2. cutting all raw polylines at all their mutual intersections (``offsets.intersect``);
3. keeping the pieces between cuts whose points are at distance ``>= d - tol`` from
   the source (``offsets.distance``), dropping the rest (a piece whose probes disagree is
   cut where its distance passes ``d - tol/2`` next to points below ``d - tol``);
4. joining the kept pieces at the cut points they share (``offsets.assemble``): those
   points are the corners of the offset (where two trims meet). Closed input gives
   closed output.
"""
import math

import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.offsets.assemble import assemble
from freecad_cagd.core.offsets.distance import SharpDistance, SourceDistance, keep_tolerance
from freecad_cagd.core.offsets.intersect import crossing_cuts
from freecad_cagd.core.offsets.limits import SourceExtent, offset_tolerance
from freecad_cagd.core.offsets.raw import JOINS, SIDES, EndCircle, raw_offset_paths


def _slice(path, start, end):
    """Points and segment runs of ``path`` from position ``start`` to ``end`` > ``start``
    (position = segment index + fraction; beyond the last segment it wraps around, closed paths)."""
    m = len(path.V) - 1
    i0, i1 = int(math.floor(start)), int(math.floor(end))
    pts, runs, pos = [_at(path, start)], [], [start]
    for i in range(i0 + 1, i1 + 1):
        runs.append(path.seg_run[(i - 1) % m])
        pts.append(path.V[i % m])
        pos.append(float(i))
    if end > i1 or i1 == i0:
        runs.append(path.seg_run[i1 % m])
        pts.append(_at(path, end))
        pos.append(end)
    return np.array(pts), np.array(runs, dtype=int), np.array(pos)


def _at(path, pos):
    m = len(path.V) - 1
    i = int(math.floor(pos)) % m
    a = pos - math.floor(pos)
    return path.V[i] + a * (path.V[i + 1] - path.V[i])


class _Sub:
    """A piece of a raw path between two cuts (or path ends): its points, the run of each
    segment and the path position (segment index + fraction) of each point."""

    def __init__(self, path_id, pts, runs, n0, n1, seq, next_seq, loop=False, pos=None):
        self.path_id, self.pts, self.runs, self.n0, self.n1 = path_id, pts, runs, n0, n1
        self.seq, self.next_seq, self.loop = seq, next_seq, loop
        self.pos = np.arange(len(pts), dtype=float) if pos is None else pos


def _split(paths, cuts):
    subs = []
    for k, (path, c) in enumerate(zip(paths, cuts)):
        m = len(path.V) - 1
        if not c:
            subs.append(_Sub(k, path.V.copy(), path.seg_run.copy(), None, None, 0, None, path.closed))
            continue
        if path.closed:
            for n in range(len(c)):
                s0, node0, X0 = c[n]
                s1, node1, X1 = c[(n + 1) % len(c)]
                if n == len(c) - 1:
                    s1 += m
                pts, runs, pos = _slice(path, s0, s1)
                pts[0], pts[-1] = X0, X1
                subs.append(_Sub(k, pts, runs, node0, node1, n, (n + 1) % len(c), pos=pos))
        else:
            bounds = [(0.0, None, path.V[0])] + c + [(float(m), None, path.V[-1])]
            for n in range(len(bounds) - 1):
                s0, node0, X0 = bounds[n]
                s1, node1, X1 = bounds[n + 1]
                if s1 >= m:
                    pts = np.vstack([_at(path, s0)[None], path.V[int(math.floor(s0)) + 1:]])
                    runs = path.seg_run[int(math.floor(s0)):]
                    pos = np.concatenate([[s0], np.arange(int(math.floor(s0)) + 1, m + 1, dtype=float)])
                else:
                    pts, runs, pos = _slice(path, s0, s1)
                pts[0], pts[-1] = X0, X1
                subs.append(_Sub(k, pts, runs, node0, node1, n, n + 1, pos=pos))
    return subs


def _probe_points(pts):
    """Up to 7 points spread over the interior of a polyline (by arc length)."""
    L = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    if L[-1] == 0:
        return pts[:1]
    s = L[-1] * np.linspace(0.1, 0.9, 7)
    return np.column_stack([np.interp(s, L, pts[:, 0]), np.interp(s, L, pts[:, 1])])


def trim(paths, dist, distance, tol, cutters=(), circles=()):
    """Cut the raw paths at their crossings and keep the pieces at distance >= d - tol.

    ``cutters`` (raw paths) and ``circles`` (``raw.EndCircle``) only cut and are never kept
    (so their crossings with each other are not sought). That cutting is complete: the boundary of
    the near set ``{q : dist(q, C) < d}`` is made of points at distance exactly ``d``
    whose nearest source point is either a smooth point ``P`` of a piece (the point is
    then ``P + s d N`` on the raw offset of one side, joins included) or an end of an
    open chain (the point is on the circle of radius ``d`` about it). So when the paths,
    cutters and circles hold the raw offsets of *both* sides and the circles about the open
    ends, a piece between two cuts never crosses that boundary: it lies wholly in the
    near set or wholly outside it (touching it at most), and 7 probes over its interior
    decide it. (At a corner the nearest point may be the corner itself only on the convex
    side, where the join is the boundary: the round join's arc of that circle, or the sharp
    join's miter, whose kite ``dist`` counts as near.) A piece that touches the boundary
    where it meets another raw offset without crossing it has probes on both sides, or an end
    clearly inside the near set while a probe is outside it (the probes span 10 % to 90 % of it:
    a raw offset folding back at a cusp can dip in beyond the last); it is cut where its
    distance passes ``d`` (``_far_parts``)."""
    every = list(paths) + list(cutters)
    cuts = crossing_cuts(every, distance, circles, live=len(paths))
    subs = [sub for sub in _split(every, cuts) if sub.path_id < len(paths) and len(sub.pts) >= 2]
    keep = keep_tolerance(tol, distance)
    floor, clear = distance - keep, distance - 2 * keep
    kept = []
    for sub in subs:
        budget.check("trimming the offset")
        values = dist(np.vstack([_probe_points(sub.pts), sub.pts[[0, -1]]]))  # 7 probes (or 1), the ends
        probes = values[:-2]
        if (probes >= floor).any() and (values < clear).any():
            kept += _far_parts(_densified(sub, distance), dist, floor, clear)
        elif np.median(probes) >= floor:
            kept.append(sub)
    return assemble(every, kept)


def _densified(sub, distance):
    """``sub`` with points inserted on its segments so that none is longer than ``d / 8`` nor than
    1/64 of the piece, unless that is below 1/4096 of it (about 4096 steps at most): a straight
    stretch of a raw offset is one segment whatever its length, and the near set may dip into
    its middle."""
    steps = np.hypot(*np.diff(sub.pts, axis=0).T)
    total = float(steps.sum())
    if total == 0:
        return sub
    step = max(min(distance / 8.0, total / 64.0), total / 4096.0)
    counts = np.maximum(np.ceil(steps / step).astype(int), 1)
    seg = np.repeat(np.arange(len(steps)), counts)
    frac = (np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)) / counts[seg]
    pts = np.vstack([sub.pts[seg] + frac[:, None] * (sub.pts[seg + 1] - sub.pts[seg]), sub.pts[-1:]])
    pos = np.concatenate([sub.pos[seg] + frac * (sub.pos[seg + 1] - sub.pos[seg]), sub.pos[-1:]])
    return _Sub(sub.path_id, pts, sub.runs[seg], sub.n0, sub.n1, sub.seq, sub.next_seq, sub.loop, pos)


def _far_parts(sub, dist, floor, clear):
    """The parts at distance ``>= floor`` of a piece with probes on both sides of the near set's
    boundary (some at ``floor`` or more, some below ``clear``, well inside it).

    A piece between two cuts lies on one side of that boundary unless it meets it without
    crossing a raw path there (it touches another raw offset, or runs along one without a cut).
    Such a piece (``_densified`` first) is cut where its distance passes ``floor`` next to each
    vertex below ``clear``: on the segment between that vertex and its neighbour, by bisection
    (40 halvings, all segments together), or at the neighbour itself when it lies in the band below ``floor``; each run of
    vertices not below ``clear`` becomes a piece of its own, its ends there free (shared with no
    other piece). The band between ``clear`` and ``floor`` is the polylines' own error: a dip
    into it cuts nothing. On a closed path without cuts the runs through its seam are one piece
    (positions beyond the last vertex continue from it, as ``offset_curves`` reads them)."""
    values = dist(sub.pts)
    far = values >= clear
    m = len(far) - 1  # segments
    edges = np.flatnonzero(far[1:] != far[:-1])  # segment i joins a vertex below clear to one not
    f = np.where(far[edges], 0.0, 1.0)  # the fraction of each at its far vertex
    band = values[edges + (~far[edges]).astype(int)] < floor  # that far vertex lies in the band: cut at it
    near_end, far_end = 1.0 - f, f.copy()
    a, b = sub.pts[edges], sub.pts[edges + 1]
    for _ in range(40 if len(edges) else 0):  # all the segments' bisections together
        mid = 0.5 * (near_end + far_end)
        up = dist(a + mid[:, None] * (b - a)) >= floor
        far_end, near_end = np.where(up, mid, far_end), np.where(up, near_end, mid)
    cut = dict(zip(edges.tolist(), np.where(band, f, far_end)))

    def crossing(k):  # the point and path position where segment k passes floor
        return (sub.pts[k] + cut[k] * (sub.pts[k + 1] - sub.pts[k]),
                sub.pos[k] + cut[k] * (sub.pos[k + 1] - sub.pos[k]))
    starts = np.flatnonzero(far & ~np.concatenate([[False], far[:-1]]))
    stops = np.flatnonzero(far & ~np.concatenate([far[1:], [False]]))
    out = []
    for i, j in zip(starts.tolist(), stops.tolist()):  # the far runs of vertices i..j
        pts, pos, runs = list(sub.pts[i:j + 1]), list(sub.pos[i:j + 1]), list(sub.runs[i:j])
        if i > 0:  # a vertex below clear before it
            x, t = crossing(i - 1)
            pts, pos, runs = [x] + pts, [t] + pos, [sub.runs[i - 1]] + runs
        if j < m:  # and after it
            x, t = crossing(j)
            pts, pos, runs = pts + [x], pos + [t], runs + [sub.runs[j]]
        if len(pts) >= 2:
            out.append(_Sub(sub.path_id, np.array(pts), np.array(runs, dtype=int), sub.n0 if i == 0 else None,
                            sub.n1 if j == m else None, sub.seq, sub.next_seq if j == m else None,
                            pos=np.array(pos)))
    if sub.loop and len(out) > 1 and far[0] and far[m]:  # a closed path's runs through its seam are one
        last, first = out.pop(), out.pop(0)
        period = sub.pos[-1] - sub.pos[0]  # the path's segments: its positions run once round
        out.append(_Sub(sub.path_id, np.vstack([last.pts, first.pts[1:]]), np.concatenate([last.runs, first.runs]),
                        last.n0, first.n1, last.seq, first.next_seq,
                        pos=np.concatenate([last.pos, first.pos[1:] + period])))
    return out


class OffsetResult:
    """Trimmed offset of a set of chains: ``chains`` (list of ``OffsetChain``), ``points``
    (offsets that degenerate to a single point, ``(component, side, (x, y))``),
    ``messages`` and ``tolerance`` (the one used: raised above the requested one only when
    ``offsets.limits`` says so, with a message)."""

    def __init__(self, chains, messages, distance, side, join, points=(), tolerance=None):
        self.chains, self.messages = chains, messages
        self.distance, self.side, self.join = distance, side, join
        self.points, self.tolerance = list(points), tolerance

    def polylines(self):
        return [pl for ch in self.chains for pl in ch.polylines()]

    def corners(self):
        return [c for ch in self.chains for c in ch.corners]


def check_distance(distance):
    """``distance`` as a float > 0 (``InputError`` for 0, negative, NaN or infinite)."""
    if isinstance(distance, (str, bytes)):
        raise InputError("offset distance must be a number, got the text %r" % (distance,))
    try:
        d = float(distance)
    except (TypeError, ValueError, OverflowError):
        raise InputError("offset distance must be a number, got %r" % (distance,))
    if not math.isfinite(d) or d <= 0:
        raise InputError("offset distance must be a finite number > 0, got %r" % (distance,))
    return d


def offset_chains(chains, distance, side="both", join="sharp", tol=1e-7, progress=None, critical=None):
    """The trimmed d-offset of the source chains on ``side`` ("left", "right", "both").

    ``critical``: the chains' ``critical.critical_distances`` on ``side``, if known. Where ``d``
    is below the first of them by more than its slack and the keep tolerance on every side, the
    raw offsets have neither joins (no corner) nor cusps, and the chains neither cross each other
    nor themselves, the raw offsets are the trimmed ones (``critical``'s module docstring): they
    are not cut, and a message says so.

    Before any offset is built, ``offsets.limits`` checks the tolerance against double
    resolution and the sample count at this distance (raising the tolerance, reported,
    when needed) and drops the inside of closed chains narrower than ``2 d`` (it vanishes).
    A raw offset that collapses within the tolerance (a circle offset inwards by its
    radius) is the single point it collapses to, if that point is at distance ``d``.
    The work budget (``core.budget``) is checked in every long loop. The pieces' notes
    (``Piece.note``: how a source was read) are among the messages.

    ``progress(done, total)``, if given, is called after each chain's raw offset and
    after the trimming (``total`` = chains + 1); it may raise to cancel."""
    d = check_distance(distance)
    if side not in SIDES:
        raise InputError("side must be one of %s, got %r" % (", ".join(SIDES), side))
    if join not in JOINS:
        raise InputError("join must be 'sharp' or 'round', got %r" % (join,))
    if isinstance(tol, bool) or not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InputError("tolerance must be a finite number > 0, got %r" % (tol,))
    if not chains:
        raise InputError("nothing to offset: the source has no curves")
    extent = SourceExtent(chains, tol)
    tol, messages = offset_tolerance(extent, d, tol)
    messages += sorted({p.note for chain in chains for p in chain.pieces if p.note})
    paths, owner = [], []
    report = progress or (lambda done, total: None)
    for c, chain in enumerate(chains):
        budget.check("raw offset of component %d" % c)
        sides = SIDES[side]
        if chain.closed and 1 in sides and d > extent.half_width(c) + tol:
            sides = tuple(s for s in sides if s != 1)
            messages.append(_vanished(c, "left", True, d, "d is more than half the component's width "
                                      "%g" % (2 * extent.half_width(c))))
        for p in raw_offset_paths(chain, sides, d, join, tol) if sides else ():
            paths.append(p)
            owner.append(c)
        report(c + 1, len(chains) + 1)
    dist = _LazyDistance(chains, tol, d, [w for p in paths for w in p.wedges])
    keep_tol = keep_tolerance(tol, d)
    points = []
    collapsed = _collapsed(paths, tol)
    for k in collapsed:
        centre = paths[k].V.mean(axis=0)
        name, inner = _side_name(paths[k]), chains[owner[k]].closed
        if dist(centre)[0] >= d - keep_tol:
            points.append((owner[k], name, tuple(float(v) for v in centre)))
            messages.append("component %d: the offset at distance %.12g on the %s side%s is the single "
                            "point (%.12g, %.12g): d is the radius of curvature of the whole "
                            "component (a circle of radius d offset to its centre)"
                            % (owner[k], d, name, " (the inside)" if inner and name == "left" else "",
                               centre[0], centre[1]))
        else:
            messages.append(_vanished(owner[k], name, inner, d, "it collapses within the tolerance "
                                      "to a point nearer than d"))
    live = [k for k in range(len(paths)) if k not in collapsed]
    paths, owner = [paths[k] for k in live], [owner[k] for k in live]
    if critical is not None and _untrimmed(paths, critical, d, keep_tol, extent):
        messages.append("d = %.9g is below the first critical distance (%s) and the offset has no corner or "
                        "cusp: the raw offset is the trimmed one, not cut"
                        % (d, ", ".join("%s %.9g" % (c["side"], c["first"]) if c["first"] is not None else
                                        "%s none" % c["side"] for c in critical)))
        result = assemble(paths, _split(paths, [[] for _ in paths]))
    else:
        result = trim(paths, dist, d, tol, *_cutters_and_circles(chains, d, side, join, tol, extent))
    report(len(chains) + 1, len(chains) + 1)
    messages += _vanished_messages(chains, paths, owner, result, d)
    return OffsetResult(result, messages, d, side, join, points, tol)


def _cutters_and_circles(chains, d, side, join, tol, extent):
    """What only cuts the raw paths in the trimming: the other side's raw offsets (not the inside
    of a closed chain narrower than ``2 d``) and the circles about the open ends (none for the
    closed tubes of both sides with round joins)."""
    capped = side == "both" and join == "round"  # open chains are then closed tubes
    circles = [] if capped else [EndCircle(P, d, tol) for chain in chains if not chain.closed
                                 for P in (chain.pieces[0].start(), chain.pieces[-1].end())]
    cutters = []
    other = tuple(s for s in SIDES["both"] if s not in SIDES[side])
    for c, chain in enumerate(chains if other else ()):  # the other side's raw offsets cut too
        if not (chain.closed and other == (1,) and d > extent.half_width(c) + tol):  # (no inside left)
            cutters += raw_offset_paths(chain, other, d, join, tol)
    return cutters, circles


class _LazyDistance:
    """The distance to the source (``SourceDistance``, with the miter kites of ``wedges``:
    ``SharpDistance``), built on its first call: an offset that is not cut asks for none."""

    def __init__(self, chains, tol, distance, wedges):
        self.args, self.wedges, self.fn = (chains, tol, distance), wedges, None

    def __call__(self, pts):
        if self.fn is None:
            fn = SourceDistance(*self.args)
            self.fn = SharpDistance(fn, self.wedges, self.args[2]) if self.wedges else fn
        return self.fn(pts)


def _untrimmed(paths, critical, distance, keep_tol, extent):
    """Whether ``distance`` lies below every side's first critical distance by more than its slack
    and ``keep_tol``, no side has a concave corner, the raw ``paths`` are offsets of pieces only
    (no join: no corner) without cusps, and the source chains cross neither each other nor
    themselves (``extent.crossing``, asked last: it costs a crossing search)."""
    return all(c["first"] is None or distance < c["first"] - max(c["first_slack"], keep_tol) for c in critical) \
        and not any(c["concave_corners"] for c in critical) \
        and all(kind == "piece" for p in paths for kind, _piece, _side in p.runs) \
        and not any(p.cusps for p in paths) and not extent.crossing()


def _collapsed(paths, tol):
    """Indices of the raw paths that lie within ``tol`` of one point."""
    return [k for k, p in enumerate(paths) if np.ptp(p.V, axis=0).max() <= tol]


def _side_name(path):
    sides = sorted({r[2] for r in path.runs if r[2]})
    return "/".join("left" if s > 0 else "right" for s in sides) or "both"


def _vanished(component, name, closed, distance, why):
    inner = " (the inside)" if closed and name == "left" else ""
    return ("component %d: no offset at distance %.12g on the %s side%s: it vanishes (%s)"
            % (component, distance, name, inner, why))


def _vanished_messages(chains, paths, owner, result, distance):
    """Messages for the (component, side) pairs whose offset was trimmed away entirely."""
    survivors = set().union(*(ch.path_ids for ch in result))
    return [_vanished(owner[k], _side_name(path), chains[owner[k]].closed, distance,
                      "d is larger than the component allows there")
            for k, path in enumerate(paths) if k not in survivors]
