"""Pure mathematics of the workbench (numpy, sympy, python-flint); never imports FreeCAD.

Names are exported lazily (PEP 562) from the modules that hold them.
"""
from freecad_cagd.lazy_exports import lazy_exports

_EXPORTS = {
    "InputError": "freecad_cagd.core.errors",
    "BSplineCurve": "freecad_cagd.core.bspline_curve",
    "BSplineSurface": "freecad_cagd.core.bspline_surface",
    "BezierCurve": "freecad_cagd.core.bezier",
    "BezierPatch": "freecad_cagd.core.bezier",
}


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
