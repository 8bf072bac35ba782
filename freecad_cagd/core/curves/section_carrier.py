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
import functools

import numpy as np

from freecad_cagd.core.poly.dense import power_rows
from freecad_cagd.core.sections.patch import newton_correction

GATHER_ROWS = 8192  # rows whose patches are gathered at once (a copy of 8192 x 5 x P x Q floats at most)
JET_GROUPS = 16  # a jet's rows on at most this many patches (and at least JET_GROUP_ROWS rows
JET_GROUP_ROWS = 64  # per patch on average) are evaluated patch by patch; others gather their patches


def plane_frame(normal):
    """(n, e1, e2): the unit normal, the world axis with the smallest ``|n_i|`` (first on ties)
    projected into the plane, and ``n x e1`` (the sketch placement rule of the workbench).
    Read-only arrays, computed once per normal (every piece of a family asks for it)."""
    return _frame(tuple(float(c) for c in np.asarray(normal, float).reshape(3)))


@functools.lru_cache(maxsize=64)
def _frame(normal):
    n = np.array(normal)
    n = n / np.linalg.norm(n)
    ref = np.zeros(3)
    ref[int(np.argmin(np.abs(n)))] = 1.0
    e1 = ref - (ref @ n) * n
    e1 /= np.linalg.norm(e1)
    frame = (n, e1, np.cross(n, e1))
    for v in frame:
        v.setflags(write=False)
    return frame


def _power_jets(x, n, order):
    """Rows ``d^i/dx^i`` of ``x^0 .. x^(n-1)`` for ``i <= order``: (k, order + 1, n), each
    ``d^i x^m = m (m-1) ... (m-i+1) x^(m-i)`` read from the power row (``_jet_table``)."""
    shift, falling = _jet_table(n, order)
    return power_rows(x, n)[:, shift] * falling


@functools.lru_cache(maxsize=None)
def _jet_table(n, order):
    """(``m - i`` clamped at 0, ``m (m-1) ... (m-i+1)``), each (order + 1, n), read-only: the
    power and factor of ``d^i x^m`` (the factor is 0 for ``m < i``)."""
    m = np.arange(n)
    shift = np.array([np.maximum(m - i, 0) for i in range(order + 1)])
    falling = np.array([np.prod([m - j for j in range(i)], axis=0) if i else np.ones(n)
                        for i in range(order + 1)], float)
    for a in (shift, falling):
        a.setflags(write=False)
    return shift, falling


def _point_partials(v, vs, vt):
    """The surface point ``P = H / W`` and its partials ``P_s = (H_s - P W_s) / W``, ``P_t``
    from the forms' values and first partials (k, 5) each."""
    W = v[:, 3:4]
    P = v[:, :3] / W
    return P, (vs[:, :3] - P * vs[:, 3:4]) / W, (vt[:, :3] - P * vt[:, 3:4]) / W


