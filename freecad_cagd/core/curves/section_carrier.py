"""The carrier of plane sections of Bezier patches: ``F = N - d W = 0`` on each patch.

A patch is given by the power forms of its homogeneous coordinates stacked as
``[X, Y, Z, W, N]`` (5, P, Q), ``N = n . (X, Y, Z)``; the section at level ``d`` is
``F(s, t) = N - d W = 0``, the surface point ``P = (X, Y, Z) / W``. Curves of many
patches and levels are processed together: curve ``i`` uses ``stacks[patch_of[i]]`` and
``levels[i]`` (power forms zero-padded to a common size).

Exact derivatives, by the chain rule: the curve's parameter tangent is
``tau = (-F_t, F_s)``; ``P_s = (X_s - P W_s) / W`` (likewise ``P_t``);
``dP/dtau = P_s tau_s + P_t tau_t``; the unit tangent is ``dP/dtau / |dP/dtau|`` and the
parameter velocity per unit arc length ``dq/du = tau / |dP/dtau|``.

Sketch-plane coordinates: the plane ``n . x = d`` with the frame of
:func:`plane_frame` (origin ``d n``, axes ``e1``, ``e2``).
"""
import numpy as np

from freecad_cagd.core.sections.patch import newton_correction


def plane_frame(normal):
    """(n, e1, e2): the unit normal, the world axis with the smallest ``|n_i|`` (first on ties)
    projected into the plane, and ``n x e1`` (the sketch placement rule of the workbench)."""
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    ref = np.zeros(3)
    ref[int(np.argmin(np.abs(n)))] = 1.0
    e1 = ref - (ref @ n) * n
    e1 /= np.linalg.norm(e1)
    return n, e1, np.cross(n, e1)


def _rows(x, n):
    """x^0..x^(n-1) and their derivatives, (k, n) each."""
    p = np.cumprod(np.hstack([np.ones((x.size, 1)), np.repeat(x[:, None], n - 1, axis=1)]), axis=1)
    dp = np.zeros_like(p)
    dp[:, 1:] = p[:, :-1] * np.arange(1, n)
    return p, dp


class SectionCarrier:
    """Sections of patches ``stacks`` (c, 5, P, Q) by ``normal . x = levels[i]``."""

    def __init__(self, stacks, patch_of, levels, normal):
        self.stacks = np.asarray(stacks, float)
        self.patch_of = np.asarray(patch_of, int)
        self.levels = np.asarray(levels, float)
        self.normal, e1, e2 = plane_frame(normal)
        self.axes = np.stack([e1, e2], axis=1)  # (3, 2)

    def _values(self, q, ids, grad=True):
        """Values (and first partials) of the five power forms: (k, 5) arrays (rows grouped
        by patch, one tensor contraction per patch)."""
        k = len(ids)
        P, Q = self.stacks.shape[2:]
        S, dS = _rows(q[:, 0], P)
        T, dT = _rows(q[:, 1], Q)
        v = np.empty((k, 5))
        vs, vt = (np.empty((k, 5)), np.empty((k, 5))) if grad else (None, None)
        patch = self.patch_of[ids]
        order = np.argsort(patch, kind="stable")
        bounds = np.searchsorted(patch[order], np.arange(len(self.stacks) + 1))
        for c in np.nonzero(np.diff(bounds))[0]:
            rows = order[bounds[c]:bounds[c + 1]]
            M = np.tensordot(S[rows], self.stacks[c], axes=(1, 1))  # (r, 5, Q)
            v[rows] = np.einsum("rcq,rq->rc", M, T[rows])
            if grad:
                vs[rows] = np.einsum("rcq,rq->rc", np.tensordot(dS[rows], self.stacks[c], axes=(1, 1)), T[rows])
                vt[rows] = np.einsum("rcq,rq->rc", M, dT[rows])
        return (v, vs, vt) if grad else v

    def _to_plane(self, P, ids):
        return P @ self.axes - (self.levels[ids, None] * self.normal) @ self.axes

    def points(self, q, ids):
        """Sketch-plane points of parameters ``q`` (k, 2)."""
        v = self._values(q, ids, grad=False)
        return self._to_plane(v[:, :3] / v[:, 3:4], ids)

    def space_points(self, q, ids):
        """3-D surface points of parameters ``q``."""
        v = self._values(q, ids, grad=False)
        return v[:, :3] / v[:, 3:4]

    def residual(self, q, ids):
        """``F(q) / |grad F(q)|``: first-order parameter distance to the curve."""
        v, vs, vt = self._values(q, ids)
        d = self.levels[ids]
        f = v[:, 4] - d * v[:, 3]
        return np.abs(f) / np.maximum(np.hypot(vs[:, 4] - d * vs[:, 3], vt[:, 4] - d * vt[:, 3]), 1e-300)

    def jet(self, q, ids):
        """(points, unit tangents, dq/du) at parameters ``q`` of the curves ``ids``."""
        v, vs, vt = self._values(q, ids)
        d = self.levels[ids]
        fs = vs[:, 4] - d * vs[:, 3]
        ft = vt[:, 4] - d * vt[:, 3]
        W = v[:, 3:4]
        P = v[:, :3] / W
        Ps = (vs[:, :3] - P * vs[:, 3:4]) / W
        Pt = (vt[:, :3] - P * vt[:, 3:4]) / W
        tau = np.stack([-ft, fs], axis=1)
        dP = Ps * tau[:, :1] + Pt * tau[:, 1:]
        speed = np.maximum(np.linalg.norm(dP, axis=1), 1e-300)[:, None]
        return self._to_plane(P, ids), (dP / speed) @ self.axes, tau / speed

    def project(self, q, ids, iterations=3):
        """Newton projection of ``q`` onto ``F = 0`` along ``grad F``."""
        q = np.array(q, float)
        d = self.levels[ids]
        for _ in range(iterations):
            v, vs, vt = self._values(q, ids)
            f = v[:, 4] - d * v[:, 3]
            fs = vs[:, 4] - d * vs[:, 3]
            ft = vt[:, 4] - d * vt[:, 3]
            q -= newton_correction(f, fs, ft)
        return q
