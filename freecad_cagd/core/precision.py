"""Named tolerances: the few numbers that decide what "the same point", "on the curve" and
"near a critical value" mean, in one place instead of literals across the code.

* ``MODEL_RELATIVE``: the default tolerance of sections and offsets is this fraction of
  the model's size (its bounding-box diagonal); ``MIN_MODEL_SIZE`` keeps it positive for
  a degenerate model.
* ``JOIN_FACTOR``: curve pieces whose ends are closer than ``JOIN_FACTOR * tol`` are one
  node when sections are joined and when offset sources are chained; ``MIN_JOIN`` bounds
  it below (rounding).
* ``CRITICAL_RELATIVE``: a level closer than this fraction of a patch's height range to
  one of its critical values goes to the exact path of the section.
* ``DOUBLE_RESOLUTION``: a tolerance below this fraction of the model's size cannot be
  met in double precision (points are computed in doubles), and is refused up front
  rather than claimed.
* ``CONFUSION``: the distance below which OpenCASCADE takes two points as one
  (``Precision::Confusion``, model units): no curve written into a sketch is shorter, since
  an edge that short is degenerate there (it cannot be discretised).
* ``ROOT_IMAGINARY``, ``ROOT_SLACK``: a companion-matrix eigenvalue with
  ``|Im| <= ROOT_IMAGINARY (1 + |z|)`` counts as real, and as in ``[a, b]`` within
  ``ROOT_SLACK`` before Newton polishing (float root finding, not certified).
"""

MODEL_RELATIVE = 1e-7
DOUBLE_RESOLUTION = 1000 * 2.220446049250313e-16
MIN_MODEL_SIZE = 1e-9
JOIN_FACTOR = 10.0
MIN_JOIN = 1e-12
CRITICAL_RELATIVE = 1e-8
CONFUSION = 1e-7
ROOT_IMAGINARY = 1e-7
ROOT_SLACK = 1e-7


def model_tolerance(size):
    """The default tolerance of a model whose bounding-box diagonal is ``size``."""
    return MODEL_RELATIVE * max(size, MIN_MODEL_SIZE)


def join_tolerance(tol):
    """The distance under which curve ends are one node, for the tolerance ``tol``."""
    return max(JOIN_FACTOR * tol, MIN_JOIN)
