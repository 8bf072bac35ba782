"""The one reader of typed expressions: a small grammar, never Python.

Text from users, files and documents (polynomials of curves, parametrisations,
stored equations) is read by this recursive-descent parser and nothing else::

    expression := term (("+" | "-") term)*
    term       := unary (("*" | "/") unary)*
    unary      := ("+" | "-") unary | power
    power      := atom (("^" | "**") unary)?          right-associative: 2^3^2 = 2^9
    atom       := number | variable | "(" expression ")"
    number     := digits ["." digits] [("e" | "E") ["+" | "-"] digits]  |  "." digits [...]

``variable`` is one of the names the caller declares; any other name, any other
character (quotes, brackets, commas, ``=``, ``_``-prefixed names, attribute dots)
is refused with an ``InputError`` that names it and its column. So ``-x^2`` is
``-(x^2)``, and a missing operator (``2x``) is an error, not a guess.

The value is built directly as an exact rational function over Q: a pair
(numerator, denominator) of python-flint ``fmpq_mpoly`` in the declared
variables, reduced by their gcd with a monic denominator. Decimals are read
exactly (``0.1`` is 1/10). Exponents must be integer constants; a negative one
inverts. Limits keep hostile input cheap: the length of the text, the nesting
depth, the size of a number's exponent, and the degree and term count that a
power may produce are checked *before* the work is done (``InputError``).
"""
import math
import re
from fractions import Fraction

import flint

from freecad_cagd.core import budget
from freecad_cagd.core.errors import InputError

MAX_TEXT = 100_000        # characters of one expression
MAX_DEPTH = 100           # nested parentheses, unary signs and powers
MAX_DECIMAL_EXPONENT = 1000   # |e| in 1.5e-7
MAX_DEGREE = 2000         # total degree a power may create
MAX_TERMS = 200_000       # terms a power or product may create (estimated before expanding)
MAX_POWER = 10_000        # |n| in p^n

_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z][A-Za-z0-9_]*)
  | (?P<op>\*\*|[-+*/^()])
