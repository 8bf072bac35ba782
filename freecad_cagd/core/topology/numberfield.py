"""Exact arithmetic on a critical fibre x = alpha: the number field K = Q[x]/(q).

alpha is a root of the irreducible polynomial q, so every polynomial expression
in alpha is an element of K: an fmpq_poly of degree < deg q, reduced mod q.
Polynomials in y over K are lists of such elements (index = power of y). No
element is ever inverted (inversion in K is slow for the large heights met
here): the gcd in K[y] is computed by pseudo-remainders (a <- lc(b) a - lc(a)
y^s b), removing the rational content of each remainder, so it is known up to
a non-zero factor of K, which is all the callers need.
"""
import flint


class NumberField:
    """K = Q[x]/(q) for an irreducible fmpq_poly/fmpz_poly q."""

    def __init__(self, q):
        self.q = flint.fmpq_poly(q)

    def reduce(self, a):
        a = flint.fmpq_poly(a)
        return a % self.q if a.degree() >= self.q.degree() else a

    def is_zero(self, a):
        return self.reduce(a).is_zero()

    def poly(self, coeffs):
        """A polynomial in y with coefficients reduced into K, trimmed."""
        return self.trim([self.reduce(c) for c in coeffs])

    @staticmethod
    def trim(p):
        while p and p[-1].is_zero():
            p.pop()
        return p

    @staticmethod
    def _without_content(p):
        """p times a rational so that its coefficients are coprime integers."""
        g, l = flint.fmpz(0), flint.fmpz(1)
        for c in p:
            for v in c.coeffs():
                if v != 0:
                    g = g.gcd(v.p)
                    l = l * v.q // l.gcd(v.q)
        if g == 0 or (g == 1 and l == 1):
            return p
        s = flint.fmpq(l, g)
        return [c * s for c in p]

    def prem(self, a, b):
        """A non-zero K-multiple of a mod b (pseudo-remainder)."""
        a = list(a)
        lb = b[-1]
        while len(a) >= len(b):
            la, shift = a[-1], len(a) - len(b)
            a = [self.reduce(lb * c) for c in a]
            for i, c in enumerate(b):
                a[shift + i] = self.reduce(a[shift + i] - la * c)
            a.pop()
            self.trim(a)
        return self._without_content(a)

    def gcd(self, a, b):
        """gcd of a and b in K[y], up to a non-zero factor of K."""
        a, b = self.trim(list(a)), self.trim(list(b))
        while b:
            a, b = b, self.prem(a, b)
        return a

    def evaluate_homogeneous(self, p, num, den):
        """den^deg(p) * p(num/den) = sum_j p_j num^j den^(deg p - j) in K (no inversion)."""
        n = len(p) - 1
        acc = flint.fmpq_poly([])
        num_pow = flint.fmpq_poly([1])
        den_pows = [flint.fmpq_poly([1])]
        for _ in range(n):
            den_pows.append(self.reduce(den_pows[-1] * den))
        for j, c in enumerate(p):
            acc = self.reduce(acc + c * self.reduce(num_pow * den_pows[n - j]))
            num_pow = self.reduce(num_pow * num)
        return acc

    def linear_power(self, den, num, k):
        """(den y + num)^k in K[y]."""
        out = [flint.fmpq_poly([1])]
        for _ in range(k):
            shifted = [flint.fmpq_poly([])] * (len(out) + 1)
            for i, c in enumerate(out):
                shifted[i] = self.reduce(shifted[i] + num * c)
                shifted[i + 1] = self.reduce(shifted[i + 1] + den * c)
            out = shifted
        return out
