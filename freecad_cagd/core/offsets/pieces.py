"""Raw d-offsets of planar curves: the points ``P(t) + s d N(t)/|N(t)|`` (notes, section 4).

A source curve is handled as a list of *smooth pieces*. A piece is a regular
parametrisation ``t -> P(t)`` on ``[a, b]`` that can give ``P, P', P''`` at any
parameter; from them

* the unit left normal  ``N = (-y', x') / |P'|``,
* the signed curvature   ``k = (x' y'' - y' x'') / |P'|^3`` (> 0 when the curve turns left),
* the offset point       ``O(t) = P(t) + s d N(t)`` with ``s = +1`` (left) or ``-1`` (right),
* and its velocity       ``O'(t) = P'(t) (1 - s d k(t))`` (Frenet: ``N' = -k |P'| T``),

so the offset has a cusp exactly where ``s d k = 1`` (``d`` = radius of curvature on that side).

Pieces come from B-splines (rational ones through their homogeneous derivatives:
whatever object has ``.domain`` and ``derivatives(u, 2)``), from circular arcs (exactly,
by cosines), from explicit
parametrisations (sympy expressions in ``t``), or from implicit curves ``f = 0``
(points Newton-projected onto ``f = 0`` from a traced polyline; there ``P' = (f_y, -f_x)``
and ``P'' = DP' . P'`` are the derivatives of the Hamiltonian flow through the point,
so the normal ``grad f / |grad f|`` and the curvature are exact).

``sample_frames`` samples adaptively: an interval is halved until the midpoints of
the source and of its offsets up to distance ``d`` lie within ``tol / 4`` of their
chords, so linear interpolation of the samples is within ``tol`` of the true
offset (and of the source); one sampling serves the source and both sides.
"""
import math

import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.poly.exact import rational_to_sympy, read_polynomial, read_rational, to_dict

MAX_LEVELS = 40
MAX_CIRCLE_STEPS = 1_000_000  # equal steps of one arc (refused above, as the work budget refuses)
KINK_TURN = 1e-3  # radians: a normal turn this small within one sample interval may be a kink
MAX_SPLIT = 64  # a run of bad sample intervals is sampled anew with at most this many times as many


class Piece:
    """A smooth regular planar curve piece: ``derivs(t) -> array (3, 2)`` of ``P, P', P''``.

    ``breaks`` are interior parameters where the piece is less smooth (knots): the
    sampler always puts a sample there. ``joints`` are those of them where its third
    derivative may jump (all of them unless told: a cubic B-spline's simple knots), where a
    fitted quintic may need a knot of lower continuity. ``reversed()`` runs it the other way.
    """

    def __init__(self, derivs, domain, breaks=(), label=None, batch=None):
        a, b = float(domain[0]), float(domain[1])
        if not (math.isfinite(a) and math.isfinite(b) and a < b):
            raise InputError("a curve piece needs a parameter interval a < b, got %r" % (domain,))
        self._derivs = derivs
        self.domain = (a, b)
        self.breaks = tuple(sorted(float(t) for t in breaks if a < t < b))
        self.joints = self.breaks
        self.label = label
        self.batch = batch
        self.cache = {}
        self._ends = {}
        self.min_samples = 16  # equal steps between breaks the sampler starts from
        self.straight = False  # a straight segment: its two end samples are exact
        self.circle = None  # an arc of a circle: (centre, radius, +1 counter-clockwise / -1 clockwise)
        self.exact = None  # where ``batch`` interpolates: the exact evaluation (same protocol)
        self.exact_many = None  # (evaluate, token): ``evaluate(tokens, ts_list)`` gives the exact
        # frames of several pieces sharing ``evaluate`` in one call (``exact_arrays``); not reversed
        self.interpolant = None  # what ``batch`` reads, where it is built on first use (``exact_pieces``)
        self.note = None  # a sentence on how the piece was read, reported with the offset's messages

    def derivs(self, t):
        return np.asarray(self._derivs(float(t)), dtype=float)[:3, :2]

    def frames(self, ts, exact=False):
        """Arrays ``P, D1, D2`` (each (k, 2)) at the parameters ``ts`` (``exact``: from
        ``self.exact`` where the batch interpolates, e.g. ``exact_pieces``)."""
        data = self.frame_array(ts, exact)
        return data[:, 0], data[:, 1], data[:, 2]

    def frame_array(self, ts, exact=False):
        """``frames`` as one (k, 3, 2) array."""
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        batch = self.exact if exact and self.exact is not None else self.batch
        if batch is not None:
            return np.asarray(batch(ts), dtype=float).reshape(-1, 3, 2)
        return np.array([self.derivs(t) for t in ts]).reshape(-1, 3, 2)

    def point(self, t):
        return self.derivs(t)[0]

    def curvature(self, t):
        """Signed curvature ``(x'y'' - y'x'') / |P'|^3`` at ``t``."""
        _, (x1, y1), (x2, y2) = self.derivs(t)
        return (x1 * y2 - y1 * x2) / math.hypot(x1, y1) ** 3

    def reversed(self):
        a, b = self.domain
        sign = np.array([[1.0], [-1.0], [1.0]])
        def backwards(fn):
            return None if fn is None else (
                lambda ts: sign * np.asarray(fn(a + b - np.asarray(ts)), dtype=float).reshape(-1, 3, 2))
        rev = Piece(lambda t: sign * self.derivs(a + b - t), (a, b),
                    [a + b - t for t in self.breaks], self.label, backwards(self.batch))
        rev.min_samples, rev.straight, rev.exact = self.min_samples, self.straight, backwards(self.exact)
        rev.interpolant = self.interpolant
        rev.joints = tuple(sorted(a + b - t for t in self.joints))
        rev.note = self.note
        if self.circle is not None:
            rev.circle = (self.circle[0], self.circle[1], -self.circle[2])
        if len(self._ends) == 2:
            rev.know_ends(self._ends[1], self._ends[0])
        return rev

    def start(self):
        return self._end_point(0)

    def end(self):
        return self._end_point(1)

    def know_ends(self, start, end):
        """Record the piece's end points, known already (a chain's end nodes are true points)."""
        self._ends = {0: np.array(start, dtype=float), 1: np.array(end, dtype=float)}

    def _end_point(self, which):
        """The point at ``domain[which]``, evaluated once (chaining and trimming ask often)."""
        if which not in self._ends:
            self._ends[which] = self.point(self.domain[which])
        return self._ends[which].copy()


