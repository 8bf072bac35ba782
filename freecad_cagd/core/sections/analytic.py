"""Exact plane sections of the elementary surfaces: planes, cylinders, cones, spheres, tori.

Each surface is given by its frame: centre ``C``, unit axis ``A`` and unit ``X``, ``Y``
with ``X, Y, A`` orthonormal (OpenCASCADE's ``gp_Ax3``, direct or not), and its
parametrisation (OCC's ``ElSLib``), with ``g(u) = cos u X + sin u Y``:

* plane     ``P(u, v) = C + u X + v Y``;
* cone      ``P(u, v) = C + (R + v sin a) g(u) + v cos a A`` (a cylinder when ``a = 0``);
* sphere    ``P(u, v) = C + R cos v g(u) + R sin v A``;
* torus     ``P(u, v) = C + (R + r cos v) g(u) + r sin v A``.

With ``h = n . x`` and the plane ``h = d`` the section equations are solved in
closed form (no conversion to B-splines):

* plane: ``(n.X) u + (n.Y) v = d - n.C``, a line (or the plane itself);
* cone / cylinder: ``v (sin a n.g(u) + cos a n.A) = d - n.C - R n.g(u)``, so ``v`` is
  a rational trigonometric function of ``u``; the curve is cut at the asymptotes and
  where ``v`` leaves the face's ``v`` range, all roots of ``p cos u + q sin u = s``.
  A plane parallel to a cylinder's axis gives generators, one if tangent; a plane
  through a cone's apex gives the generators where ``sin a n.g(u) + cos a n.A = 0``
  (one if tangent, the apex alone if none);
* sphere: the circle of centre ``C + (d - n.C) n`` and radius ``sqrt(R^2 - (d - n.C)^2)``,
  an isolated point when tangent;
* torus: ``m (R + r cos v) cos(u - phi) + r (n.A) sin v = d - n.C`` (``n.g(u) =
  m cos(u - phi)``). For ``m = 0`` (plane normal to the axis) it is
  ``r (n.A) sin v = d - n.C``: circles ``v = const`` (one circle where tangent along it);
  otherwise ``u = phi +- acos k(v)`` with ``k(v) = (d - n.C - r (n.A) sin v) / (m (R + r
  cos v))`` where ``|k| <= 1``. The *turning points* ``k(v) = +-1`` solve
  ``+-m r cos v + r (n.A) sin v = d - n.C -+ m R``; between two of them the two
  branches are arcs joined at both ends; a double turning point is a node (arcs on
  both sides: the figure-eight) or an isolated point (arcs on neither side).
  This is the exact section (the torus's quartic restricted to the plane), traced in
  the torus's own parameters; circles stay circles.

Results: :class:`AnalyticSection` with ``carriers`` (:mod:`.carrier`), ``points``
(isolated points, 3-D) and ``in_plane`` (the surface lies in the plane). Tangency
decisions use ``tol`` (a length).
"""
import math

import numpy as np

from freecad_cagd.core.sections.carrier import FunctionCarrier

TWO_PI = 2.0 * math.pi


class Frame:
    """Centre ``C``, axis ``A``, ``X``, ``Y`` (arrays of 3) of an elementary surface."""

    def __init__(self, C, A, X, Y):
        self.C, self.A, self.X, self.Y = (np.asarray(w, float) for w in (C, A, X, Y))

    def local(self, x):
        """Coordinates of points ``x`` (k, 3) in the frame: (k, 3) = (x.X, x.Y, x.A) about C."""
        p = np.atleast_2d(x) - self.C
        return np.stack([p @ self.X, p @ self.Y, p @ self.A], axis=-1)

    def ring(self, u):
        """``g(u) = cos u X + sin u Y`` for an array ``u`` -> (k, 3)."""
        return np.cos(u)[:, None] * self.X + np.sin(u)[:, None] * self.Y


class AnalyticSection:
    """``carriers`` [FunctionCarrier], ``points`` [(3,) array], ``in_plane`` bool."""

    def __init__(self, carriers=(), points=(), in_plane=False):
        self.carriers, self.points, self.in_plane = list(carriers), list(points), in_plane


