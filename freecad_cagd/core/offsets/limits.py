"""Limits of a d-offset known before it is computed: resolution, sample count, vanishing sides.

Three facts about the source chains at distance ``d`` are cheap to know from their
samples at ``d = 0`` (which the trimming needs anyway) and decide what the offset
costs before any raw offset is built:

* **Resolution.** An offset point ``O = P + s d N`` is computed in double precision:
  its rounding error is a few ``eps (|P| + d)``. A tolerance below
  ``RESOLUTION_FACTOR * eps * (|P|max + d)`` cannot be honoured, so the tolerance used
  is raised to that floor (and the result says so).
* **Sample count.** Where the distance dominates, a chord of the offset over an
  interval on which the normal turns by ``theta`` sags by about ``d theta^2 / 8``; the
  sampler keeps it below ``tol / 4``, i.e. ``theta <= sqrt(2 tol / d)``. With ``Theta``
  the total absolute turning of the source (its normals plus its corners, plus a full
  turn per open chain for end caps) the raw offset needs about
  ``2 Theta sqrt(d / (2 tol))`` samples more than the source itself (the factor 2:
  interval halving overshoots by up to two), one sampling serving both sides. Above
  ``MAX_EXTRA_SAMPLES`` the tolerance is raised to the value at which the estimate meets
  the limit, ``tol' = 2 d Theta^2 / MAX^2`` (reported): an offset by ``1e6`` of a unit
  circle is a circle of radius ``1e6 + 1`` within ``2e-3``, i.e. ``2e-9`` of its size,
  instead of ``2e7`` chords at ``1e-7``. A source whose own sampling exceeds
  ``MAX_SOURCE_SAMPLES`` is refused (``budget.require_at_most``).
* **Vanishing inside.** A point inside a closed curve lying in a box of width ``w`` and
  height ``h`` is within ``min(w, h) / 2`` of the curve (the horizontal and vertical
  lines through it meet the curve on both sides), so for ``d`` above that the inside
  offset of a closed chain is empty: it is reported as vanishing without being built.
"""
import math

import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.geom2d import turn_angle
from freecad_cagd.core.offsets.intersect import is_simple_open, segment_intersections

RESOLUTION_FACTOR = 1000.0
MAX_SOURCE_SAMPLES = 500_000   # samples of the source at the tolerance (refused above)
MAX_EXTRA_SAMPLES = 200_000    # samples the distance adds (the tolerance is raised above)
EPS = np.finfo(float).eps


