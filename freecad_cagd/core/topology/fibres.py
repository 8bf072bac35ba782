"""The real points of one fibre X = alpha of the sheared curve F(X, Y) = 0.

Section 4 of the notes, step 2. alpha is a real root of an irreducible factor q
of the discriminant R(X) = Res_Y(F, F_Y) (a *critical* fibre: F(alpha, Y) has a
multiple root, lc_Y F(alpha) != 0) or of a box side's crossing polynomial (a
*boundary* fibre), or both.

Fast certified path (the generic case, k = 1): isolate the complex roots eta_j of
F_Y(alpha, Y) in disjoint balls (this certifies F_Y(alpha, .) square-free). Since
R(alpha) = 0, at least one eta_j is a root of F(alpha, .); if the balls
F(alpha, eta_j) exclude 0 for all j but one, that one is THE critical point
beta (real, being unique and alpha real), a double root of F(alpha, .) (simple
root of F_Y), and every other root of F(alpha, .) is simple.

Exact path (otherwise, e.g. a triple root or two critical points), with
K = Q[X]/(q) (``NumberField``):

* G = gcd(F(alpha, Y), F_Y(alpha, Y)) in K[Y], of degree k >= 1;
* generic position holds iff G is a multiple of (Y - beta)^k, beta = -G_{k-1}/(k G_k)
  in K: the fibre's only critical point is (alpha, beta), of multiplicity k + 1;
  otherwise ``NotGeneric`` (the caller shears again).

Then the other points are the real roots of the square-free quotient
F(alpha, Y) / (Y - beta)^(k+1) (ball arithmetic), and (alpha, beta) is singular iff
F_X(alpha, beta) = 0: decided by a ball excluding 0, else exactly in K.
On a non-critical fibre all roots of F(alpha, Y) are simple and isolated directly.
"""
import flint

from .numberfield import NumberField
from .realroots import NeedPrecision, real_roots_balls


class NotGeneric(Exception):
    """A critical fibre carries more than one critical point: shear again."""


def eval_in(element, alpha):
    """An element of K (fmpq_poly) at the ball alpha."""
    element = flint.fmpq_poly(element)
    return element.numer()(alpha) / element.denom()


def _horner(coeffs, value):
    acc = coeffs[-1]
    for c in reversed(coeffs[:-1]):
        acc = acc * value + c
    return acc


class FactorData:
    """What is shared by all roots of one irreducible factor q: the fibre polynomials
    and, computed only when needed, the exact data in K = Q[X]/(q).

    Exact: G = gcd(F, F_Y) in K[Y] up to a factor, G = g_k Y^k + g_(k-1) Y^(k-1) + ...;
    with D = k g_k and N = g_(k-1), beta = -N/D. Generic position:
    D^k G = g_k (D Y + N)^k. Singular: D^m F_X(alpha, -N/D) = 0 (m = deg F_X).
    All identities are checked in K without inverting anything."""

    def __init__(self, q, Fy, dFy, dFx, critical):
        self.q, self.Fy, self.dFy, self.dFx, self.critical = q, Fy, dFy, dFx, critical
        self.K = None
        self.k = self.num = self.den = None
        self.singular = None  # the same for all roots of q (one element of K)

    def exact(self):
        """Compute G, k, N, D in K (once); NotGeneric if two critical points."""
        if self.K is not None:
            return
        self.K = K = NumberField(self.q)
        G = K.gcd(K.poly(self.Fy), K.poly(self.dFy))
        k = len(G) - 1
        if k < 1:
            raise NotGeneric("critical factor without common root (leading coefficient vanishes)")
        num, den = G[k - 1], K.reduce(G[k] * k)
        if k > 1:
            lhs = [K.reduce(c * den ** k) for c in G]
            rhs = [K.reduce(G[k] * c) for c in K.linear_power(den, num, k)]
            if any(not K.is_zero(u - v) for u, v in zip(lhs, rhs)):
                raise NotGeneric("more than one critical point on a fibre")
        self.k, self.num, self.den = k, num, den

    def is_singular(self, alpha, beta):
        """F_X(alpha, beta) = 0? A ball excluding 0 decides (for every root of q); else the
        exact test in K."""
        if self.singular is None:
            value = _horner([c(alpha) for c in self.dFx], beta) if self.dFx else None
            if value is not None and not value.contains(0):
                self.singular = False
            else:
                self.exact()
                K = self.K
                dFx = K.poly(self.dFx)
                self.singular = not dFx or K.is_zero(K.evaluate_homogeneous(dFx, -self.num, self.den))
        return self.singular

    def fast_beta(self, alpha):
        """(beta ball, k = 1) by the fast certified path, or None if it does not decide."""
        if self.K is not None:
            return None
        dF = [flint.acb(c(alpha)) for c in self.dFy]
        if len(dF) < 2:
            return None
        try:
            etas = flint.acb_poly(dF).roots(tol=2.0 ** (-flint.ctx.prec // 2), maxprec=flint.ctx.prec)
        except ValueError:
            return None
        F = [flint.acb(c(alpha)) for c in self.Fy]
        candidates = [eta for eta in etas if _horner(F, eta).contains(0)]
        if len(candidates) != 1:
            return None
        eta = candidates[0]
        if not eta.imag.contains(0):
            return None
        return eta.real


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
    """Sorted ``FibrePoint`` list of the fibre X = alpha and the index of its critical point.

    On a critical fibre F(alpha, Y) is divided k + 1 times by (Y - beta) in ball
    arithmetic (each remainder must contain 0); the quotient is square-free."""
    coeffs = [c(alpha) for c in data.Fy]
    if not data.critical:
        return [FibrePoint(y) for y in real_roots_balls(coeffs)], None
    beta = data.fast_beta(alpha)
    k = 1
    if beta is None:
        data.exact()
        beta = -eval_in(data.num, alpha) / eval_in(data.den, alpha)
        k = data.k
    for _ in range(k + 1):
        n = len(coeffs) - 1
        out = [None] * n
        acc = coeffs[n]
        for i in range(n, 0, -1):
            out[i - 1] = acc
            acc = coeffs[i - 1] + acc * beta
        if not acc.contains(0):
            raise NeedPrecision("deflation by the critical point left a remainder")
        coeffs = out
    others = [FibrePoint(y) for y in real_roots_balls(coeffs)]
    crit = FibrePoint(beta, True, data.is_singular(alpha, beta), k + 1)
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
