"""Surfaces of revolution detected on Bezier patches, implicitized by the generic revolution equation.

Notes, section 5 ("Implicitación genérica de superficies de revolución",
``ImplicitSuperfRevolZ``): a point ``X`` lies on the surface obtained by turning
the profile ``(C_r, C_z) = (p_r, p3) / q`` (``p_r`` the radial part) about an
axis through ``A`` with direction ``n`` iff, with

    z(X) = (X - A) . n,      w(X) = |X - A|^2 - ((X - A) . n)^2 / (n . n),

some ``t`` gives ``q(t)^2 w = S(t) = |p_r(t)|^2`` and ``q(t) z = p3(t)``; so

    H(X) = sqfree( res_t(q^2 w - S, q z - p3) ) (w(X), z(X)),

of degree ``2 deg`` for a profile of degree ``deg`` (8 for the notes' quartic
profile, where the Dixon resultant of the rational (2, 4) patch is the
irreducible degree-16 equation of the rounded float data).

Detection (``revolution_of_patch``): after ``toNurbs`` a surface of revolution
is rational quadratic in one direction (circular arcs, weights ``1, cos(a), 1``
up to scale). The axis is read from one arc (centre and normal of the circle
through three of its points) and the structure is confirmed by evaluation on a
grid: every point ``P(s, t)`` must have the same axial coordinate and distance to
the axis as the profile point ``P(0, t)`` (relative tolerance ``1e-9``), and the
arcs must turn (distance to the axis not all zero).
"""
import numpy as np

from . import implicit_poly as ip

TOLERANCE = 1e-9


class Revolution:
    """``axis_point``, ``axis`` (unit), ``profile_Pw`` ((k, 4) homogeneous Bernstein
    profile), ``arc_direction`` ("s" or "t": the parameter along the circles)."""

    def __init__(self, axis_point, axis, profile_Pw, arc_direction):
        self.axis_point, self.axis = np.asarray(axis_point, float), np.asarray(axis, float)
        self.profile_Pw, self.arc_direction = np.asarray(profile_Pw, float), arc_direction

    @property
    def profile_degree(self):
        return len(self.profile_Pw) - 1


def _circle(p0, p1, p2):
    """Centre and unit normal of the circle through three points, or ``None`` if collinear."""
    a, b = p1 - p0, p2 - p0
    n = np.cross(a, b)
    nn = float(np.dot(n, n))
    if nn <= 1e-24 * (np.dot(a, a) * np.dot(b, b) + 1e-300):
        return None
    centre = p0 + (np.dot(a, a) * np.cross(b, n) + np.dot(b, b) * np.cross(n, a)) / (2.0 * nn)
    return centre, n / np.sqrt(nn)


def revolution_of_patch(patch, samples=5):
    """The ``Revolution`` structure of a Bezier patch, or ``None`` (see module docstring)."""
    Pw = np.asarray(patch.Pw, float)
    g = np.linspace(0.0, 1.0, samples)
    S, T = np.meshgrid(g, g, indexing="ij")
    grid = patch.evaluate(S, T)  # (samples, samples, 3)
    size = float(np.ptp(grid.reshape(-1, 3), axis=0).max())
    if size == 0.0:
        return None
    for direction in ("s", "t"):
        arcs = grid if direction == "s" else grid.transpose(1, 0, 2)  # arcs[:, k] = one circle
        deg = patch.degree[0] if direction == "s" else patch.degree[1]
        if deg != 2 or not patch.is_rational:
            continue
        # the circle of the widest arc gives the axis
        spread = np.linalg.norm(arcs[-1] - arcs[0], axis=-1)
        k = int(np.argmax(spread))
        if spread[k] <= 1e-6 * size:
            continue
        found = _circle(arcs[0, k], arcs[samples // 2, k], arcs[-1, k])
        if found is None:
            continue
        centre, n = found
        rel = arcs - centre
        z = rel @ n
        r = np.linalg.norm(rel - z[..., None] * n, axis=-1)
        if (np.abs(z - z[:1]).max() > TOLERANCE * size or np.abs(r - r[:1]).max() > TOLERANCE * size
                or r.max() <= 1e-6 * size):
            continue
        profile = Pw[0, :] if direction == "s" else Pw[:, 0]
        return Revolution(centre, n, profile, direction)
    return None


def _power(bernstein_values):
    """Exact power-basis coefficients (Fractions, low to high) of a 1-D Bernstein polynomial."""
    from .polybasis import bernstein_to_power
    from fractions import Fraction
    return bernstein_to_power([Fraction(float(v)) for v in bernstein_values])


def revolution_equation(rev):
    """``H`` (flint, ``x, y, z``) of the surface of ``rev`` and the multiplicities of the resultant."""
    ctx = ip.context(("t", "w", "z"))
    t, w, z = ctx.gens()
    A, n = rev.axis_point, rev.axis
    Pw = rev.profile_Pw
    rel = Pw[:, :3] - np.outer(Pw[:, 3], A)  # homogeneous (X - A) w

    def poly(values):
        out = ctx.constant(0)
        for e, c in enumerate(_power(values)):
            if c:
                out = out + ip.fq(c) * t ** e
        return out

    q = poly(Pw[:, 3])
    comps = [poly(rel[:, k]) for k in range(3)]
    nq = [ip.fq(float(v)) for v in n]
    nn = sum(v * v for v in nq)
    dot = sum(c * v for c, v in zip(comps, nq))
    S = sum(c * c for c in comps) - dot * dot * (1 / nn)  # |p_r|^2 with the float axis taken exactly
    res = (q * q * w - S).resultant(q * z - dot, "t")
    if res.is_zero():
        raise ValueError("degenerate profile: the resultant vanishes identically")
    radical, mults = ip.radical(res)
    out = ip.context(("x", "y", "z"))
    X = [g - ip.fq(float(a)) for g, a in zip(out.gens(), A)]
    zX = sum(c * v for c, v in zip(X, nq))
    wX = sum(c * c for c in X) - zX * zX * (1 / nn)
    return ip.primitive(radical.compose(out.constant(0), wX, zX)), mults
