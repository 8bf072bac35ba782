"""The real points of one fibre X = alpha of the sheared curve F(X, Y) = 0.

Section 4 of the notes, step 2. alpha is a real root of an irreducible factor q
of the discriminant R(X) = Res_Y(F, F_Y) (a *critical* fibre) or of a box side's
crossing polynomial (a *boundary* fibre), or both. On a critical fibre, with
K = Q[X]/(q) (``NumberField``):

* G = gcd(F(alpha, Y), F_Y(alpha, Y)) in K[Y], monic of degree k >= 1;
* generic position holds iff G = (Y - beta)^k, beta = -G_{k-1}/k in K: the
  fibre's only critical point is (alpha, beta), of multiplicity k + 1;
  otherwise ``NotGeneric`` (the caller shears again);
* the other points are the real roots of the square-free quotient
  F(alpha, Y) / (Y - beta)^(k+1), computed exactly in K[Y] and isolated with balls;
* (alpha, beta) is singular iff F_X(alpha, beta) = 0 in K (exact).

On a non-critical fibre all roots of F(alpha, Y) are simple and isolated directly.
``FactorData`` holds the exact part (once per factor, for all its roots);
``fibre_points`` the part done with balls at the working precision.
"""

from .numberfield import NumberField
from .realroots import NeedPrecision, real_roots_balls


class NotGeneric(Exception):
    """A critical fibre carries more than one critical point: shear again."""


def eval_in(element, alpha):
    """An element of K (fmpq_poly) at the ball alpha."""
    return element.numer()(alpha) / element.denom()


class FactorData:
    """Exact data shared by all roots of one irreducible factor q."""

    def __init__(self, q, Fy, dFy, dFx, critical):
        self.K = NumberField(q)
        K = self.K
        self.critical = critical
        F = K.poly(Fy)
        if not critical:
            self.quotient, self.beta, self.k, self.singular = F, None, 0, False
            return
        G = K.gcd(F, K.poly(dFy))
        k = len(G) - 1
        if k < 1:
            raise NotGeneric("critical factor without common root (leading coefficient vanishes)")
        beta = K.reduce(-G[k - 1] / k)
        if G != K.power_of_linear(beta, k):
            raise NotGeneric("more than one critical point on a fibre")
        quotient = F
        for _ in range(k + 1):
            quotient, remainder = K.divide_linear(quotient, beta)
            if not remainder.is_zero():
                raise ArithmeticError("deflation by the critical point left a remainder")
        self.quotient, self.beta, self.k = quotient, beta, k
        self.singular = K.is_zero(K.evaluate(K.poly(dFx), beta))

    def equals_beta(self, element):
        return self.beta is not None and self.K.is_zero(self.beta - element)


class FibrePoint:
    __slots__ = ("y", "critical", "singular", "multiplicity", "sides", "status", "total")

    def __init__(self, y, critical=False, singular=False, multiplicity=1):
        self.y = y
        self.critical = critical
        self.singular = singular
        self.multiplicity = multiplicity
        self.sides = set()
        self.status = None  # "inside" | "boundary" | "outside"
        self.total = None  # (half-branches to the left, to the right) of a critical point


def fibre_points(data, alpha):
    """Sorted ``FibrePoint`` list of the fibre X = alpha and the index of its critical point."""
    coeffs = [eval_in(c, alpha) for c in data.quotient]
    others = [FibrePoint(y) for y in real_roots_balls(coeffs)]
    if data.beta is None:
        return others, None
    beta = eval_in(data.beta, alpha)
    crit = FibrePoint(beta, True, data.singular, data.k + 1)
    points = others + [crit]
    points.sort(key=lambda p: float(p.y.mid()))
    for a, b in zip(points, points[1:]):
        if not a.y < b.y:
            raise NeedPrecision("critical point not separated from the fibre's other points")
    return points, points.index(crit)


def arc_target(n_arcs, n_points, critical_index, j):
    """Index of the fibre point that arc j (of n_arcs, sorted by Y) of an adjacent cell
    tends to. Non-critical points are simple: the arcs below the critical point go
    to the points below it in order, those above to the points above it; the rest
    (n_arcs - n_points + 1, possibly none) to the critical point."""
    if critical_index is None:
        if n_arcs != n_points:
            raise ArithmeticError("non-critical fibre with %d points next to %d arcs"
                                  % (n_points, n_arcs))
        return j
    above = n_points - 1 - critical_index
    if n_arcs < n_points - 1:
        raise ArithmeticError("fewer arcs than simple fibre points")
    if j < critical_index:
        return j
    if j >= n_arcs - above:
        return j - (n_arcs - n_points)
    return critical_index


def critical_half_branches(n_arcs, n_points):
    """Arcs of an adjacent cell ending at the fibre's critical point."""
    return n_arcs - (n_points - 1)