""", re.VERBOSE)


def _tokens(text):
    """``(kind, value, column)`` triples of ``text``; InputError at the first foreign character."""
    out = []
    pos = 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            raise _error(text, pos, "unexpected character %r" % text[pos])
        kind = match.lastgroup
        if kind != "space":
            out.append((kind, match.group(kind), pos))
        pos = match.end()
    out.append(("end", "", len(text)))
    return out


def _error(text, column, message):
    return InputError("cannot read %r: %s at column %d" % (_shorten(text), message, column + 1))


def _shorten(text, limit=60):
    return text if len(text) <= limit else text[:limit - 3] + "..."


def read_number(token):
    """A decimal literal as an exact ``Fraction`` (``"1.5e-3"`` -> 3/2000)."""
    mantissa, _, exponent = token.lower().partition("e")
    if exponent and abs(int(exponent)) > MAX_DECIMAL_EXPONENT:
        raise InputError("the number %s is beyond the limit 1e±%d" % (token, MAX_DECIMAL_EXPONENT))
    whole, _, decimals = mantissa.partition(".")
    value = Fraction(int(whole or "0") * 10 ** len(decimals) + int(decimals or "0"), 10 ** len(decimals))
    if exponent:
        value *= Fraction(10) ** int(exponent)
    return value


class Rational:
    """An exact rational function ``num / den`` (flint ``fmpq_mpoly``, same context),
    gcd(num, den) = 1 and ``den`` with leading coefficient 1."""
    __slots__ = ("num", "den")

    def __init__(self, num, den=None):
        ctx = num.context()
        if den is None:
            den = ctx.constant(1)
        if not den.is_constant():
            g = num.gcd(den)
            if not g.is_constant():
                num, den = _exact_div(num, g), _exact_div(den, g)
        lead = den.coeffs()[0]
        if lead != 1:
            num, den = num / lead, den / lead
        self.num, self.den = num, den

    def is_polynomial(self):
        return self.den.is_constant()

    def constant_value(self):
        """The value as a ``Fraction`` if this is a constant, else None."""
        if not (self.num.is_constant() and self.den.is_constant()):
            return None
        c = self.num.coeffs()[0] if not self.num.is_zero() else flint.fmpq(0)
        return Fraction(int(c.p), int(c.q))

    def __add__(self, other):
        if self.den == other.den:
            return Rational(self.num + other.num, self.den)
        return Rational(self.num * other.den + other.num * self.den, self.den * other.den)

    def __neg__(self):
        return Rational(-self.num, self.den)

    def __sub__(self, other):
        return self + (-other)

    def __mul__(self, other):
        _check_product_size(self, other)
        return Rational(self.num * other.num, self.den * other.den)

    def inverse(self):
        if self.num.is_zero():
            raise InputError("division by zero")
        return Rational(self.den, self.num)

    def __truediv__(self, other):
        return self * other.inverse()

    def __pow__(self, n):
        if n < 0:
            return self.inverse() ** (-n)
        _check_power_size(self, n)
        return Rational(self.num ** n, self.den ** n)


def _exact_div(a, b):
    q, r = divmod(a, b)
    assert r.is_zero()
    return q


def _degree(p):
    return 0 if p.is_zero() else int(p.total_degree())


def _check_product_size(a, b):
    degree = max(_degree(a.num) + _degree(b.num), _degree(a.den) + _degree(b.den))
    if degree > MAX_DEGREE:
        raise InputError("the expression's degree would exceed the limit of %d" % MAX_DEGREE)
    if len(a.num) * len(b.num) > MAX_TERMS and _dense_terms(a.num.context().nvars(), degree) > MAX_TERMS:
        raise InputError("the expression would have more than %d terms" % MAX_TERMS)


def _check_power_size(a, n):
    if n > MAX_POWER:
        raise InputError("the exponent %d is beyond the limit of %d" % (n, MAX_POWER))
    base = max(_degree(a.num), _degree(a.den))
    if base * n > MAX_DEGREE:
        raise InputError("the power's degree %d would exceed the limit of %d" % (base * n, MAX_DEGREE))
    terms = max(len(a.num), len(a.den))
    if terms > 1 and _dense_terms(a.num.context().nvars(), base * n) > MAX_TERMS \
            and math.comb(terms + n - 1, n) > MAX_TERMS:
        raise InputError("the power would have more than %d terms" % MAX_TERMS)


def _dense_terms(nvars, degree):
    """Number of monomials of total degree <= ``degree`` in ``nvars`` variables."""
    return math.comb(degree + nvars, nvars)


class _Parser:
    def __init__(self, text, ctx):
        self.text = text
        self.ctx = ctx
        self.names = {name: Rational(g) for name, g in zip(ctx.names(), ctx.gens())}
        self.tokens = _tokens(text)
        self.i = 0
        self.depth = 0

    def peek(self):
        return self.tokens[self.i]

    def take(self):
        token = self.tokens[self.i]
        self.i += 1
        return token

    def fail(self, token, message):
        raise _error(self.text, token[2], message)

    def nested(self, rule):
        """``rule()`` one nesting level deeper (parentheses, signs, exponents), bounded."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.fail(self.peek(), "nesting deeper than %d" % MAX_DEPTH)
        value = rule()
        self.depth -= 1
        return value

    def parse(self):
        if self.peek()[0] == "end":
            raise InputError("empty expression")
        value = self.expression()
        token = self.peek()
        if token[0] != "end":
            what = "missing operator before %r" if token[0] in ("number", "name") or token[1] == "(" \
                else "unexpected %r"
            self.fail(token, what % token[1])
        return value

    def expression(self):
        value = self.term()
        while self.peek()[1] in ("+", "-") and self.peek()[0] == "op":
            op = self.take()[1]
            rhs = self.term()
            value = value + rhs if op == "+" else value - rhs
        return value

    def term(self):
        value = self.unary()
        while self.peek()[1] in ("*", "/") and self.peek()[0] == "op":
            token = self.take()
            rhs = self.unary()
            if token[1] == "*":
                value = value * rhs
            elif rhs.num.is_zero():
                self.fail(token, "division by zero")
            else:
                value = value / rhs
        return value

    def unary(self):
        token = self.peek()
        if token[0] == "op" and token[1] in ("+", "-"):
            self.take()
            value = self.nested(self.unary)
            return -value if token[1] == "-" else value
        return self.power()

    def power(self):
        base = self.atom()
        token = self.peek()
        if token[0] == "op" and token[1] in ("^", "**"):
            self.take()
            n = self.nested(self.unary).constant_value()
            if n is None or n.denominator != 1:
                self.fail(token, "the exponent must be an integer constant")
            if n < 0 and base.num.is_zero():
                self.fail(token, "division by zero")
            if abs(n) > MAX_POWER:
                self.fail(token, "the exponent %s is beyond the limit of %d" % (n, MAX_POWER))
            return base ** int(n)
        return base

    def atom(self):
        token = self.take()
        kind, value = token[0], token[1]
        if kind == "number":
            return self.constant(read_number(value))
        if kind == "name":
            if value not in self.names:
                declared = ", ".join(self.ctx.names()) or "none"
                self.fail(token, "unknown variable %r (the variables are %s)" % (value, declared))
            return self.names[value]
        if value == "(":
            inner = self.nested(self.expression)
            close = self.take()
            if close[1] != ")":
                self.fail(close, "expected ')'" if close[0] != "end" else "missing ')'")
            return inner
        self.fail(token, "unexpected end of expression" if kind == "end" else "unexpected %r" % value)

    def constant(self, value):
        return Rational(self.ctx.constant(flint.fmpq(value.numerator, value.denominator)))


def context(names):
    """The flint context of polynomials over Q in ``names`` (lexicographic order)."""
    return flint.fmpq_mpoly_ctx.get(tuple(names), "lex")


def parse_rational_function(text, variables):
    """``text`` as an exact ``Rational`` in the declared ``variables`` (see module docstring)."""
    budget.check("reading an expression")
    if not isinstance(text, str):
        raise InputError("an expression must be text, got %s" % type(text).__name__)
    if len(text) > MAX_TEXT:
        raise InputError("the expression is longer than %d characters" % MAX_TEXT)
    names = tuple(variables)
    for name in names:
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
            raise InputError("%r cannot be a variable name" % name)
    if len(set(names)) != len(names):
        raise InputError("variable names repeat: %s" % ", ".join(names))
    return _Parser(text, context(names)).parse()