def piece_from_bspline(curve, label=None):
    """The piece of a B-spline/NURBS curve object (``.domain``, ``.knots``, ``.degree``,
    ``derivatives(u, 2)`` vectorised over ``u``). Its knots are sampling breaks."""
    knots = getattr(curve, "knots", ())
    degree = int(getattr(curve, "degree", 3))
    poles = np.asarray(getattr(curve, "poles", ()))
    if degree == 1 and len(poles) == 2 and not getattr(curve, "is_rational", False):
        return piece_from_segment(poles[0][:2], poles[1][:2], curve.domain, label)

    def batch(ts):  # derivatives(u_array, 2) has shape (3, k, dim)
        return np.moveaxis(np.asarray(curve.derivatives(np.asarray(ts, dtype=float), 2)), 0, 1)[..., :2]
    piece = Piece(lambda t: np.asarray(curve.derivatives(t, 2))[:, :2], curve.domain, knots, label, batch)
    piece.min_samples = 1 if degree == 1 else 4 * degree  # per knot span; a line needs one step
    return piece


def piece_from_segment(a, b, domain=(0.0, 1.0), label=None):
    """The straight segment from ``a`` to ``b`` on ``domain`` (no spline evaluation needed)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    t0, t1 = float(domain[0]), float(domain[1])
    velocity = (b - a) / (t1 - t0)

    def batch(ts):
        ts = np.asarray(ts, dtype=float).reshape(-1)
        out = np.zeros((len(ts), 3, 2))
        out[:, 0] = a + (ts - t0)[:, None] * velocity
        out[:, 1] = velocity
        return out
    piece = Piece(lambda t: batch([t])[0], (t0, t1), (), label, batch)
    piece.min_samples, piece.straight = 1, True
    return piece


def piece_from_arc(centre, x_axis, y_axis, radius, domain, label=None):
    """The circular arc ``P(u) = c + r (cos u X + sin u Y)`` on ``domain`` (``X``, ``Y``
    orthonormal plane vectors; ``X x Y = -1`` runs clockwise), as OpenCASCADE parametrises a
    circle's edge: exact points, ``P' = r (-sin u X + cos u Y)`` and ``P'' = c - P``, with no
    spline evaluation."""
    c, X, Y = (np.asarray(v, dtype=float)[:2] for v in (centre, x_axis, y_axis))
    r = float(radius)

    def batch(ts):
        ts = np.asarray(ts, dtype=float).reshape(-1)
        cos, sin = np.cos(ts)[:, None], np.sin(ts)[:, None]
        out = np.empty((len(ts), 3, 2))
        out[:, 0] = c + r * (cos * X + sin * Y)
        out[:, 1] = r * (cos * Y - sin * X)
        out[:, 2] = c - out[:, 0]
        return out
    piece = Piece(lambda t: batch([t])[0], domain, (), label, batch)
    piece.circle = (c, r, 1.0 if X[0] * Y[1] - X[1] * Y[0] > 0 else -1.0)
    return piece


def split_at_corners(curve):
    """The B-spline cut at its interior knots of multiplicity >= degree (only C0 there).

    For such a knot ``u`` with last index ``j`` in the flat knot vector the pole
    ``j - p`` lies on the curve at ``u``, so each part is the clamped curve over the
    poles between two such knots (its knot vector: ``u_a`` and ``u_b`` repeated ``p + 1``
    times around the knots strictly between them)."""
    from freecad_cagd.core.splines.curve import BSplineCurve
    U, p, Pw = np.asarray(curve.knots, dtype=float), int(curve.degree), np.asarray(curve.Pw)
    values, counts = np.unique(U[p:len(U) - p], return_counts=True)
    lo, hi = U[p], U[len(U) - p - 1]
    breaks = [u for u, m in zip(values, counts) if lo < u < hi and m >= p]
    if not breaks:
        return [curve]
    ends = [lo] + breaks + [hi]
    parts = []
    for ua, ub in zip(ends[:-1], ends[1:]):
        ia = int(np.nonzero(U == ua)[0][-1]) - p if ua != lo else 0
        ib = int(np.nonzero(U == ub)[0][-1]) - p if ub != hi else len(Pw) - 1
        inner = U[(U > ua) & (U < ub)]
        knots = np.concatenate([[ua] * (p + 1), inner, [ub] * (p + 1)])
        parts.append(BSplineCurve.from_homogeneous(p, knots, Pw[ia:ib + 1]))
    return parts


def piece_from_expressions(x_expr, y_expr, domain, var="t", label=None):
    """The piece of an explicit parametrisation ``(x(t), y(t))``: typed text is a rational
    function read by the expression grammar; a sympy expression (built in the caller's own
    code) may use any function sympy differentiates, e.g. ``5*cos(t)``."""
    import sympy
    t = sympy.Symbol(var)
    xs, ys = (_sympy_coordinate(e, t) for e in (x_expr, y_expr))
    exprs = [xs, ys, sympy.diff(xs, t), sympy.diff(ys, t), sympy.diff(xs, t, 2), sympy.diff(ys, t, 2)]
    fn = sympy.lambdify(t, exprs, "numpy")

    def batch(ts):
        ts = np.asarray(ts, dtype=float)
        v = [np.broadcast_to(np.asarray(c, dtype=float), ts.shape) for c in fn(ts)]
        return np.stack([np.stack([v[0], v[1]], -1), np.stack([v[2], v[3]], -1),
                         np.stack([v[4], v[5]], -1)], axis=1)
    return Piece(lambda u: batch(np.array([u]))[0], domain, (), label, batch)


def exact_arrays(pieces, ts_list):
    """``piece.frame_array(ts, exact=True)`` of each piece: those that share an evaluator
    (``Piece.exact_many``) in one call of it, the others one by one."""
    out = [None] * len(pieces)
    groups = {}
    for k, piece in enumerate(pieces):
        if piece.exact_many is None:
            out[k] = piece.frame_array(ts_list[k], True)
        else:
            groups.setdefault(id(piece.exact_many[0]), []).append(k)
    for ks in groups.values():
        evaluate = pieces[ks[0]].exact_many[0]
        arrays = evaluate([pieces[k].exact_many[1] for k in ks],
                          [np.atleast_1d(np.asarray(ts_list[k], dtype=float)) for k in ks])
        for k, arr in zip(ks, arrays):
            out[k] = arr
    return out


def frame_quantities(D1, D2):
    """Unit left normals ``N`` (k, 2), speeds ``|P'|`` and signed curvatures ``k``."""
    speed = np.hypot(D1[:, 0], D1[:, 1])
    if not speed.all():
        raise InputError("the curve has a singular point (zero derivative): its normal is undefined")
    normal = np.empty((len(speed), 2))
    np.divide(-D1[:, 1], speed, out=normal[:, 0])
    np.divide(D1[:, 0], speed, out=normal[:, 1])
    kappa = (D1[:, 0] * D2[:, 1] - D1[:, 1] * D2[:, 0]) / (speed * speed * speed)
    return normal, speed, kappa


