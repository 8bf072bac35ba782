"""Pure mathematics of the workbench (numpy, sympy, python-flint); never imports FreeCAD.

Names are exported lazily (PEP 562) from the modules that hold them.
"""
import importlib

_EXPORTS = {
    "InputError": "freecad_cagd.core.errors",
    "BSplineCurve": "freecad_cagd.core.bspline_curve",
    "BSplineSurface": "freecad_cagd.core.bspline_surface",
    "BezierCurve": "freecad_cagd.core.bezier",
    "BezierPatch": "freecad_cagd.core.bezier",
}


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError("module 'freecad_cagd.core' has no attribute %r" % name)
    return getattr(importlib.import_module(_EXPORTS[name]), name)


def __dir__():
    return sorted(list(globals()) + list(_EXPORTS))
