"""Polynomials: the one reader of typed expressions, the one exact (flint) bridge, and the
float dense forms the numerics share.

Modules, stacked: ``basis`` (exact power <-> Bernstein change of basis), ``dense``
(float power forms: basis matrices, Horner, batched real roots, 2-D arithmetic),
``subdivision`` (common zeros on [0, 1]^2 by Bernstein subdivision), ``parse`` (the
grammar of typed expressions, built directly as exact rational functions; never
Python), ``exact`` (flint polynomials over Q and Z: structural conversions to dicts,
sympy and float grids, certified univariate roots, matrices; the only place outside
``topology`` that imports python-flint).
"""