class Samples:
    """Samples of a piece and its offset: ``t, P, N, speed, kappa, O`` (arrays, ordered by ``t``)
    and ``cusps``, the parameters of the offset's cusps among them."""

    def __init__(self, piece, t, P, N, speed, kappa, side, distance, cusps=()):
        self.piece, self.t, self.P, self.N, self.speed, self.kappa = piece, t, P, N, speed, kappa
        self.side, self.distance, self.cusps = side, distance, list(cusps)
        self.O = P + (side * distance) * N

    def turning(self):
        """The total absolute turning of the sampled normals, ``sum |d theta|`` between samples."""
        return float(np.abs(np.diff(np.unwrap(np.arctan2(self.N[:, 1], self.N[:, 0])))).sum())


def offset_point(piece, t, side, distance):
    """``O(t)`` and ``O'(t) = P'(1 - s d k)`` of one piece at one parameter."""
    P, D1, D2 = piece.frames([t])
    N, speed, kappa = frame_quantities(D1, D2)
    return P[0] + side * distance * N[0], D1[0] * (1.0 - side * distance * kappa[0])


def _chord_error(a, m, b):
    """Distance of the points ``m`` to the chords ``[a, b]`` (all (k, 2))."""
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    u = np.where(L2 > 0, np.einsum("ij,ij->i", m - a, ab) / np.where(L2 > 0, L2, 1), 0.0)
    u = np.minimum(np.maximum(u, 0.0), 1.0)
    return np.hypot(*(m - a - u[:, None] * ab).T)


def _frames(piece, ts):
    P, D1, D2 = piece.frames(ts)
    N, speed, kappa = frame_quantities(D1, D2)
    return P, N, speed, kappa