class SectionCarrier:
    """Sections of patches ``stacks`` (c, 5, P, Q) by ``normal . x = levels[i]``."""

    def __init__(self, stacks, patch_of, levels, normal):
        self.stacks = np.asarray(stacks, float)
        self.patch_of = np.asarray(patch_of, int)
        self.levels = np.asarray(levels, float)
        self.normal, e1, e2 = plane_frame(normal)
        self.axes = np.stack([e1, e2], axis=1)  # (3, 2)

    def _forms(self, pairs, ids):
        """``sum_pq S[p] stack[c, :, p, q] T[q]`` for each (S rows, T rows) of ``pairs``: (k, 5)
        arrays, each row's patch gathered as a (5, P Q) matrix applied to the row's outer product
        ``S T^T`` (in blocks of ``GATHER_ROWS`` rows, which bounds the gathered copy)."""
        c, five, P, Q = self.stacks.shape
        flat = self.stacks.reshape(c, five, P * Q)
        out = [np.empty((len(ids), five)) for _ in pairs]
        for lo in range(0, len(ids), GATHER_ROWS):
            rows = slice(lo, lo + GATHER_ROWS)
            G = flat[self.patch_of[ids[rows]]]  # (r, 5, P Q)
            for slot, (S, T) in enumerate(pairs):
                outer = (S[rows, :, None] * T[rows, None, :]).reshape(-1, P * Q)
                out[slot][rows] = np.einsum("rcn,rn->rc", G, outer)
        return out

    def _values(self, q, ids, grad=True):
        """Values (and first partials) of the five power forms: (k, 5) arrays."""
        P, Q = self.stacks.shape[2:]
        S, T = _power_jets(q[:, 0], P, 1), _power_jets(q[:, 1], Q, 1)
        (S, dS), (T, dT) = (S[:, 0], S[:, 1]), (T[:, 0], T[:, 1])
        if not grad:
            return self._forms([(S, T)], ids)[0]
        return tuple(self._forms([(S, T), (dS, T), (S, dT)], ids))

    def _jets(self, q, ids, order):
        """All partials ``d^(i+j) / ds^i dt^j`` of the five power forms for ``i, j <= order`` at
        parameters ``q``: an array (k, 5, order + 1, order + 1). Per patch, two matrix products
        (``A = T stack^T``, then ``A S^T``, with ``S``, ``T`` the rows of ``d^i/dx^i x^n``); with
        more than ``JET_GROUPS`` patches among the rows, or fewer than ``JET_GROUP_ROWS`` rows per
        patch, the rows' patches are gathered instead (in blocks of ``GATHER_ROWS``). A few dozen array operations however many rows, which
        is what small batches cost. Patch by patch the products come out ordered (row, t-order,
        form, s-order): the result is then a transposed view of them, not a copy."""
        c, five, P, Q = self.stacks.shape
        S, T = _power_jets(q[:, 0], P, order), _power_jets(q[:, 1], Q, order)
        pid = self.patch_of[ids]
        k, o1 = len(ids), order + 1
        patches = pid[:1] if pid.size and (pid == pid[0]).all() else np.unique(pid)
        if len(patches) == 1 or (len(patches) <= JET_GROUPS and k >= JET_GROUP_ROWS * len(patches)):
            def products(g, rows):
                A = (T[rows].reshape(-1, Q) @ self.stacks[g].reshape(five * P, Q).T).reshape(-1, o1 * five, P)
                return (A @ S[rows].transpose(0, 2, 1)).reshape(-1, o1, five, o1)
            if len(patches) == 1:
                return products(patches[0], slice(None)).transpose(0, 2, 3, 1)
            by_t = np.empty((k, o1, five, o1))
            for g in patches:
                rows = np.nonzero(pid == g)[0]
                by_t[rows] = products(g, rows)
            return by_t.transpose(0, 2, 3, 1)
        out = np.empty((k, five, o1, o1))
        flat = self.stacks.reshape(c, five * P, Q)
        for lo in range(0, k, GATHER_ROWS):
            rows = slice(lo, lo + GATHER_ROWS)
            A = flat[pid[rows]] @ T[rows].transpose(0, 2, 1)
            out[rows] = S[rows, None] @ A.reshape(-1, five, P, o1)
        return out

    def curvature_frames(self, q, ids, newton=2):
        """(plane points, unit tangents, signed curvatures) ON the curves at the Newton
        projections of parameters ``q``: ``newton - 1 >= 0`` steps along ``grad F``, then one
        evaluation to second order that gives both the last step and the frame, whose point is
        moved by that step to first order (``P - P_s ds - P_t dt``; the step is second order in
        the one before, so the tangent and curvature there differ from the foot's by rounding).

        The frame, exactly by the chain rule to second order along the curve: with
        ``tau = (-F_t, F_s)`` the curve ``q' = tau`` has ``q'' = (-F_st tau_s - F_tt tau_t,
        F_ss tau_s + F_st tau_t)``, so each form ``G`` (the homogeneous ``H = (X, Y, Z)`` and
        ``W``) has ``G' = G_s tau_s + G_t tau_t`` and ``G'' = G_ss tau_s^2 + 2 G_st tau_s tau_t
        + G_tt tau_t^2 + G_s q''_s + G_t q''_t`` (one contraction of the jet for all five), and
        ``C = H / W`` has, by the quotient rule along the curve, ``C' = (H' - C W') / W`` and
        ``C'' = (H'' - 2 C' W' - C W'') / W``; the curvature of the plane curve is
        ``(C' x C'') / |C'|^3`` in sketch coordinates (sign: the tangent's orientation). The
        point's first-order move by the step ``delta`` is ``(H_delta - C W_delta) / W``, the same
        contraction with ``delta``. The forms come from :meth:`_jets` (``F = N - d W`` is their
        last row minus ``d`` times the fourth)."""
        q = np.array(q, float)
        d = self.levels[ids][:, None, None]
        for _ in range(newton - 1):
            J = self._jets(q, ids, 1)
            F = J[:, 4] - d * J[:, 3]
            q -= newton_correction(F[:, 0, 0], F[:, 1, 0], F[:, 0, 1])
        J = self._jets(q, ids, 2)
        F = J[:, 4] - d * J[:, 3]
        a, b = -F[:, 0, 1], F[:, 1, 0]
        step = newton_correction(F[:, 0, 0], b, -a)
        Js, Jt = J[:, :, 1, 0], J[:, :, 0, 1]  # the contractions, all five forms at once
        a_, b_ = a[:, None], b[:, None]
        D1 = a_ * Js + b_ * Jt
        D2 = (a_ * a_) * J[:, :, 2, 0] + (2 * a_ * b_) * J[:, :, 1, 1] + (b_ * b_) * J[:, :, 0, 2] \
            + (-F[:, 1, 1] * a - F[:, 0, 2] * b)[:, None] * Js + (F[:, 2, 0] * a + F[:, 1, 1] * b)[:, None] * Jt
        Dstep = step[:, :1] * Js + step[:, 1:] * Jt
        W = J[:, 3, 0, 0, None]
        P = J[:, :3, 0, 0] / W
        C1 = (D1[:, :3] - P * D1[:, 3:4]) / W
        C2 = (D2[:, :3] - 2 * C1 * D1[:, 3:4] - P * D2[:, 3:4]) / W
        C1, C2 = C1 @ self.axes, C2 @ self.axes
        speed = np.maximum(np.hypot(C1[:, 0], C1[:, 1]), 1e-300)
        kappa = (C1[:, 0] * C2[:, 1] - C1[:, 1] * C2[:, 0]) / speed ** 3
        moved = P - (Dstep[:, :3] - P * Dstep[:, 3:4]) / W
        return self._to_plane(moved, ids), C1 / speed[:, None], kappa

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
        P, Ps, Pt = _point_partials(v, vs, vt)
        tau = np.stack([-ft, fs], axis=1)
        dP = Ps * tau[:, :1] + Pt * tau[:, 1:]
        speed = np.maximum(np.linalg.norm(dP, axis=1), 1e-300)[:, None]
        return self._to_plane(P, ids), (dP / speed) @ self.axes, tau / speed

    def foot_parameters(self, q, ids, points, iterations=2):
        """Parameters ON the curves ``ids`` whose sketch-plane points are nearest ``points``, from
        ``q`` near them: projected onto ``F = 0`` (two Newton steps), then ``iterations`` times moved
        along the curve by the gap's tangential part, ``q += (dq/du) ((X - P) . T)`` (``u`` the arc
        length: Newton on ``(P(u) - X) . T = 0``, whose error squares each time: from 1e-4 along the
        curve, 1e-8 k, then rounding) and projected again by one Newton step (the move leaves the
        curve by its curvature times the step squared)."""
        X = np.asarray(points, float)
        q = self.project(q, ids, iterations=2)
        for _ in range(iterations):
            P, T, D = self.jet(q, ids)
            q = self.project(q + D * np.einsum("kd,kd->k", X - P, T)[:, None], ids, iterations=1)
        return q

    def _newton(self, q, ids, iterations):
        """(q after ``iterations`` Newton steps onto ``F = 0`` along ``grad F``, the five forms'
        values and partials at the last point evaluated, the last step taken from it)."""
        q = np.array(q, float)
        d = self.levels[ids]
        step = np.zeros_like(q)
        v = vs = vt = None
        for _ in range(iterations):
            v, vs, vt = self._values(q, ids)
            step = newton_correction(v[:, 4] - d * v[:, 3], vs[:, 4] - d * vs[:, 3], vt[:, 4] - d * vt[:, 3])
            q -= step
        return q, (v, vs, vt), step

    def project(self, q, ids, iterations=3):
        """Newton projection of ``q`` onto ``F = 0`` along ``grad F``."""
        return self._newton(q, ids, iterations)[0]

    def project_points(self, q, ids, iterations=3):
        """(:meth:`project`, the sketch-plane points there): the points from the last Newton
        evaluation moved by its step to first order, ``P - P_s ds - P_t dt`` (the error is
        second order in that last step, which is itself second order in the one before)."""
        if iterations < 1:
            return np.array(q, float), self.points(q, ids)
        q, values, step = self._newton(q, ids, iterations)
        P, Ps, Pt = _point_partials(*values)
        return q, self._to_plane(P - Ps * step[:, :1] - Pt * step[:, 1:], ids)