class SourceExtent:
    """What the limits need of the source chains, from their samples at ``tol`` (``d = 0``):
    per chain the bounding box and the total absolute turning; the sample count."""

    def __init__(self, chains, tol):
        self.boxes, self.turning, self._points, self._crossing = [], [], [], {}
        self.samples = 0
        for chain in chains:
            budget.check("sampling the offset's source")
            samples = chain.samples(tol)
            P = np.vstack([s.P for s in samples])
            self._points.append((P, chain.closed))
            self.boxes.append((P.min(axis=0), P.max(axis=0)))
            self.samples += len(P)
            turn = sum(s.turning() for s in samples)
            ends = [(a.N[-1], b.N[0]) for a, b in zip(samples, samples[1:] + samples[:1])]
            corners = ends if chain.closed else ends[:-1]
            turn += sum(abs(turn_angle(_tangent(n0), _tangent(n1))) for n0, n1 in corners)
            self.turning.append(turn + (0.0 if chain.closed else 2.0 * math.pi))
        self.coordinate_max = max(float(np.abs(np.vstack(box)).max()) for box in self.boxes)

    def half_width(self, k):
        """Half the smaller side of chain ``k``'s box: the inside of a closed chain has no
        point farther than this from the chain (along the box's shorter side a line through
        an inside point meets the chain on both sides within the box). That holds for a
        simple closed chain only: one that crosses itself has lobes turning both ways, so its
        left is not one bounded inside, and ``inf`` is returned."""
        lo, hi = self.boxes[k]
        return math.inf if self.crosses_itself(k) else 0.5 * float(np.min(hi - lo))

    def crossing(self):
        """Whether any chains' samples cross each other or themselves (found once): where they
        do, the offsets meet at every ``d > 0`` (a figure eight's lobes at its double point)."""
        if "all" not in self._crossing:
            polylines = [_polyline(P, closed) for P, closed in self._points]
            # open chains each turning less than pi whose boxes are apart: no crossing
            self._crossing["all"] = not (all(is_simple_open(p) for p in polylines) and self._boxes_apart()) and \
                bool(segment_intersections(polylines))
        return self._crossing["all"]

    def _boxes_apart(self):
        """Whether no two chains' boxes meet (each pair is apart along some axis)."""
        lo, hi = (np.array([box[k] for box in self.boxes]) for k in (0, 1))
        apart = ((hi[:, None] < lo[None]) | (hi[None] < lo[:, None])).any(axis=2)
        return bool(apart[np.triu_indices(len(self.boxes), 1)].all())

    def crosses_itself(self, k):
        """Whether chain ``k``'s samples (within tol of it) cross each other (found once)."""
        if k not in self._crossing:
            self._crossing[k] = self._find_crossing(*self._points[k])
        return self._crossing[k]

    @staticmethod
    def _find_crossing(P, closed):
        polyline = _polyline(P, closed)
        return len(polyline.V) >= 3 and bool(segment_intersections([polyline]))


def _polyline(P, closed):
    """The samples ``P`` of a chain as a ``_Polyline``: repeated points dropped, a closed one
    ending on its first point."""
    keep = np.concatenate([[True], np.any(np.diff(P, axis=0) != 0, axis=1)])
    P = P[keep]
    if closed and len(P) > 1 and np.array_equal(P[0], P[-1]):
        P = P[:-1]
    return _Polyline(np.vstack([P, P[:1]]) if closed and len(P) >= 3 else P, closed and len(P) >= 3)


class _Polyline:
    """The vertices ``V`` of a polyline (closed: its last vertex repeats its first), as the
    raw paths give them to ``intersect.segment_intersections``."""
    __slots__ = ("V", "closed")

    def __init__(self, V, closed):
        self.V, self.closed = V, closed


def _tangent(n):
    return np.array([n[1], -n[0]])


def resolution_floor(extent, distance):
    """The smallest tolerance double precision resolves at the scale of the offset."""
    return RESOLUTION_FACTOR * EPS * (extent.coordinate_max + distance)


def offset_tolerance(extent, distance, tol):
    """``(tolerance to use, [messages])`` for offsetting at ``distance`` within ``tol`` (see
    the module docstring); ``BudgetExceeded`` when the source alone has more than
    ``MAX_SOURCE_SAMPLES`` samples."""
    budget.require_at_most(extent.samples, MAX_SOURCE_SAMPLES,
                           "samples of the offset's source at tolerance %g" % tol)
    messages = []
    floor = resolution_floor(extent, distance)
    if tol < floor:
        messages.append("tolerance %g is below double resolution at the offset's scale "
                        "(%g x machine epsilon x (model coordinates + d)): raised to %.3g"
                        % (tol, RESOLUTION_FACTOR, floor))
        tol = floor
    theta = sum(extent.turning)
    extra = 2.0 * theta * math.sqrt(distance / (2.0 * tol))
    if extra > MAX_EXTRA_SAMPLES:
        raised = 2.0 * distance * theta ** 2 / MAX_EXTRA_SAMPLES ** 2
        messages.append("at distance %g the offset within tolerance %g would need about %.3g "
                        "samples more than its source (limit %d): computed within tolerance %.3g "
                        "instead (%.2g of the distance)"
                        % (distance, tol, extra, MAX_EXTRA_SAMPLES, raised, raised / distance))
        tol = raised
    return tol, messages