def _kink_within(P, N, kappa, i, Pm, Nm, kappa_m, distance, tol):
    """Which intervals ``[t_i, t_i+1]`` (midpoint frames ``Pm, Nm, kappa_m``) pass the direct
    chord test although they fail the bound: the normal turns there by less than
    ``KINK_TURN`` and neither offset has a cusp (``1 -+ d k`` keeps its sign at the three
    samples), and the midpoints of the source and of both offsets at ``+-d`` lie within
    ``tol / 4`` of their chords. That is a kink of the curve below the corner angle (two
    patches meeting G1 only to some 1e-6 rad): the normal jumps there by a fixed ``delta``, so
    the bound ``e_P + d e_N`` stays at ``d delta / 2`` however short the interval, while the
    offsets only gain an arc of radius ``d`` and angle ``delta``, of sagitta ``d delta^2 / 8``,
    along their chords. For ``|c| < d`` the midpoint's deviation ``(Pm - mean P) + c (Nm - mean
    N)`` is affine in ``c``, and with so small a turn all the chords are within ``KINK_TURN`` of
    parallel, so its components across them at ``c = 0, +-d`` bound the others to that order."""
    turn = np.hypot(*(Nm - N[i]).T) + np.hypot(*(N[i + 1] - Nm).T)
    ok = turn <= KINK_TURN
    if not ok.any():  # (a smooth curve's intervals turn by more: the chord tests are not needed)
        return ok
    j = i[ok]
    Pm, Nm, kappa_m = Pm[ok], Nm[ok], kappa_m[ok]
    passed = _chord_error(P[j], Pm, P[j + 1]) <= 0.25 * tol
    for s in (1.0, -1.0):
        cusp = 1.0 - s * distance * np.column_stack([kappa[j], kappa_m, kappa[j + 1]])
        passed &= (cusp > 0).all(axis=1) | (cusp < 0).all(axis=1)
        passed &= _chord_error(P[j] + s * distance * N[j], Pm + s * distance * Nm,
                               P[j + 1] + s * distance * N[j + 1]) <= 0.25 * tol
    ok[ok] = passed
    return ok


def sample_frames(piece, tol, distance, limit=None):
    """``(t, P, N, speed, kappa)`` sampled so that the chords of ``P + c N`` are within
    ``tol / 4`` of the curve for every ``|c| <= distance`` (the source and both offsets);
    with ``limit``, None (and nothing cached) as soon as more than that many samples are due.

    The deviation of ``P + cN`` from its chord at an interval's midpoint is at most
    ``e_P + |c| e_N`` with ``e_P`` the distance of ``P_m`` to the chord of ``P`` and
    ``e_N = |N_m - (N_0 + N_1)/2|``; each run of intervals where ``e_P + d e_N > tol/4`` is
    sampled anew by that bound (``_resampled``; the first pass also probes the quarter points,
    which catch symmetric S-shapes), except where the chords themselves pass at a kink of the
    normal (``_kink_within``).
    Starts from ``piece.min_samples`` equal steps between breaks; cached on the piece
    per tolerance with each interval's midpoint ``e_P, e_N``, so that a larger distance
    probes again only the intervals whose bound it exceeds (and those accepted as kinks).
    A straight piece needs only its two ends (``e_P = e_N = 0`` on every interval)."""
    if not tol > 0:
        raise InputError("tolerance must be > 0")
    cached = piece.cache.get(tol)
    if cached is not None and cached[0] >= distance:
        return cached[1]
    a, b = piece.domain
    if piece.straight:
        t = np.array([a, b])
        data = (t,) + _frames(piece, t)
        piece.cache[tol] = (math.inf, data, None)
        return data
    if piece.circle is not None:
        data = _circle_samples(piece, tol, distance, limit)
        if data is not None:
            piece.cache[tol] = (distance, data, None)
        return data
    if cached is None:
        nodes = np.array([a] + list(piece.breaks) + [b])
        n = piece.min_samples
        t = np.unique(nodes[:-1, None] + np.diff(nodes)[:, None] * (np.arange(n + 1) / n)[None, :])
        data = (t,) + _frames(piece, t)
        e_mid = np.full((2, len(t) - 1), np.inf)
        first = True
    else:
        data, e_mid, first = cached[1], cached[2], False
    with np.errstate(invalid="ignore"):  # inf * 0 at d = 0: not yet probed
        fresh = ~(e_mid[0] + distance * e_mid[1] <= 0.25 * tol)
    min_step = 1e-13 * (b - a + abs(a) + abs(b))
    known = None  # the fresh intervals' midpoints and their frames, evaluated with them
    for level in range(MAX_LEVELS):
        budget.check("sampling an offset")
        t, P, N, speed, kappa = data
        idx = np.nonzero(fresh)[0]
        if len(idx) == 0:
            break
        t0, t1 = t[idx], t[idx + 1]
        fractions = (0.5, 0.25, 0.75) if (first and level == 0) else (0.5,)
        if known is not None and len(fractions) == 1:
            probes, (Pm, Nm, speed_m, kappa_m) = known
        else:
            probes = np.concatenate([(1 - f) * t0 + f * t1 for f in fractions])
            Pm, Nm, speed_m, kappa_m = _frames(piece, probes)
        n = len(idx)
        err = np.zeros(n)
        for k, f in enumerate(fractions):
            sl = slice(k * n, (k + 1) * n)
            e_p = _chord_error(P[idx], Pm[sl], P[idx + 1])
            e_n = np.hypot(*(Nm[sl] - ((1 - f) * N[idx] + f * N[idx + 1])).T)
            if k == 0:
                e_mid[:, idx] = e_p, e_n
            err = np.maximum(err, e_p + distance * e_n)
        bad = (err > 0.25 * tol) & (t1 - t0 > min_step)
        if distance > 0 and bad.any() and len(fractions) == 1:
            kink = _kink_within(P, N, kappa, idx[bad], Pm[:n][bad], Nm[:n][bad], kappa_m[:n][bad],
                                distance, tol)
            e_mid[1, idx[bad][kink]] = np.inf  # accepted at this distance only
            bad[bad] = ~kink
        if not bad.any():
            break
        resampled = _resampled(piece, data, e_mid, idx[bad], np.sqrt(err[bad] / (0.25 * tol)), limit)
        if resampled is None:
            return None
        data, fresh, e_mid, known = resampled
    piece.cache[tol] = (distance, data, e_mid)
    return data


