"""The exact bridge: python-flint polynomials over Q and their conversions.

Exact polynomials are flint ``fmpq_mpoly`` in a named context (lexicographic
order). At the boundaries they meet plain dicts ``{exponent tuple: Fraction}``,
sympy expressions (for sympy's own algorithms: Gröbner bases, subresultants) and
typed text, which only the grammar of ``poly.parse`` reads. Every conversion
here is structural (coefficients and exponents are copied); no text is
evaluated.
"""
import math
from fractions import Fraction

import flint
import numpy as np

from freecad_cagd.core.errors import InputError

from .parse import Rational, context, parse_rational_function


def fq(value):
    """``value`` (int, fmpz, Fraction, float taken exactly, sympy Rational) as ``flint.fmpq``."""
    if isinstance(value, flint.fmpq):
        return value
    if isinstance(value, (int, flint.fmpz)):
        return flint.fmpq(value)
    if isinstance(value, float):
        value = Fraction(value)
    if hasattr(value, "p") and hasattr(value, "q") and not isinstance(value, Fraction):
        return flint.fmpq(int(value.p), int(value.q))
    value = Fraction(value)
    return flint.fmpq(value.numerator, value.denominator)


def to_fraction(value):
    return Fraction(int(value.p), int(value.q))


def to_dict(poly):
    """``{exponents: Fraction}`` of a flint polynomial."""
    return {tuple(int(e) for e in m): to_fraction(c) for m, c in zip(poly.monoms(), poly.coeffs())}


def from_dict(coeffs, ctx):
    return ctx.from_dict({tuple(m): fq(c) for m, c in coeffs.items() if c != 0})


def to_sympy(poly, symbols):
    """The sympy expression of a flint polynomial, its variables mapped to ``symbols``."""
    import sympy
    if poly.is_zero():
        return sympy.Integer(0)
    terms = {tuple(int(e) for e in m): sympy.Rational(int(c.p), int(c.q))
             for m, c in zip(poly.monoms(), poly.coeffs())}
    return sympy.Poly.from_dict(terms, *symbols).as_expr()


def rational_to_sympy(rational, symbols):
    """The sympy expression ``num / den`` of an exact ``Rational`` function."""
    return to_sympy(rational.num, symbols) / to_sympy(rational.den, symbols)


def from_sympy(expr, symbols, ctx):
    """The flint polynomial (in ``ctx``) of a sympy polynomial expression in ``symbols``;
    InputError when it is not a polynomial with rational coefficients."""
    import sympy
    try:
        poly = sympy.Poly(expr, *symbols)
    except sympy.PolynomialError as exc:
        raise InputError("not a polynomial in %s: %s" % (", ".join(map(str, symbols)), exc))
    if not (poly.domain.is_QQ or poly.domain.is_ZZ):
        raise InputError("the coefficients must be rational numbers, got domain %s" % poly.domain)
    pad = ctx.nvars() - len(symbols)
    return ctx.from_dict({tuple(int(e) for e in m) + (0,) * pad: fq(c) for m, c in poly.terms()})


def _rational_from_sympy(expr, variables):
    import sympy
    if not isinstance(expr, sympy.Expr):
        raise InputError("not an expression: %r" % (expr,))
    symbols = [sympy.Symbol(v) for v in variables]
    unknown = expr.free_symbols - set(symbols)
    if unknown:
        raise InputError("unknown variable(s) %s: the expression must be in %s"
                         % (", ".join(sorted(map(str, unknown))), ", ".join(variables) or "no variables"))
    if expr.has(sympy.Float):  # a float written 0.1 means 1/10, as in typed text
        expr = sympy.nsimplify(expr, rational=True)
    num, den = sympy.fraction(sympy.together(expr))
    ctx = context(variables)
    return Rational(from_sympy(num, symbols, ctx), from_sympy(den, symbols, ctx))


def read_rational(value, variables):
    """Typed text (read by the grammar of ``poly.parse``) or a sympy expression, as an exact
    ``Rational`` function in ``variables``."""
    if isinstance(value, str):
        return parse_rational_function(value, variables)
    if isinstance(value, (int, Fraction)) and not isinstance(value, bool):
        return Rational(context(variables).constant(fq(value)))
    return _rational_from_sympy(value, variables)


def read_polynomial(value, variables):
    """Text, a sympy expression, or ``{exponents: coefficient}`` as an exact flint polynomial
    in ``variables`` (a float coefficient is taken as the dyadic rational it is)."""
    if isinstance(value, dict):
        ctx = context(variables)
        try:
            return from_dict({tuple(int(e) for e in m): c for m, c in value.items()}, ctx)
        except (TypeError, ValueError) as exc:
            raise InputError("not a polynomial coefficient table: %s" % exc)
    rational = read_rational(value, variables)
    if not rational.is_polynomial():
        raise InputError("%s is not a polynomial in %s (it divides by a polynomial)"
                         % (_describe(value), ", ".join(variables)))
    return rational.num / rational.den.coeffs()[0]


def _describe(value):
    text = str(value)
    return repr(text if len(text) <= 60 else text[:57] + "...")


def rational(numerator, denominator=1):
    """The exact rational ``numerator / denominator`` (flint ``fmpq``)."""
    return flint.fmpq(numerator, denominator)


def rational_matrix(rows, cols):
    """A ``rows x cols`` zero matrix over Q (flint ``fmpq_mat``), filled by the caller."""
    return flint.fmpq_mat(rows, cols)


def integer_matrix(entries):
    """The matrix over Z of a list of integer rows (flint ``fmpz_mat``: exact rank, kernel)."""
    return flint.fmpz_mat(entries)