def trig_roots(p, q, s, tol=0.0):
    """Roots in ``[0, 2 pi)`` of ``p cos u + q sin u = s``: list of (u, double). A root is
    double (tangency) when ``| |s| - hypot(p, q) | <= tol``."""
    rho = math.hypot(p, q)
    if rho == 0.0:
        return []
    psi = math.atan2(q, p)
    if abs(abs(s) - rho) <= tol:
        return [((psi if s > 0 else psi + math.pi) % TWO_PI, True)]
    c = s / rho
    if abs(c) > 1.0:
        return []
    w = math.acos(c)
    return sorted([((psi + w) % TWO_PI, False), ((psi - w) % TWO_PI, False)])


def _line_in_box(p0, direction, box):
    """Parameter range ``[t0, t1]`` of ``p0 + t direction`` inside the 2-D box
    ``(umin, umax, vmin, vmax)`` (Liang-Barsky), or None."""
    t0, t1 = -math.inf, math.inf
    for k, (lo, hi) in enumerate(((box[0], box[1]), (box[2], box[3]))):
        if abs(direction[k]) < 1e-300:
            if not lo <= p0[k] <= hi:
                return None
            continue
        a, b = (lo - p0[k]) / direction[k], (hi - p0[k]) / direction[k]
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    return (t0, t1) if t0 < t1 else None


def plane_section(frame, n, d, uv_box, tol):
    """Section of the plane ``C + u X + v Y`` (``uv_box`` bounds the carrier)."""
    a, b, c = float(n @ frame.X), float(n @ frame.Y), float(d - n @ frame.C)
    h = math.hypot(a, b)
    if h <= 1e-12:
        return AnalyticSection(in_plane=abs(c) <= tol)
    uv0 = np.array([a, b]) * (c / (h * h))
    e = np.array([-b, a]) / h
    rng = _line_in_box(uv0, e, uv_box)
    if rng is None:
        return AnalyticSection()

    def uv(t):
        return uv0 + np.asarray(t, float)[:, None] * e

    def xyz(t):
        w = uv(t)
        return frame.C + w[:, :1] * frame.X + w[:, 1:] * frame.Y

    def locate(x):
        loc = frame.local(x)[0]
        return float((loc[:2] - uv0) @ e)

    return AnalyticSection([FunctionCarrier(xyz, uv, rng[0], rng[1], straight=True, locator=locate)])


def _angle_locator(frame, t0, t1, offset=0.0, inverted=None):
    """Locator ``x -> u`` (polar angle about the axis, minus ``offset``) shifted by whole
    turns to the nearest of the interval ``[t0, t1]``. ``inverted(local point) -> bool``:
    where the ring's radius is negative there (a cone's nappe beyond its apex, whose point
    ``u`` lies at the polar angle ``u + pi``)."""
    def locate(x):
        loc = frame.local(x)[0]
        u = math.atan2(loc[1], loc[0]) - offset
        if inverted is not None and inverted(loc):
            u += math.pi
        u = t0 + (u - t0) % TWO_PI
        if u > t1 and (u - t1) > (t0 - (u - TWO_PI)):
            u -= TWO_PI
        return u
    return locate


class ConeSurface:
    """``P(u, v) = C + (R + v sin a) g(u) + v cos a A`` (``a = 0``: a cylinder)."""

    def __init__(self, frame, radius, semi_angle=0.0):
        self.frame, self.R, self.alpha = frame, float(radius), float(semi_angle)
        self.sa, self.ca = math.sin(self.alpha), math.cos(self.alpha)

    def point(self, u, v):
        u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
        f = self.frame
        return (f.C + (self.R + v * self.sa)[:, None] * f.ring(u) + (v * self.ca)[:, None] * f.A)

    @property
    def apex_v(self):
        return -self.R / self.sa if self.sa != 0.0 else None

    def implicit(self):
        """``("quadric", C, M, b, c)``: the surface (both nappes of a cone) is ``q^T M q + b . q + c
        = 0``, ``q = p - C``: the squared radial distance ``|q|^2 - (q . A)^2`` against ``(R + (q . A)
        tan a)^2``, so ``M = I - (1 + tan^2 a) A A^T``, ``b = -2 R tan a A``, ``c = -R^2``."""
        A, t = self.frame.A, self.sa / self.ca
        return ("quadric", self.frame.C, np.eye(3) - (1.0 + t * t) * np.outer(A, A), -2.0 * self.R * t * A,
                -self.R * self.R)