def _resampled(piece, data, e_mid, bad, ratio, limit=None):
    """The samples ``data`` with each run of consecutive bad intervals ``bad`` (sorted) sampled
    anew: a bound that falls as ``h^2`` is within ``tol / 4`` on ``1 / ratio`` of the interval
    (``ratio = sqrt(bound / (tol / 4))``), so a run needs ``W = sum ratio`` intervals; its inner
    samples are replaced by ``max(ceil(W), L + 1)`` intervals (``L`` bad ones in the run) placed
    by equal shares of the ratio, spread linearly across each old interval (halving would give
    ``2 L``: twice too many where the ratios are just above 1, as at a distance a little above the
    one sampled before). Returns ``(data, fresh, e_mid, known)``: the new intervals are fresh
    (``e_mid`` infinite), and ``known`` holds their midpoints' frames, evaluated with the new
    samples in one call; None, before any evaluation, where that is more than ``limit`` samples."""
    t = data[0]
    gap = np.concatenate([[True], np.diff(bad) != 1])
    run = np.cumsum(gap) - 1  # the run of each bad interval
    runs = run[-1] + 1
    W = np.bincount(run, weights=ratio, minlength=runs)
    L = np.bincount(run, minlength=runs)
    n = np.minimum(np.maximum(np.ceil(W), L + 1).astype(int), MAX_SPLIT * L)
    # cumulative ratio along the runs, each run shifted by its index (no target falls in the gaps)
    after = np.cumsum(ratio) + run
    before = after - ratio
    first = np.nonzero(gap)[0]
    last = np.append(first[1:] - 1, len(bad) - 1)  # each run's last bad interval
    xp = np.concatenate([before, after[last]])
    fp = np.concatenate([t[bad], t[bad[last] + 1]])
    order = np.argsort(xp, kind="stable")
    xp, fp = xp[order], fp[order]
    which = np.repeat(np.arange(runs), n - 1)
    k = np.arange(len(which)) - np.repeat(np.cumsum(n - 1) - (n - 1), n - 1) + 1  # 1 .. n - 1
    drop = np.zeros(len(t), bool)
    drop[bad[~gap]] = True  # the inner samples of each run
    if limit is not None and len(t) - int(drop.sum()) + len(which) > limit:
        return None
    t_new = np.interp(before[first][which] + W[which] * k / n[which], xp, fp)
    starts = np.zeros(len(t), bool)
    starts[bad[gap]] = True  # each run's first sample starts a fresh interval
    old = np.nonzero(~drop)[0]
    t_all = np.concatenate([t[old], t_new])
    at = np.argsort(t_all, kind="stable")
    is_new = at >= len(old)
    fresh_start = np.where(is_new, True, starts[old[np.minimum(at, len(old) - 1)]])[:-1]
    t_sorted = t_all[at]
    t_mid = 0.5 * (t_sorted[:-1] + t_sorted[1:])[fresh_start]
    frames = _frames(piece, np.concatenate([t_new, t_mid]))
    m = len(t_new)
    data = tuple(np.concatenate([arr[old], new[:m]])[at] for arr, new in zip(data, (t_new,) + frames))
    keep = np.nonzero(~fresh_start)[0]  # an interval not fresh starts on an old sample, not a run's
    e_new = np.full((2, len(t_sorted) - 1), np.inf)
    e_new[:, keep] = e_mid[:, old[at[keep]]]
    return data, fresh_start, e_new, (t_mid, tuple(f[m:] for f in frames))


def _circle_samples(piece, tol, distance, limit=None):
    """The samples of an arc of radius ``r`` (``Piece.circle``, angle parameter) in closed form:
    ``P + c N`` is an arc of radius ``|r -+ c| <= r + distance``, whose chord over an angle
    ``h`` sags by ``rho (1 - cos(h / 2))``, so equal steps of at most ``2 acos(1 - tol / (4
    (r + distance)))`` keep every chord within ``tol / 4``: one evaluation, no probing."""
    a, b = piece.domain
    rho = piece.circle[1] + distance
    step = 2.0 * math.acos(max(1.0 - 0.25 * tol / rho, -1.0))
    steps = max(int(math.ceil((b - a) / step)), 2)
    if limit is not None and steps + 1 > limit:
        return None
    budget.require_at_most(steps, MAX_CIRCLE_STEPS, "samples of an arc of radius %g at tolerance %g"
                           % (piece.circle[1], tol))
    t = np.linspace(a, b, steps + 1)
    return (t,) + _frames(piece, t)