def univariate(coeffs, integer=False):
    """The univariate polynomial ``sum c_k x^k`` (flint ``fmpz_poly`` or ``fmpq_poly``), whose
    ``complex_roots``/``factor`` are certified."""
    return (flint.fmpz_poly if integer else flint.fmpq_poly)(list(coeffs))


def integer_context(names):
    """The flint context of polynomials over Z in ``names`` (lexicographic order)."""
    return flint.fmpz_mpoly_ctx.get(tuple(names), "lex")


def primitive(poly):
    """``poly`` scaled to integer coefficients with gcd 1 and a positive leading coefficient."""
    if poly.is_zero():
        return poly
    coeffs = poly.coeffs()
    den = math.lcm(*(int(c.q) for c in coeffs))
    nums = [int(c.p) * (den // int(c.q)) for c in coeffs]
    g = math.gcd(*nums)
    return poly * flint.fmpq(den, g if coeffs[0] > 0 else -g)


def radical(poly):
    """Product of the distinct irreducible factors (square-free part) and their multiplicities."""
    _, factors = poly.factor_squarefree()
    result = poly.context().constant(1)
    mults = []
    for f, e in factors:
        if not f.is_constant():
            result = result * f
            mults.append(int(e))
    return result, mults


def total_degree(poly):
    return max((sum(int(e) for e in m) for m in poly.monoms()), default=0)


def scaled_floats(poly):
    """The coefficients divided exactly by the largest in absolute value, as floats (no
    overflow for huge exact coefficients)."""
    exact = poly.coeffs()
    top = max((abs(c) for c in exact), default=flint.fmpq(1))
    return [float(c / top) for c in exact]


def poly_str(poly, max_digits=30):
    """Readable form: exact (``3*x^2*y - 1/2``) for small rationals, else normalised floats.

    Equations specialised from float data have huge exact coefficients; they are
    printed scaled to a largest coefficient of 1, with 17 significant digits.
    """
    coeffs = poly.coeffs()
    if all(len(str(c)) <= max_digits for c in coeffs):
        return str(poly)
    names = poly.context().names()
    scale = max(abs(c) for c in coeffs)  # exact: huge integer coefficients overflow floats
    terms = []
    for m, c in zip(poly.monoms(), poly.coeffs()):
        mono = "*".join(n if int(e) == 1 else "%s^%d" % (n, int(e)) for n, e in zip(names, m) if int(e))
        terms.append("%.17g" % float(c / scale) + ("*" + mono if mono else ""))
    return " + ".join(terms).replace("+ -", "- ")


def parse_rational(texts, params):
    """Numerators and common denominator of the parametrisation ``texts`` in ``params``.

    Returns ``(ctx, numerators, denominator)`` in the flint context of ``params``
    with ``gcd(numerators, denominator) = 1``. ``InputError`` for text that is
    not a rational function of ``params`` only, for a zero denominator, or for
    a constant parametrisation.
    """
    exprs = [read_rational(text, params) for text in texts]
    ctx = context(params)
    nums, dens = [e.num for e in exprs], [e.den for e in exprs]
    common = dens[0]
    for d in dens[1:]:
        common = common * (d // common.gcd(d))
    numerators = [n * (common // d) for n, d in zip(nums, dens)]
    g = common
    for n in numerators:
        g = g.gcd(n)
    if not g.is_constant():
        numerators = [n // g for n in numerators]
        common = common // g
    if all((n // common).is_constant() and (n // common) * common == n for n in numerators):
        raise InputError("the parametrisation is constant: it describes a point, not a curve or surface")
    return ctx, numerators, common


def from_float_grid(c, ctx):
    """The exact polynomial ``sum c[i, j] s^i t^j`` (each float taken as the dyadic rational it
    is) in the two-variable context ``ctx``."""
    return ctx.from_dict({(int(i), int(j)): fq(float(v)) for (i, j), v in np.ndenumerate(c) if v != 0.0}) \
        if np.any(c) else ctx.constant(0)


def to_float_grid(poly, shape):
    """The 2-D float coefficient array (``shape``) of a polynomial in two variables."""
    c = np.zeros(shape)
    for mon, val in zip(poly.monoms(), poly.coeffs()):
        c[mon[0], mon[1]] = float(val)
    return c


def round_relative(c, bits=40):
    """Float coefficients rounded to ``bits`` bits relative to the largest (short exact
    rationals keep the exact gcd fast)."""
    m = np.max(np.abs(c))
    if m == 0.0:
        return c
    q = 2.0 ** (np.floor(np.log2(m)) - bits)
    return np.round(c / q) * q


def unit_interval_roots(poly):
    """The real roots in [0, 1] (floats, sorted) of a polynomial in the first variable only,
    isolated by flint's certified complex roots."""
    coeffs = {int(mon[0]): c for mon, c in zip(poly.monoms(), poly.coeffs())}
    deg = max(coeffs)
    if deg == 0:
        return []
    den = math.lcm(*(int(c.q) for c in coeffs.values()))
    p = univariate([int(coeffs.get(i, 0) * den) for i in range(deg + 1)], integer=True)
    out = []
    for root, _mult in p.complex_roots():
        if abs(float(root.imag.mid())) <= float(root.imag.rad()) + 1e-12 * (1 + abs(float(root.real.mid()))):
            x = float(root.real.mid())
            if -1e-9 <= x <= 1 + 1e-9:
                out.append(min(max(x, 0.0), 1.0))
    return sorted(out)
