"""Exact trimming of a section to a face: split the untrimmed curves where they cross the
face's boundary, keep the pieces whose interior lies in the face.

The section of a face is the section of its surface (the *carriers*,
:mod:`freecad_cagd.core.sections.carrier`) restricted to the region its trimming loops
bound. The carriers leave the region exactly where the plane crosses the loops'
edges; those *crossings* are computed once per edge of the B-rep (roots of
``n . C(tau) - d`` on the edge's curve ``C``, by the document side) and carry a *key*
(which edge and root, or which vertex) and a match radius (the tolerance, or the
model's own edge/vertex tolerance where larger). Here:

1. each crossing is located on each carrier (``locate``) and kept where it lies within
   its radius of it;
2. the carrier is split at those parameters; each piece is classified by *one
   interior point* (its parameter midpoint) with ``contains(uv)`` -- no vertex of a
   polyline is ever tested, so no stretch between two outside samples is lost;
3. a crossing found at an end of the carrier that carries its own key (a turning
   point, an apex) names the same node: both keys are recorded as aliases;
4. a kept piece gets the crossing's point as its end (the same point, computed once,
   that the neighbouring face's piece gets) and the crossing's key, which is how pieces
   are joined across faces (:func:`freecad_cagd.core.sections.join.join_tagged`).

``drop(point)`` (optional) discards pieces whose interior point lies on an edge that is
itself in the plane: that edge is drawn once, by itself, not once per face.
"""
import numpy as np


class Crossing:
    """A point where the plane crosses the face's boundary: ``key`` (hashable), ``point`` (3,),
    ``radius`` (how far from a carrier it may lie and still end it)."""
    __slots__ = ("key", "point", "radius")

    def __init__(self, key, point, radius):
        self.key, self.point, self.radius = key, np.asarray(point, float), float(radius)


class Piece:
    """A trimmed section piece: ``points`` (k, 3), ``keys`` (start, end) (None: no B-rep node),
    ``closed`` (a whole closed carrier inside the face), ``gaps`` {key: distance} of
    the crossings that ended it (distance from the carrier to the crossing point),
    ``aliases`` [(key, key)]: keys that name one node (a carrier's own end key and a
    crossing found at that end); ``span`` (ta, tb): the carrier parameters it runs over
    (None: not cut from a carrier); ``chain``: its curve as a ``core.curves`` chain, or None."""
    __slots__ = ("points", "keys", "closed", "gaps", "aliases", "span", "chain")

    def __init__(self, points, keys, closed=False, gaps=None, aliases=(), span=None, chain=None):
        self.points, self.keys, self.closed, self.gaps = points, keys, closed, gaps or {}
        self.aliases = list(aliases)
        self.span, self.chain = span, chain


def _located(carrier, crossings, min_step):
    """Sorted [(t, crossing, distance)] of the crossings on ``carrier``; crossings closer
    than ``min_step`` in parameter are one (the first key wins)."""
    found = []
    for c in crossings:
        t, dist = carrier.locate(c.point, within=c.radius)
        if dist <= c.radius:
            found.append((t, c, dist))
    found.sort(key=lambda item: item[0])
    out = []
    for item in found:
        if out and (item[0] - out[-1][0] <= min_step or item[1].key == out[-1][1].key):
            continue
        out.append(item)
    if carrier.closed and len(out) > 1 and out[0][0] + carrier.period - out[-1][0] <= min_step:
        out.pop()
    return out


def split_carrier(carrier, crossings, contains, tol, drop=None):
    """Pieces of ``carrier`` inside the face (see the module docstring): list of Piece."""
    span = carrier.t1 - carrier.t0
    min_step = 1e-12 * max(span, 1e-300)
    located = _located(carrier, crossings, min_step)
    if carrier.closed and not located:
        mid = carrier.t0 + 0.5 * span
        if not contains(carrier.uv_at(mid)):
            return []
        pts = carrier.points(carrier.t0, carrier.t1, tol)
        if drop is not None and drop(pts[len(pts) // 2]):
            return []
        pts[-1] = pts[0]
        return [Piece(pts, (None, None), closed=True, span=(carrier.t0, carrier.t1))]
    aliases = []
    if carrier.closed:
        breaks = [(t, c.key, c.point, d) for t, c, d in located]
        breaks.append((breaks[0][0] + carrier.period,) + breaks[0][1:])
    else:
        breaks = ([(carrier.t0, carrier.start_key, None, 0.0)] + [(t, c.key, c.point, d) for t, c, d in located]
                  + [(carrier.t1, carrier.end_key, None, 0.0)])
        for t_end, key in ((carrier.t0, carrier.start_key), (carrier.t1, carrier.end_key)):
            if key is None:
                continue
            end = carrier.point_at(t_end)
            aliases += [(key, c.key) for t, c, d in located if np.linalg.norm(c.point - end) <= c.radius]
    out = []
    for (ta, ka, xa, ga), (tb, kb, xb, gb) in zip(breaks[:-1], breaks[1:]):
        if tb - ta <= min_step:
            continue
        if not contains(carrier.uv_at(0.5 * (ta + tb))):
            continue
        pts = carrier.points(ta, tb, tol)
        if xa is not None:
            pts[0] = xa
        if xb is not None:
            pts[-1] = xb
        if drop is not None and drop(pts[len(pts) // 2] if len(pts) > 2 else 0.5 * (pts[0] + pts[-1])):
            continue
        gaps = {k: g for k, x, g in ((ka, xa, ga), (kb, xb, gb)) if x is not None}
        out.append(Piece(pts, (ka, kb), gaps=gaps, aliases=aliases, span=(ta, tb)))
    return out
