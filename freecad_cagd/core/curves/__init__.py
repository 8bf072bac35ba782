"""Curves as chains of polynomial spans, built on and checked against their true carrier.

Module map:

* ``bezier_spans``: many Bezier spans evaluated at once; Hermite spans from end points
  and derivatives; Newton foot points; chord-tolerance step counts.
* ``chain``: ``SpanChain`` (spans, breaks, carrier records, check report); lossless
  ``to_bspline``; ``sample`` at a chord tolerance; arc length.
* ``build``: ``build_chains`` - adaptive cubic Hermite chains from a carrier's exact
  points and tangents, refined and coarsened against the true curve.
* ``section_carrier``: ``SectionCarrier`` (plane sections ``N - d W = 0`` of Bezier
  patches, exact tangents and curvatures by the chain rule) and ``plane_frame``.
* ``primitives``: exact lines and arcs recognised from the true points of a chain.
* ``lsq_spline``: least-squares B-splines with simple (or given) knots, many curves in one
  banded solve.
* ``compact``: the form a branch is written in (line, arc, compact quintic B-spline
  within what the chain leaves of the tolerance, or the chain itself).
* ``assemble``: the chains of one component concatenated, branches split at corners.
* ``section_chains``: section pieces and components as chains (the tracer side).
* ``closed_form``: chains of the closed-form sections of elementary surfaces.
* ``exact_pieces``: offset sources sampled on a chain's true curve (exact frames).
* ``frame_interpolant``: Chebyshev interpolants of those exact frames, span by span, with
  exact evaluation where a span does not converge.
* ``offset_curves``: the trimmed offset as lines, arcs and chains on the true offset, and
  the forms a sketch writes them in.
* ``joined``: consecutive forms as one B-spline (exact: degree elevation, C0 junctions);
  points along a B-spline form at a chord tolerance.
* ``bernstein_bounds``: polynomials composed with curves, Bernstein coefficients on
  ``[0, 1]`` and on boxes, with rounding margins.
* ``certify``: certified bounds of each span's distance to its true curve (section patches,
  straight and quadric or toric closed-form curves), recorded in the chains' checks.
"""
from freecad_cagd.lazy_exports import lazy_exports

_EXPORTS = {
    "SpanChain": "freecad_cagd.core.curves.chain",
    "build_chains": "freecad_cagd.core.curves.build",
    "SectionCarrier": "freecad_cagd.core.curves.section_carrier",
    "plane_frame": "freecad_cagd.core.curves.section_carrier",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
