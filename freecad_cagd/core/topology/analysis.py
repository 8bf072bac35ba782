"""``analyze(poly, box)``: the exact topology of f(x, y) = 0 in a box.

1. f is made an integer polynomial and replaced by its square-free part (the
   product of its distinct irreducible factors): same real curve.
2. Infinite box sides are replaced by those of ``bounds.auto_box`` (the
   whole-plane topology; vertices there are flagged ``at_infinity``).
3. The decomposition is attempted for f, then for f with x and y exchanged
   (which keeps a bidegree-(3, 3) patch polynomial small), then for the shears
   F(X, Y) = f(X + aY, Y), a = 1, -1, 2, -2, ...; a candidate is rejected when lc_Y(F) vanishes in the box's X-range or
   a critical fibre holds more than one critical point (generic position,
   section 4 of the notes). Ball computations restart at twice the precision
   whenever they cannot decide (``NeedPrecision``).
4. A box side lying on the curve is moved outwards by 1/1024 of the box size
   (reported in ``messages``).

When no candidate can be certified (precision exhausted, no generic shear) the
result is refused with ``UncertifiedTopology`` (an ``InputError``: the command
line exits 2 with its one-line message, the GUI shows it), never guessed.
``progress(done, total)`` is called as fibres and cells are computed; it may
raise any exception to cancel, which propagates unchanged.
"""
import math
from fractions import Fraction

from freecad_cagd.core.errors import InputError

from .bounds import auto_box
from .decomposition import Decomposition, LeadingCoefficientVanishes, SideOnCurve
from .fibres import NotGeneric
from .graph import SWAPPED_SIDE, CurveTopology
from .polynomial import X_GEN, Y_GEN, as_coefficients, product, shear, squarefree_factors, to_mpoly
from .realroots import NeedPrecision, working_precision

SHEARS = (0, 1, -1, 2, -2, 3, -3, 5, -5, 7, -7, 11, -11)
PRECISIONS = (64, 128, 256, 512, 1024, 2048, 4096)


class UncertifiedTopology(InputError):
    """The topology of this curve could not be certified (the message says what failed)."""


def normalize_box(box):
    """``box`` as four numbers (Fractions/ints kept, others floats); InputError if malformed
    or empty."""
    if box is None:
        return (-math.inf, math.inf, -math.inf, math.inf)
    try:
        values = [float(v) if not isinstance(v, (int, Fraction)) else v for v in box]
    except (TypeError, ValueError):
        raise InputError("box must be four numbers xmin xmax ymin ymax, got %r" % (box,))
    if len(values) != 4 or any(isinstance(v, float) and math.isnan(v) for v in values):
        raise InputError("box must be four numbers xmin xmax ymin ymax, got %r" % (box,))
    x0, x1, y0, y1 = values
    if not (x0 < x1 and y0 < y1):
        raise InputError("empty box: need xmin < xmax and ymin < ymax, got %r" % (tuple(box),))
    if x0 == math.inf or x1 == -math.inf or y0 == math.inf or y1 == -math.inf:
        raise InputError("empty box %r" % (tuple(box),))
    return tuple(values)


def analyze(poly, box=None, progress=None):
    """``CurveTopology`` of the real curve poly = 0 inside ``box`` (xmin, xmax, ymin, ymax),
    +-inf allowed; ``poly`` a string, a sympy expression or {(i, j): coefficient}.
    ``progress(done, total)``: see the module docstring."""
    coeffs = as_coefficients(poly)
    box = normalize_box(box)
    f = to_mpoly(coeffs)
    factors = squarefree_factors(f)
    g = product(factors)
    infinite = [side for side, v in zip(("left", "right", "bottom", "top"), box)
                if isinstance(v, float) and math.isinf(v)]
    messages = []
    if infinite:
        auto = auto_box(factors)
        box = tuple(auto[i] if isinstance(v, float) and math.isinf(v) else v
                    for i, v in enumerate(box))
        if not (box[0] < box[1] and box[2] < box[3]):
            auto_lo_hi = auto
            box = (min(box[0], auto_lo_hi[0]), max(box[1], auto_lo_hi[1]),
                   min(box[2], auto_lo_hi[2]), max(box[3], auto_lo_hi[3]))
    box = tuple(Fraction(v) for v in box)
    for _ in range(8):
        try:
            dec, swapped = _decompose(g, box, progress)
        except SideOnCurve as exc:
            box = _move_side(box, exc.side)
            messages.append("box side %s lies on the curve: moved outwards to %s"
                            % (exc.side, float(box[("left", "right", "bottom", "top").index(exc.side)])))
            continue
        return CurveTopology(dec, box, infinite, swapped, messages)
    raise InputError("box sides keep lying on the curve")


def _move_side(box, side):
    x0, x1, y0, y1 = box
    step = max(x1 - x0, y1 - y0) / 1024
    return {"left": (x0 - step, x1, y0, y1), "right": (x0, x1 + step, y0, y1),
            "bottom": (x0, x1, y0 - step, y1), "top": (x0, x1, y0, y1 + step)}[side]


def _decompose(g, box, progress):
    """(Decomposition, swapped) for the first candidate in generic position; a candidate
    failing a consistency check (ArithmeticError) is abandoned like a non-generic one."""
    last = None
    transposed = g.compose(Y_GEN, X_GEN)
    tbox = (box[2], box[3], box[0], box[1])
    candidates = [(g, box, 0, False), (transposed, tbox, 0, True)]
    candidates += [(g, box, a, False) for a in SHEARS if a != 0]
    for F, fbox, a, swapped in candidates:
        F = shear(F, a)
        cache = {}
        for prec in PRECISIONS:
            try:
                with working_precision(prec):
                    return Decomposition(F, fbox, a, cache, progress), swapped
            except NeedPrecision as exc:
                last = exc
                continue
            except (NotGeneric, LeadingCoefficientVanishes, ArithmeticError) as exc:
                last = exc
                break
            except SideOnCurve as exc:
                if swapped:  # report the side in the caller's coordinates
                    raise SideOnCurve(SWAPPED_SIDE[exc.side])
                raise
    raise UncertifiedTopology(
        "could not certify the topology of the curve in the box [%.6g, %.6g] x [%.6g, %.6g]: no "
        "coordinate change (swap, shears x + a y, a in %s) was certified up to %d bits (last "
        "failure: %s); try another box or a simpler polynomial"
        % (tuple(float(v) for v in box) + (list(SHEARS[1:]), PRECISIONS[-1], last)))
