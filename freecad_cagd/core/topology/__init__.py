"""Exact topology of real plane algebraic curves and tracing guided by it.

Section 4 of the notes (González-Vega & Necula, CAGD 19, 2002): discriminant
with respect to y, certified real roots of the critical abscissas, a generic
shear, the real points of each critical fibre, branch counts left and right,
the graph, and predictor-corrector tracing of each edge.

Modules: ``polynomial`` (parsing, exact integer form, square-free part, shear),
``numberfield`` (exact arithmetic on a fibre), ``realroots`` (certified real
roots with balls), ``fibres`` (points of one fibre), ``decomposition`` (fibres,
cells, arcs in a box), ``bounds`` (a finite box for the whole plane), ``graph``
(``CurveTopology``), ``tracing`` (predictor-corrector), ``analysis`` (``analyze``).
"""
from .analysis import UncertifiedTopology, analyze
from .graph import CurveTopology
from .polynomial import parse_polynomial

__all__ = ["analyze", "CurveTopology", "parse_polynomial", "UncertifiedTopology"]
