"""Checks of user-supplied numbers, shared by the command line, the document API and core.

Each check returns the value in the form the mathematics uses (a float, a unit
vector, a side name) or raises ``InputError`` with a message naming ``what``.
"""
import math

import numpy as np

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.precision import DOUBLE_RESOLUTION

def finite(value, what):
    """``value`` as a finite float, else ``InputError`` naming ``what``."""
    if isinstance(value, str):
        raise InputError("%s must be a number, got the text %r" % (what, value))
    if isinstance(value, bool):
        raise InputError("%s must be a number, got %r" % (what, value))
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InputError("%s must be a number, got %r" % (what, value))
    if not math.isfinite(x):
        raise InputError("%s must be finite, got %r" % (what, value))
    return x


def positive(value, what):
    """``value`` as a finite float > 0."""
    x = finite(value, what)
    if x <= 0.0:
        raise InputError("%s must be > 0, got %r" % (what, value))
    return x


def tolerance(value, what="the tolerance", size=None):
    """A tolerance: a finite float > 0 and, for a model of ``size`` (its bounding-box
    diagonal), at least ``precision.DOUBLE_RESOLUTION * size``: below that double precision
    cannot deliver it."""
    tol = positive(value, what)
    if size is not None and tol < DOUBLE_RESOLUTION * size:
        raise InputError("%s %g is below what double precision resolves on a model of size %g "
                         "(at least %.3g)" % (what, tol, size, DOUBLE_RESOLUTION * size))
    return tol


def count(value, what):
    """``value`` as a whole number >= 1 (an integral float such as 3.0 is accepted; 2.5, True
    or the text "3" are refused)."""
    if isinstance(value, (bool, str)):
        raise InputError("%s must be a whole number, got %r" % (what, value))
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InputError("%s must be a whole number, got %r" % (what, value))
    if not (math.isfinite(x) and x.is_integer() and x >= 1):
        raise InputError("%s must be a whole number >= 1, got %r" % (what, value))
    return int(x)


def unit_normal(normal, what="the plane normal"):
    """Three finite numbers, not all zero, as a unit numpy vector."""
    if isinstance(normal, str):
        raise InputError("%s must be three numbers, got the text %r" % (what, normal))
    try:
        n = np.array([float(v) for v in normal], dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InputError("%s must be three numbers, got %r" % (what, normal))
    if n.shape != (3,):
        raise InputError("%s must be three numbers, got %r" % (what, normal))
    if not np.all(np.isfinite(n)):
        raise InputError("%s must be three finite numbers, got %r" % (what, normal))
    length = float(np.linalg.norm(n))
    if length == 0.0:
        raise InputError("%s must not be the zero vector" % what)
    return n / length

