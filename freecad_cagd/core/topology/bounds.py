"""A finite box standing in for an infinite one (whole-plane topology).

Let R contain every x-critical point (f = f_y = 0) and every y-critical point
(f = f_x = 0) of the real curve. Outside R every arc is monotone in x and in y,
so an arc leaving R never comes back. A connected piece of the curve missing R
entirely would be such an arc with both ends at infinity; inside one quadrant
around a centre c it must be a decreasing (NE, SW) or increasing (NW, SE) graph
running from one axis' direction to the other, so it crosses the line x = c_x,
y = c_y or one of the diagonals through c: R also contains the curve's real
points on those four lines. Then the curve inside R (enlarged by a margin) has
the topology of the whole curve, each unbounded branch ending on the side of R
where it leaves.

Coordinates come from real roots of resultants (only certified brackets of them:
floating-point roots checked by Descartes' rule of signs on shifted polynomials): x of x-critical points from
Res_y(A, A_y), their y from Res_x(A, A_y), and symmetrically for y-critical
points (A = f without its factors in x only resp. in y only, so that the
resultants do not vanish); vertical/horizontal line factors add their abscissa /
ordinate and their crossings with the rest.
"""
import math
from fractions import Fraction

import flint
import numpy as np

from .polynomial import X_GEN, Y_GEN, product, x_only_poly
from .realroots import real_roots_exact


def _univariate_x(p):
    return x_only_poly(p)


def _univariate_y(p):
    d = p.to_dict()
    deg = max(j for _, j in d)
    return flint.fmpz_poly([int(d.get((0, j), 0)) for j in range(deg + 1)])


def _roots(p):
    """Two numbers bracketing every real root of p (certified), or [] if none."""
    if p.degree() <= 0:
        return []
    _, facs = p.factor_squarefree()
    out = []
    for f, _ in facs:
        out.extend(_root_bracket(f))
    return out


def _no_root_beyond(p, b, sign):
    """Descartes' rule: p(b + sign t) has no sign change in its coefficients, so p has no
    real root beyond b in direction sign (b an integer)."""
    shifted = p(flint.fmpz_poly([b, sign]))
    signs = [c > 0 for c in shifted.coeffs() if c != 0]
    return all(signs) or not any(signs)


def _root_bracket(p):
    """[lo, hi] integers with every real root of the square-free p inside: guessed from
    floating-point roots, certified by ``_no_root_beyond``; exact isolation as fallback."""
    if p.degree() == 1:
        r = -int(p[0]) / int(p[1])
        return [r, r]
    try:
        coeffs = np.array([float(c) for c in reversed(p.coeffs())])
        coeffs /= np.abs(coeffs).max()
        roots = np.roots(coeffs)
    except (OverflowError, ValueError, np.linalg.LinAlgError):
        roots = None
    if roots is None or not np.all(np.isfinite(roots)):
        real = [float(r.mid()) for r in real_roots_exact(p)]
        return [min(real), max(real)] if real else []
    scale = 1.0 + np.abs(roots).max()
    real = roots.real[np.abs(roots.imag) <= 1e-6 * scale]
    lo = math.floor(real.min()) - 1 if len(real) else 0
    hi = math.ceil(real.max()) + 1 if len(real) else 0
    step = 1
    while not _no_root_beyond(p, hi, 1):
        hi += step
        step *= 2
    step = 1
    while not _no_root_beyond(p, lo, -1):
        lo -= step
        step *= 2
    if lo > hi:
        return []
    return [float(lo), float(hi)]


def _swap(p):
    return p.compose(Y_GEN, X_GEN)


def auto_box(factors):
    """(xmin, xmax, ymin, ymax) as Fractions for the square-free curve with these
    irreducible ``factors`` (fmpz_mpoly)."""
    x_only = [p for p in factors if p.degrees()[1] == 0]
    y_only = [p for p in factors if p.degrees()[0] == 0]
    mixed = [p for p in factors if p.degrees()[0] > 0 and p.degrees()[1] > 0]
    xs, ys = [], []
    A = product(mixed + y_only)   # no factor in x only: Res_y(A, A_y) != 0
    B = product(mixed + x_only)   # no factor in y only: Res_x(B, B_x) != 0
    if A.degrees()[1] > 0:
        Ay = A.derivative(1)
        xs += _roots(_univariate_x(A.resultant(Ay, "y")))
        if A.degrees()[0] > 0:
            ys += _roots(_univariate_y(A.resultant(Ay, "x")))
    if B.degrees()[0] > 0:
        Bx = B.derivative(0)
        ys += _roots(_univariate_y(B.resultant(Bx, "x")))
        if B.degrees()[1] > 0:
            xs += _roots(_univariate_x(B.resultant(Bx, "y")))
    f = product(factors)
    for p in x_only:
        for c in _roots(_univariate_x(p)):
            xs.append(c)
    for p in y_only:
        for c in _roots(_univariate_y(p)):
            ys.append(c)
    cx = Fraction(round(0.5 * (min(xs) + max(xs)))) if xs else Fraction(0)
    cy = Fraction(round(0.5 * (min(ys) + max(ys)))) if ys else Fraction(0)
    # the curve's points on x = cx, y = cy, y - cy = +-(x - cx)
    X = X_GEN
    icx, icy = int(cx), int(cy)
    for line_sub, to_xy in (
            ((X * 0 + icx, X), lambda t: (icx, t)),
            ((X, X * 0 + icy), lambda t: (t, icy)),
            ((X + icx, X + icy), lambda t: (icx + t, icy + t)),
            ((X + icx, -X + icy), lambda t: (icx + t, icy - t))):
        g = f.compose(*line_sub)
        if g.is_zero():
            continue
        for t in _roots(_univariate_x(g)):
            x, y = to_xy(t)
            xs.append(x)
            ys.append(y)
    xs += [float(cx)]
    ys += [float(cy)]
    lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)
    margin = max(1.0, 0.5 * max(hi_x - lo_x, hi_y - lo_y))
    return (Fraction(math.floor(lo_x - margin)), Fraction(math.ceil(hi_x + margin)),
            Fraction(math.floor(lo_y - margin)), Fraction(math.ceil(hi_y + margin)))
