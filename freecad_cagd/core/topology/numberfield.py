"""Exact arithmetic on a critical fibre x = alpha: the number field K = Q[x]/(q).

alpha is a root of the irreducible polynomial q, so every polynomial expression
in alpha is an element of K: an fmpq_poly of degree < deg q, reduced mod q,
inverted by the extended Euclidean algorithm (s a + t q = 1 => 1/a = s).
Polynomials in y over K are lists of such elements (index = power of y).
With them the fibre polynomial f(alpha, y) is handled exactly: gcd with
f_y(alpha, y) (its degree k = multiplicity - 1 of the critical point), the
generic-position test gcd = (y - beta)^k (one critical point on the fibre,
section 4 of the notes) with beta = -c_{k-1}/k in K, exact deflation by
(y - beta), and exact zero tests such as f_x(alpha, beta) = 0 (singular point).
"""
import flint


class NumberField:
    """K = Q[x]/(q) for an irreducible fmpq_poly/fmpz_poly q."""

    def __init__(self, q):
        self.q = flint.fmpq_poly(q)

    def reduce(self, a):
        a = flint.fmpq_poly(a)
        return a % self.q if a.degree() >= self.q.degree() else a

    def mul(self, a, b):
        return self.reduce(a * b)

    def inv(self, a):
        g, s, _ = a.xgcd(self.q)
        if g.degree() != 0:
            raise ZeroDivisionError("not invertible in K")
        return self.reduce(s / g[0])

    def is_zero(self, a):
        return self.reduce(a).is_zero()

    # polynomials in y over K -------------------------------------------------
    def poly(self, coeffs):
        out = [self.reduce(c) for c in coeffs]
        return self.trim(out)

    @staticmethod
    def trim(p):
        while p and p[-1].is_zero():
            p.pop()
        return p

    def rem(self, a, b):
        """a mod b in K[y] (b non-zero, trimmed)."""
        a = list(a)
        inv_lead = self.inv(b[-1])
        while len(a) >= len(b):
            factor = self.mul(a[-1], inv_lead)
            shift = len(a) - len(b)
            for i, c in enumerate(b):
                a[shift + i] = self.reduce(a[shift + i] - factor * c)
            a.pop()
            self.trim(a)
        return a

    def monic(self, a):
        inv_lead = self.inv(a[-1])
        return [self.mul(c, inv_lead) for c in a]

    def gcd(self, a, b):
        """Monic gcd in K[y]."""
        a, b = self.trim(list(a)), self.trim(list(b))
        while b:
            a, b = b, self.rem(a, b)
        return self.monic(a)

    def divide_linear(self, a, beta):
        """Quotient of a by (y - beta) (synthetic division) and the remainder a(beta)."""
        n = len(a) - 1
        out = [None] * n
        acc = a[n]
        for i in range(n, 0, -1):
            out[i - 1] = acc
            acc = self.reduce(a[i - 1] + acc * beta)
        return out, acc

    def evaluate(self, a, value):
        """a(value) for a in K[y], value in K (Horner)."""
        acc = flint.fmpq_poly([])
        for c in reversed(a):
            acc = self.reduce(acc * value + c)
        return acc

    def power_of_linear(self, beta, k):
        """(y - beta)^k in K[y]."""
        out = [flint.fmpq_poly([1])]
        for _ in range(k):
            shifted = [flint.fmpq_poly([])] + out
            for i, c in enumerate(out):
                shifted[i] = self.reduce(shifted[i] - beta * c)
            out = shifted
        return out