def maximise(f, lo, hi, points=17, rounds=5):
    """The maximum of ``f`` (vectorised: an array of parameters to an array of values) on
    ``[lo, hi]``, unimodal there: ``f`` at ``points`` equal steps brackets the best to two steps;
    then each round evaluates ``f`` at ``x - h, x, x + h`` (clipped to the bracket) and, where
    the three are concave, takes Newton's step on ``f' = 0`` by divided differences (the vertex
    of their parabola: with ``s_-, s_+`` the slopes from ``x`` to the outer points at offsets
    ``e_-, e_+``, at ``x + (s_- e_+ - s_+ e_-) / (2 (s_- - s_+))``), the next ``h`` twice that step
    (at least ``1e-6`` of the bracket, below which rounding enters the differences); an outer
    point that is better is taken instead, and a best point on an end of the bracket is the
    maximum there. It stops once the step is below half that least spread (``f`` is then within
    ``f'' (1e-6 bracket)^2`` of its maximum), after at most ``rounds`` rounds (a smooth maximum
    takes three or four; a kink, where the parabolas converge only linearly, is then placed to
    about 1e-4 of the bracket): six calls or so, where a shrinking grid takes a dozen. The last
    point is evaluated once more only if the last round stepped away from its points.
    Returns ``(x, f(x))``, the best value seen."""
    a, b = float(lo), float(hi)
    t = np.linspace(a, b, points)
    v = np.asarray(f(t), dtype=float)
    i = int(np.argmax(v))
    best = (float(t[i]), float(v[i]))
    a, b = float(t[max(i - 1, 0)]), float(t[min(i + 1, points - 1)])
    x, h = best[0], 0.25 * (b - a)
    h_min = 1e-6 * (b - a)  # a narrower spread would let rounding into the divided differences
    moved = False  # whether x moved since it was last evaluated
    for _ in range(rounds):
        u = np.array([max(x - h, a), x, min(x + h, b)])
        y = np.asarray(f(u), dtype=float)
        moved = False
        j = int(np.argmax(y))
        if y[j] > best[1]:
            best = (float(u[j]), float(y[j]))
        if best[0] in (a, b):  # unimodal and largest on the bracket's end: the maximum is there
            break
        if j != 1:  # an outer point is better: go there
            x = float(u[j])
            continue
        e0, e2 = u[0] - x, u[2] - x
        s0, s2 = (y[0] - y[1]) / e0, (y[2] - y[1]) / e2
        if not s0 > s2:  # flat to rounding
            break
        step = min(max(0.5 * (s0 * e2 - s2 * e0) / (s0 - s2), e0), e2)
        x, h, moved = x + step, max(2.0 * abs(step), h_min), True
        if abs(step) <= 0.5 * h_min:  # at the differences' resolution
            break
    if not moved:  # the best value seen is the answer: no further call
        return best
    y = float(np.asarray(f(np.array([x])), dtype=float)[0])
    return (x, y) if y >= best[1] else best


def curvatures(piece, ts):
    """Signed curvatures of ``piece`` at the parameters ``ts`` (one batched evaluation)."""
    _, D1, D2 = piece.frames(ts)
    return frame_quantities(D1, D2)[2]


def _bisect(f, lo, hi, iterations=60):
    """A root of ``f`` in ``[lo, hi]`` where ``f(lo)``, ``f(hi)`` differ in sign: regula falsi
    with the Illinois rule (the value kept at an end that stays twice in a row is halved, so
    that end moves too), which keeps the bracket and converges superlinearly, and a bisection
    every second step unless the bracket has halved meanwhile (multiple roots); stops when the
    bracket is below ``1e-15`` of its scale or ``f`` is zero (about ten calls for a simple root,
    where bisection takes sixty)."""
    a, b = float(lo), float(hi)
    fa, fb = f(a), f(b)
    if fa == 0 or fb == 0:
        return a if fa == 0 else b
    side, width = 0, b - a
    scale = 1e-15 * (abs(a) + abs(b) + (b - a))
    for n in range(iterations):
        if b - a <= scale:
            break
        c = (a * fb - b * fa) / (fb - fa)
        if n % 2 == 1:  # every second step: a bisection unless the bracket has halved since
            if b - a > 0.5 * width:
                c = 0.5 * (a + b)
            width = b - a
        if not a < c < b:
            c = 0.5 * (a + b)
        fc = f(c)
        if fc == 0:
            return c
        if (fc > 0) == (fa > 0):
            a, fa = c, fc
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b, fb = c, fc
            if side == 1:
                fa *= 0.5
            side = 1
    return 0.5 * (a + b)


def stationary_band(t, speed, distance, tol):
    """How close to zero ``s k - 1/d`` may be and still be ignored: where ``|s d k - 1| <= delta``
    along the whole piece the offset moves by at most ``delta`` times the piece's length,
    so with ``delta = tol / (4 length)`` (at least a few rounding units) such a
    stretch stays within ``tol / 4`` of one point and its sign changes are rounding noise,
    not cusps (a circle offset by its radius, or by the radius times ``1 - 1e-15``)."""
    length = float(np.sum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t))) if len(t) > 1 else 0.0
    return max(tol / (4.0 * max(length, 1e-300)), 64 * np.finfo(float).eps) / distance


