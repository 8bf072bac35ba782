"""Chains on closed-form carriers: curves ``t -> xyz(t)`` (the elementary faces' lines, conics
and circles, ``core.sections.analytic``) in the sketch coordinates of their plane.

This is the carrier interface of :mod:`.build` for curves known in closed form. A
parameter row is ``q = (t, 0)`` (the second column is unused); every ``t`` is on its
curve, so ``project`` is the identity and the chain is checked against ``xyz(t)`` itself.
Tangents are ``xyz'(t)`` by central differences of the closed form with the step
``STEP`` of the curve's parameter range (truncation error ``~ STEP^2 |xyz'''|``: about
1e-10 relative for these curves, far below any tolerance in use). Where the parametrisation is stationary (a singular
point of the section, ``xyz' = 0``) the direction is a short secant's; the spans there are
refined until they are within ``tol`` or no longer than ``tol``.
"""
import numpy as np

from .build import CHAIN_SHARE, build_chains
from .section_carrier import plane_frame

STEP = 1e-5        # central-difference step, relative to the parameter range
SECANT = 1e-3      # secant step at a stationary point of the parametrisation, relative to the range
SLOW = 1e-3        # a derivative below SLOW x the secant's speed counts as stationary
START_NODES = 9    # first nodes of a curved piece (refined and coarsened by build_chains)


class ClosedFormCarrier:
    """Curves ``functions[i]`` (``xyz(t)`` (k,) -> (k, 3)) on the plane ``normal . x = level``;
    ``scales[i]``: the parameter range of curve ``i`` (sets the difference step); ``segments``:
    the plane end points of the straight ones and ``implicits`` the implicit surfaces of the
    curved ones (their spans are certified against them, ``certify``)."""
    monotone = True  # t runs along each curve: span guesses stay between the span's ends

    def __init__(self, functions, scales, normal):
        self.functions, self.scales = list(functions), np.asarray(scales, float)
        n, e1, e2 = plane_frame(normal)
        self.normal, self.axes = n, np.stack([e1, e2], axis=1)
        self.segments = {}  # curve index -> its (start, end) in the plane, where it is straight
        self.implicits, self.level = {}, 0.0  # curve index -> its surface's implicit equation; the level

    def _apply(self, fn, q, ids):
        q = np.asarray(q, float)
        out = None
        for i in np.unique(ids):
            rows = np.nonzero(ids == i)[0]
            val = fn(int(i), q[rows, 0])
            if out is None:
                out = np.empty((len(ids),) + val.shape[1:])
            out[rows] = val
        return out

    def space_points(self, q, ids):
        return self._apply(lambda i, t: self.functions[i](t), q, ids)

    def points(self, q, ids):
        return self.space_points(q, ids) @ self.axes

    def project(self, q, ids, iterations=None):
        """The parameters themselves: every ``t`` is a point of the closed-form curve."""
        return np.array(q, float)

    def project_points(self, q, ids, iterations=None):
        return self.project(q, ids), self.points(q, ids)

    def jet(self, q, ids):
        """(plane points, unit tangents, dq/du) at ``q``."""
        def one(i, t):
            h = STEP * max(self.scales[i], 1e-300)
            f = self.functions[i]
            p = f(t)
            d = (f(t + h) - f(t - h)) / (2 * h)
            # where the parametrisation stops (a singular point: xyz' = 0) the secant over
            # SECANT of the range gives the direction and a speed that keeps the guesses near
            H = SECANT * max(self.scales[i], 1e-300)
            ahead = (f(t + H) - p) / H
            behind = (p - f(t - H)) / H
            secant = np.where(np.isfinite(ahead).all(axis=1)[:, None], ahead, behind)
            slow = np.linalg.norm(d, axis=1) < SLOW * np.linalg.norm(secant, axis=1)
            d[slow] = secant[slow]
            return np.hstack([p, d])
        v = self._apply(one, q, ids)
        d = v[:, 3:] @ self.axes
        speed = np.maximum(np.linalg.norm(d, axis=1), 1e-300)
        D = np.zeros((len(ids), 2))
        D[:, 0] = 1.0 / speed
        return v[:, :3] @ self.axes, d / speed[:, None], D


def closed_form_chains(pieces, normal, level, tol):
    """Chains within ``CHAIN_SHARE tol`` of closed-form curve pieces ``pieces`` [(xyz, ta, tb,
    straight[, implicit])] (one per piece, in order; ``implicit``: the implicit equation of the
    surface a curved piece lies on, ``core.sections.analytic``, kept on the carrier with the
    plane's ``level`` for certifying its spans)."""
    if not pieces:
        return []
    carrier = ClosedFormCarrier([p[0] for p in pieces], [abs(p[2] - p[1]) for p in pieces], normal)
    carrier.segments = {i: carrier.points(np.array([[p[1], 0.0], [p[2], 0.0]]), np.array([i, i]))
                        for i, p in enumerate(pieces) if p[3]}
    carrier.implicits = {i: p[4] for i, p in enumerate(pieces) if not p[3] and len(p) > 4 and p[4] is not None}
    carrier.level = float(level)
    nodes = [np.linspace(p[1], p[2], 2 if p[3] else START_NODES) for p in pieces]
    return build_chains(carrier, [np.stack([t, np.zeros_like(t)], axis=1) for t in nodes], CHAIN_SHARE * tol)