def sphere_implicit(frame, R):
    """``("quadric", C, I, 0, -R^2)``: the sphere ``|q|^2 - R^2 = 0``."""
    return ("quadric", frame.C, np.eye(3), np.zeros(3), -float(R) * float(R))


def _generator(surf, u, vlo, vhi, start_key=None, end_key=None):
    """The straight carrier ``u = const``, ``v`` in ``[vlo, vhi]``."""
    f = surf.frame
    axis = surf.sa * f.ring(np.array([u]))[0] + surf.ca * f.A

    def xyz(t):
        t = np.asarray(t, float)
        return surf.point(np.full(t.shape, u), t)

    def uv(t):
        t = np.asarray(t, float)
        return np.stack([np.full(t.shape, u), t], axis=-1)

    base = surf.point(np.array([u]), np.array([0.0]))[0]
    return FunctionCarrier(xyz, uv, vlo, vhi, straight=True, locator=lambda x: float((x - base) @ axis),
                           start_key=start_key, end_key=end_key)


def cone_section(surf, n, d, v_range, tol):
    """Section of a cone or cylinder face whose ``v`` lies in ``v_range`` (with margin)."""
    f = surf.frame
    gx, gy, om = float(n @ f.X), float(n @ f.Y), float(n @ f.A)
    m = math.hypot(gx, gy)
    delta = float(d - n @ f.C)
    vlo, vhi = v_range
    apex = surf.apex_v
    if surf.sa == 0.0 and abs(om) <= 1e-12:                    # plane parallel to the axis
        return AnalyticSection([_generator(surf, u, vlo, vhi)
                                for u, _ in trig_roots(surf.R * gx, surf.R * gy, delta, tol)])
    if apex is not None and abs(delta - apex * surf.ca * om) <= tol:   # through the apex
        apex_point = surf.point(np.array([0.0]), np.array([apex]))[0]
        roots = trig_roots(surf.sa * gx, surf.sa * gy, -surf.ca * om, 1e-9 * max(surf.sa * m, abs(om)))
        carriers = []
        for u, _ in roots:
            if vlo < apex < vhi:
                carriers += [_generator(surf, u, vlo, apex, end_key="apex"),
                             _generator(surf, u, apex, vhi, start_key="apex")]
            else:
                carriers.append(_generator(surf, u, vlo, vhi))
        return AnalyticSection(carriers, [] if roots else [apex_point])
    sa, ca = surf.sa, surf.ca

    def v_of(u):
        g = gx * np.cos(u) + gy * np.sin(u)
        return (delta - surf.R * g) / (sa * g + ca * om)

    breaks = [u for u, _ in trig_roots(sa * gx, sa * gy, -ca * om)] if sa != 0.0 else []
    for v0 in (vlo, vhi):
        breaks += [u for u, _ in trig_roots((surf.R + v0 * sa) * gx, (surf.R + v0 * sa) * gy,
                                            delta - v0 * ca * om)]
    breaks = sorted(set(breaks))
    if breaks:
        intervals = [(a, b) for a, b in zip(breaks, breaks[1:] + [breaks[0] + TWO_PI]) if b - a > 1e-15]
    else:
        intervals = [(0.0, TWO_PI)]
    closed = not breaks

    def xyz(t):
        t = np.asarray(t, float)
        return surf.point(t, v_of(t))

    def uv(t):
        t = np.asarray(t, float)
        return np.stack([t, v_of(t)], axis=-1)

    def beyond_apex(loc):  # the ring radius R + v sin a at the point's height v cos a
        return surf.R + loc[2] / ca * sa < 0.0

    carriers = []
    for a, b in intervals:
        mid = 0.5 * (a + b)
        den = sa * (gx * math.cos(mid) + gy * math.sin(mid)) + ca * om
        if den == 0.0 or not vlo <= float(v_of(np.array([mid]))[0]) <= vhi:
            continue
        carriers.append(FunctionCarrier(xyz, uv, a, b, closed=closed,
                                        locator=_angle_locator(f, a, b, inverted=beyond_apex)))
    return AnalyticSection(carriers)


