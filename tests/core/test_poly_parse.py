"""Typed text is data: the expression grammar (``core.poly.parse``) reads it exactly and
runs nothing.

Truth for the grammar is sympy arithmetic on the same expression trees, built from
sympy objects (never from text). Hostile text (Python code, attribute access,
calls, comprehensions) is refused with an InputError; a canary file that the code
would create never appears. The same text through the CLI, a document and the
project's JSON files: ``tests/test_hostile_input.py``.
"""
import random
from fractions import Fraction

import pytest
import sympy as sp

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.poly.exact import read_polynomial, read_rational, to_dict
from freecad_cagd.core.poly.parse import parse_rational_function

X, Y = sp.symbols("x y")


def _random_tree(rng, depth):
    """(text, sympy value) of a random expression in x, y with + - * / ^ and decimals."""
    if depth == 0 or rng.random() < 0.25:
        kind = rng.randrange(4)
        if kind == 0:
            return "x", X
        if kind == 1:
            return "y", Y
        if kind == 2:
            n = rng.randint(0, 99)
            return str(n), sp.Integer(n)
        whole, frac, exp = rng.randint(0, 9), rng.randint(0, 999), rng.randint(-3, 3)
        text = "%d.%03de%d" % (whole, frac, exp)
        return text, sp.Rational(whole * 1000 + frac, 1000) * sp.Rational(10) ** exp
    op = rng.choice("+-*/^u")
    a_text, a = _random_tree(rng, depth - 1)
    if op == "u":
        return "-(%s)" % a_text, -a
    if op == "^":
        n = rng.randint(0, 3)
        return "(%s)%s%d" % (a_text, rng.choice(["^", "**"]), n), a ** n
    b_text, b = _random_tree(rng, depth - 1)
    if op == "/" and sp.simplify(b) == 0:
        op = "*"
    value = {"+": a + b, "-": a - b, "*": a * b, "/": a / b}[op]
    return "(%s) %s (%s)" % (a_text, op, b_text), value


@pytest.mark.parametrize("seed", range(6))
def test_random_expressions_equal_sympy_arithmetic(seed):
    rng = random.Random(seed)
    for _ in range(25):
        text, truth = _random_tree(rng, 4)
        value = read_rational(text, ("x", "y"))
        num, den = sp.fraction(sp.cancel(sp.together(truth)))
        ours = sp.Poly.from_dict({m: sp.Rational(int(c.numerator), int(c.denominator))
                                  for m, c in to_dict(value.num).items()} or {(0, 0): 0}, X, Y).as_expr()
        ours_den = sp.Poly.from_dict({m: sp.Rational(int(c.numerator), int(c.denominator))
                                      for m, c in to_dict(value.den).items()}, X, Y).as_expr()
        assert sp.expand(ours * den - num * ours_den) == 0, text


def parse_number(text):
    """A constant expression's exact value."""
    return parse_rational_function(text, ()).constant_value()


def test_grammar_precedence_and_exact_numbers():
    assert to_dict(read_polynomial("-x^2", ("x",))) == {(2,): -1}          # -(x^2)
    assert parse_number("2^3^2") == 512                                     # right-associative
    assert parse_number("2**-2") == Fraction(1, 4)
    assert parse_number("0.1") == Fraction(1, 10)                           # decimals exact
    assert parse_number("1.5E-3") == Fraction(3, 2000)
    assert parse_number("10.") == 10 and parse_number(".5") == Fraction(1, 2)
    assert parse_number("1/3 - 1/3") == 0
    assert to_dict(read_polynomial("(x+y)^2 - x*y", ("x", "y"))) == {(2, 0): 1, (1, 1): 1, (0, 2): 1}
    r = read_rational("(x+1)/(x^2-1)", ("x",))                              # reduced: 1/(x - 1)
    assert to_dict(r.num) == {(0,): 1} and to_dict(r.den) == {(1,): 1, (0,): -1}


HOSTILE = [
    "__import__('os').system('touch CANARY')",
    "exec('open(\"CANARY\", \"w\")')",
    "x.__class__",
    "[x for x in ()]",
    "lambda: 1",
    "x; import os",
    "open('CANARY', 'w')",
    "x if 1 else y",
    "x == 1",
    "t==1",
    "[1,2]",
    "x @ y",
    "'x'",
    "2x",
    "x y",
    "(x",
    "x)",
    "",
    "x^y",
    "x^0.5",
    "1/0",
    "1/(x-x)",
    "x^100000",
    "(x+y+1)^1500",
    "1e99999*x",
    "(" * 400 + "x" + ")" * 400,
    "-" * 400 + "x",
    "z + 1",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_and_malformed_text_is_refused(text, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError) as info:
        read_rational(text, ("x", "y"))
    assert "\n" not in str(info.value)
    assert not (tmp_path / "CANARY").exists()