def cusp_parameters(piece, t, kappa, side, distance, band=0.0):
    """Parameters where the offset has a cusp: ``s k(t) = 1/d`` (``O' = P'(1 - s d k)`` vanishes).

    Sign changes of ``s k - 1/d`` between samples are bracketed roots (``_bisect``); a local maximum of
    ``s k`` between samples that still stays below ``1/d`` there is maximised (``maximise``)
    and, if it exceeds ``1/d``, gives a cusp on each side of it (a swallowtail
    narrower than the sampling). Where ``|s k - 1/d| <= band`` at both ends of an interval
    (``stationary_band``) the offset is stationary there and no cusp is sought."""
    def h(u):
        return side * piece.curvature(u) - 1.0 / distance
    hs = side * kappa - 1.0 / distance
    out = []
    flat = np.abs(hs) <= band
    for i in np.nonzero((np.sign(hs[:-1]) * np.sign(hs[1:]) < 0) & ~(flat[:-1] & flat[1:]))[0]:
        budget.check("locating the offset's cusps")
        out.append(_bisect(h, t[i], t[i + 1]))
    mid, left, right = hs[1:-1], hs[:-2], hs[2:]
    reach = 2.0 * (np.abs(mid - left) + np.abs(right - mid))  # how far s k may rise in between
    near = np.nonzero((mid < 0) & (mid + reach > band) & (mid > left) & (mid >= right))[0] + 1
    for i in near:  # local maxima of s k below 1 / d at the samples that might exceed it between
        budget.check("locating the offset's cusps")
        tm, km = maximise(lambda u: side * curvatures(piece, u), t[i - 1], t[i + 1])
        if km > 1.0 / distance + band:
            out.extend([_bisect(h, t[i - 1], tm), _bisect(h, tm, t[i + 1])])
    return sorted(out)


def sample_offset(piece, side, distance, tol):
    """``Samples`` of the offset of ``piece`` on ``side`` at ``distance`` (``0``: the piece itself),
    linear interpolation within ``tol / 4`` of the true curve (``sample_frames``), with the
    cusps of the offset (``cusp_parameters``) and, between two cusps, four more samples
    inserted, so that even a swallowtail narrower than the sampling has crossing segments."""
    t, P, N, speed, kappa = sample_frames(piece, tol, distance)
    cusps = []
    if distance > 0 and not piece.straight:  # a segment has k = 0: no cusps
        cusps = cusp_parameters(piece, t, kappa, side, distance,
                                stationary_band(t, speed, distance, tol))
        if cusps:
            extra = list(cusps)
            for a, b in zip(cusps[:-1], cusps[1:]):
                extra.extend(np.linspace(a, b, 6)[1:-1])
            extra = np.array(sorted(set(extra) - set(t.tolist())))
            if len(extra):
                Pe, Ne, se, ke = _frames(piece, extra)
                order = np.argsort(np.concatenate([t, extra]), kind="stable")
                t, P, N, speed, kappa = (np.concatenate([a, b])[order] for a, b in
                                         ((t, extra), (P, Pe), (N, Ne), (speed, se), (kappa, ke)))
    return Samples(piece, t, P, N, speed, kappa, side, distance, cusps)


def _sympy_coordinate(value, t):
    """One coordinate of a parametrisation as a sympy expression in ``t`` (see above)."""
    import sympy
    if isinstance(value, (str, int)):
        return rational_to_sympy(read_rational(str(value), (t.name,)), (t,))
    if not isinstance(value, sympy.Expr) or value.free_symbols - {t}:
        raise InputError("the parametrisation must be an expression in %s only, got %r" % (t, value))
    return value


def _poly_terms(poly):
    """``{(i, j): float}`` of a polynomial in x, y given as text, sympy expression or dict."""
    if isinstance(poly, dict):
        return {(int(i), int(j)): float(c) for (i, j), c in poly.items() if c != 0}
    return {m: float(c) for m, c in to_dict(read_polynomial(poly, ("x", "y"))).items() if c != 0}