def sphere_section(frame, R, n, d, tol):
    """Section of the sphere of radius ``R``: a circle, a tangent point or nothing."""
    delta = float(d - n @ frame.C)
    Q = frame.C + delta * n
    if abs(delta) > R + tol:
        return AnalyticSection()
    if abs(abs(delta) - R) <= tol:
        return AnalyticSection(points=[frame.C + math.copysign(R, delta) * n])
    rho = math.sqrt(R * R - delta * delta)
    e1 = np.cross(n, frame.A if abs(n @ frame.A) < 0.9 else frame.X)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)

    def xyz(t):
        t = np.asarray(t, float)
        return Q + rho * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)

    def uv(t):
        loc = frame.local(xyz(t))
        return np.stack([np.arctan2(loc[:, 1], loc[:, 0]), np.arcsin(np.clip(loc[:, 2] / R, -1, 1))], axis=-1)

    def locate(x):
        p = x - Q
        return math.atan2(p @ e2, p @ e1)

    return AnalyticSection([FunctionCarrier(xyz, uv, 0.0, TWO_PI, closed=True, locator=locate)])


class TorusSurface:
    """``P(u, v) = C + (R + r cos v) g(u) + r sin v A``."""

    def __init__(self, frame, major, minor):
        self.frame, self.R, self.r = frame, float(major), float(minor)

    def point(self, u, v):
        u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
        f = self.frame
        return f.C + (self.R + self.r * np.cos(v))[:, None] * f.ring(u) + (self.r * np.sin(v))[:, None] * f.A

    def implicit(self):
        """``("torus", C, A, R, r)``: ``(|q|^2 + R^2 - r^2)^2 - 4 R^2 (|q|^2 - (q . A)^2) = 0``."""
        return ("torus", self.frame.C, self.frame.A, self.R, self.r)

    def parameters(self, x):
        """``(u, v)`` of points ``x`` on the torus. With ``rho`` the distance from the axis and
        ``z`` the height, a point is ``(u, v)`` with ``R + r cos v = rho`` when ``(rho - R, z)``
        lies on the tube's circle, and ``(u + pi, v)`` with ``R + r cos v = -rho`` when
        ``(-rho - R, z)`` does: the inner part of a spindle torus (``r > R``, as the rounded
        heads of screws are), which passes through the axis. Each point takes the form whose
        circle it is nearer to (a ring torus, ``r < R``, only ever the first)."""
        loc = self.frame.local(x)
        rho, z = np.hypot(loc[:, 0], loc[:, 1]), loc[:, 2]
        inner = np.abs(np.hypot(rho + self.R, z) - self.r) < np.abs(np.hypot(rho - self.R, z) - self.r)
        u = np.where(inner, np.arctan2(-loc[:, 1], -loc[:, 0]), np.arctan2(loc[:, 1], loc[:, 0]))
        return u, np.arctan2(z, np.where(inner, -rho, rho) - self.R)


def _circle_carrier(surf, v0):
    def xyz(t):
        t = np.asarray(t, float)
        return surf.point(t, np.full(t.shape, v0))

    def uv(t):
        t = np.asarray(t, float)
        return np.stack([t, np.full(t.shape, v0)], axis=-1)

    inner = surf.R + surf.r * math.cos(v0) < 0.0  # a circle of a spindle torus's inner part
    return FunctionCarrier(xyz, uv, 0.0, TWO_PI, closed=True,
                           locator=_angle_locator(surf.frame, 0.0, TWO_PI, inverted=(lambda loc: inner)))