class ImplicitCurve:
    """``f(x, y) = sum c_ij x^i y^j`` with its first and second partial derivatives (vectorised)."""

    def __init__(self, poly):
        self.terms = _poly_terms(poly)
        if not self.terms or all(i == 0 and j == 0 for i, j in self.terms):
            raise InputError("the implicit curve needs a non-constant polynomial")

    def partials(self, x, y):
        """``f, f_x, f_y, f_xx, f_xy, f_yy`` at arrays ``x, y``."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        out = [np.zeros_like(x) for _ in range(6)]
        for (i, j), c in self.terms.items():
            def mono(a, b):
                return x ** a * y ** b if a >= 0 and b >= 0 else 0.0
            out[0] += c * mono(i, j)
            out[1] += c * i * mono(i - 1, j)
            out[2] += c * j * mono(i, j - 1)
            out[3] += c * i * (i - 1) * mono(i - 2, j)
            out[4] += c * i * j * mono(i - 1, j - 1)
            out[5] += c * j * (j - 1) * mono(i, j - 2)
        return out

    def project(self, pts, iterations=8):
        """Newton steps ``p <- p - f grad f / |grad f|^2`` onto ``f = 0``."""
        p = np.array(pts, dtype=float).reshape(-1, 2)
        for _ in range(iterations):
            f, fx, fy = self.partials(p[:, 0], p[:, 1])[:3]
            g2 = fx * fx + fy * fy
            if np.any(g2 == 0):
                raise InputError("the implicit curve is singular near a traced point")
            p -= (f / g2)[:, None] * np.column_stack([fx, fy])
        return p


def piece_from_implicit(curve, polyline, label=None):
    """The piece of ``f = 0`` that a traced polyline follows (parameter: its chord length).

    ``P(s)`` is the projection onto ``f = 0`` of the polyline point at chord length
    ``s``; ``P' = +-(f_y, -f_x)`` (the sign that follows the polyline) and
    ``P'' = J V`` (``V = (f_y, -f_x)``, ``J = [[f_xy, f_yy], [-f_xx, -f_xy]]``) are the velocity and
    acceleration of the Hamiltonian flow of ``f`` through ``P``: exact normal and curvature."""
    pts = np.asarray(polyline, dtype=float).reshape(-1, 2)
    if len(pts) < 2:
        raise InputError("a traced branch needs two points")
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])

    def batch(ss):
        ss = np.atleast_1d(np.asarray(ss, dtype=float))
        q = np.column_stack([np.interp(ss, cum, pts[:, 0]), np.interp(ss, cum, pts[:, 1])])
        k = np.clip(np.searchsorted(cum, ss), 1, len(pts) - 1)
        direction = pts[k] - pts[k - 1]
        p = curve.project(q)
        _, fx, fy, fxx, fxy, fyy = curve.partials(p[:, 0], p[:, 1])
        v = np.column_stack([fy, -fx])
        acc = np.column_stack([fxy * fy - fyy * fx, -fxx * fy + fxy * fx])  # J V
        flip = np.einsum("ij,ij->i", v, direction) < 0
        v[flip] = -v[flip]  # the flow of -f: P' = -V and P'' = J(-f)(-V) = J V
        return np.stack([p, v, acc], axis=1)
    return Piece(lambda s_: batch([s_])[0], (0.0, cum[-1]), (), label, batch)


class Chain:
    """Pieces joined end to start (``closed``: the last one ends where the first starts)."""

    def __init__(self, pieces, closed):
        self.pieces, self.closed = list(pieces), bool(closed)

    def reversed(self):
        return Chain([p.reversed() for p in reversed(self.pieces)], self.closed)

    def samples(self, tol):
        """Adaptive samples of the source itself (``d = 0``), one ``Samples`` per piece."""
        return [sample_offset(p, +1, 0.0, tol) for p in self.pieces]

    def signed_area(self):
        """Shoelace area of 64 samples per piece (its sign gives the orientation)."""
        pts = np.vstack([p.frames(np.linspace(p.domain[0], p.domain[1], 65))[0][:-1]
                         for p in self.pieces])
        x, y = pts[:, 0], pts[:, 1]
        return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def chain_pieces(pieces, gap):
    """Group pieces into chains by matching end points within ``gap`` (reversing as needed).

    Closed chains are oriented counter-clockwise, so that for them *left* is the inside."""
    todo = list(pieces)
    chains = []
    while todo:
        run = [todo.pop(0)]
        for forward in (True, False):
            grown = True
            while grown:
                grown = False
                tip = run[-1].end() if forward else run[0].start()
                for k, p in enumerate(todo):
                    for cand in (p, p.reversed()):
                        ok = (np.linalg.norm(cand.start() - tip) <= gap if forward
                              else np.linalg.norm(cand.end() - tip) <= gap)
                        if ok:
                            todo.pop(k)
                            if forward:
                                run.append(cand)
                            else:
                                run.insert(0, cand)
                            grown = True
                            break
                    if grown:
                        break
        closed = np.linalg.norm(run[-1].end() - run[0].start()) <= gap
        if closed and len(run) == 1 and np.linalg.norm(run[0].point(
                0.5 * sum(run[0].domain)) - run[0].start()) <= gap:
            closed = False  # a degenerate piece
        chain = Chain(run, closed)
        if closed and chain.signed_area() < 0:
            chain = chain.reversed()
        chains.append(chain)
    return chains


def chains_from_implicit(poly, box, tol):
    """Chains of the real curve ``poly = 0`` inside ``box``: its topology graph's edges
    (``core.topology.analyze(...).trace``) as implicit pieces. Edges ending at singular
    points are refused there (the normal is undefined), isolated points are dropped."""
    from freecad_cagd.core.topology import analyze
    curve = ImplicitCurve(poly)
    topo = analyze(poly, box)
    singular = [v for v in topo.vertices if v.kind in ("singular", "isolated")]
    if any(v.kind == "singular" for v in singular):
        raise InputError("the curve has singular points: its offset normal is undefined there")
    pieces = [piece_from_implicit(curve, pts, label=edge_id)
              for edge_id, pts in topo.trace(0.25 * tol) if len(pts) >= 2]
    if not pieces:
        raise InputError("the curve has no real branch inside the box")
    return chain_pieces(pieces, 10.0 * tol)