def _torus_arc(surf, k_of, phi, sign, va, vb, keys, closed=False):
    """Branch ``u = phi + sign acos k(v)`` for ``v`` in ``[va, vb]``, parametrised by
    ``s`` in [0, 1] with ``v = va + (vb - va)(1 - cos(pi s)) / 2`` (smooth through the
    square-root behaviour of ``u`` at turning points); ``closed`` for a full turn of ``v``
    (no turning point): then ``v = va + 2 pi s``, so that ``s`` runs on periodically
    (``s + 1`` is the same point, as the trimming takes a closed carrier's pieces across
    ``s = 1``)."""
    L = vb - va

    def v_of(s):
        if closed:
            return va + L * np.asarray(s, float)
        return va + L * 0.5 * (1.0 - np.cos(np.pi * np.asarray(s, float)))

    def uv(s):
        v = v_of(s)
        return np.stack([phi + sign * np.arccos(np.clip(k_of(v), -1.0, 1.0)), v], axis=-1)

    def xyz(s):
        w = uv(s)
        return surf.point(w[:, 0], w[:, 1])

    def locate(x):
        _, v = surf.parameters(np.atleast_2d(x))
        v = va + (float(v[0]) - va) % TWO_PI
        if closed:
            return (v - va) / L
        if v > vb:
            v = vb if v - vb < (va + TWO_PI) - v else va
        return math.acos(np.clip(1.0 - 2.0 * (v - va) / L, -1.0, 1.0)) / math.pi

    return FunctionCarrier(xyz, uv, 0.0, 1.0, closed=closed, locator=locate, start_key=keys[0], end_key=keys[1])


def torus_section(surf, n, d, tol):
    """Section of a torus (see the module docstring)."""
    f = surf.frame
    gx, gy, om = float(n @ f.X), float(n @ f.Y), float(n @ f.A)
    m = math.hypot(gx, gy)
    delta = float(d - n @ f.C)
    R, r = surf.R, surf.r
    if m <= 1e-12:
        s = delta / (r * om)
        if abs(abs(s) - 1.0) * r <= tol:
            return AnalyticSection([_circle_carrier(surf, math.copysign(math.pi / 2, s))])
        if abs(s) > 1.0:
            return AnalyticSection()
        v1 = math.asin(s)
        return AnalyticSection([_circle_carrier(surf, v1), _circle_carrier(surf, math.pi - v1)])
    phi = math.atan2(gy, gx)

    def k_of(v):
        return (delta - r * om * np.sin(v)) / (m * (R + r * np.cos(v)))

    turns = []                                            # (v, double)
    for sign in (1.0, -1.0):
        turns += trig_roots(sign * m * r, r * om, delta - sign * m * R, tol)
    turns.sort()
    carriers, used = [], set()
    if not turns:
        if abs(float(k_of(np.array([0.0]))[0])) < 1.0:
            carriers = [_torus_arc(surf, k_of, phi, sign, 0.0, TWO_PI, (None, None), closed=True)
                        for sign in (1.0, -1.0)]
        return AnalyticSection(carriers)
    vs = [v for v, _ in turns]
    for i, va in enumerate(vs):
        j = (i + 1) % len(vs)
        vb = vs[j] + (TWO_PI if j <= i else 0.0)
        if vb - va <= 1e-15:
            continue
        if abs(float(k_of(np.array([0.5 * (va + vb)]))[0])) >= 1.0:
            continue
        for sign in (1.0, -1.0):
            carriers.append(_torus_arc(surf, k_of, phi, sign, va, vb, (("turn", i), ("turn", j))))
        used.update((i, j))
    points = [surf.point(np.array([phi if k_of(np.array([v]))[0] > 0 else phi + math.pi]), np.array([v]))[0]
              for i, (v, _) in enumerate(turns) if i not in used]
    return AnalyticSection(carriers, points)

