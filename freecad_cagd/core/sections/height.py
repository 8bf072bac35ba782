"""The height function of a rational Bezier patch in a direction, and its critical values.

For a patch with homogeneous Bernstein control points ``Pw_ij = (w x, w y, w z, w)_ij``
and a unit direction ``n`` the numerator ``N(s, t) = n . (X, Y, Z)(s, t)`` and the
weight ``W(s, t)`` are polynomials of bidegree ``(p, q)``; the height of the surface
point ``P(s, t)`` above the plane through the origin is

    h(s, t) = N(s, t) / W(s, t),         (W > 0 on the patch)

and the section by the plane ``n . x = d`` is ``F_d = N - d W = 0`` (notes, section 4).

Morse theory on the square ``[0, 1]^2``: as ``d`` moves, the set ``F_d = 0`` changes
its topology only at *critical values* of ``h``:

* interior critical points, ``h_s = h_t = 0``, i.e. the common zeros of
  ``G1 = N_s W - N W_s`` and ``G2 = N_t W - N W_t``: after removing their gcd
  (python-flint), by Bernstein subdivision of [0,1]^2 (a box is dropped when the
  Bernstein coefficients of G1 or of G2 there have one strict sign: convex hull)
  and Newton's method in the small boxes left. Only the critical *values* and an
  s-coordinate near each point are used, so approximate points suffice (an offset
  within ``eps`` of a critical value is treated by the exact engine anyway);
* critical points of ``h`` restricted to the edges and to the *split lines*;
* the values at the corners of the cells.

Between two consecutive critical values the section inside a cell with no interior
critical point is a disjoint union of smooth arcs, each joining two simple crossings
of the cell boundary: a closed loop would bound a disc carrying an interior
extremum of ``h``. So the patch is cut into cells by the vertical lines
``s = s_c`` through its interior critical points (those then lie on cell edges),
and for a regular offset the section is found from univariate crossings plus
tracing. A common factor ``g = gcd(G1, G2)`` that depends on one variable only
(a line of critical points, e.g. a circle of tangency on a surface of revolution)
gives further split lines; any other common factor marks the patch *degenerate*
(every offset in its height range then goes to the exact topology engine).
"""

import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.poly import exact
from freecad_cagd.core.poly.dense import (batch_real_roots, diff_s, diff_t, eval2, line_polynomials, multiply2,
                                           power_coefficients, subtract2)
from freecad_cagd.core.poly.subdivision import common_zeros_of, one_signed

class HeightFunction:
    """``h = N / W`` of one patch for a direction ``n``: power coefficients and critical data.

    ``Pw``: homogeneous Bernstein control points (p+1, q+1, 4); ``normal``: unit vector.
    Attributes ``N``, ``W`` (power coefficients, [i, j] of s^i t^j), ``Nb``, ``Wb``
    (Bernstein), ``hmin``, ``hmax`` (bounds of h from the control heights, convex hull).
    """

    def __init__(self, Pw, normal):
        Pw = np.asarray(Pw, dtype=float)
        n = np.asarray(normal, dtype=float)
        self.Pw, self.normal = Pw, n
        self.Nb = Pw[..., :3] @ n
        self.Wb = Pw[..., 3]
        self.N = power_coefficients(self.Nb)
        self.W = power_coefficients(self.Wb)
        ratios = self.Nb / self.Wb
        self.hmin, self.hmax = float(ratios.min()), float(ratios.max())
        self.scale = max(abs(self.hmin), abs(self.hmax), self.hmax - self.hmin, 1e-300)
        self._critical = None

    def value(self, s, t):
        return eval2(self.N, s, t) / eval2(self.W, s, t)

    @property
    def rational(self):
        return not np.allclose(self.W, self.W.flat[0] * (np.arange(self.W.size) == 0).reshape(self.W.shape),
                               rtol=0, atol=1e-14 * abs(self.W.flat[0]))

    def line_cache(self, xs, ys):
        """(N rows, W rows) of :func:`line_polynomials` for the grid ``xs, ys`` (cached)."""
        key = (tuple(xs), tuple(ys))
        if getattr(self, "_lines_key", None) != key:
            self._lines_key = key
            self._lines = (line_polynomials(self.N, xs, ys), line_polynomials(self.W, xs, ys))
        return self._lines

    # -- critical data -----------------------------------------------------------------
    def gradient_numerators(self):
        """``G1 = N_s W - N W_s`` and ``G2 = N_t W - N W_t`` (power coefficients)."""
        if not self.rational:
            w0 = self.W.flat[0]
            return diff_s(self.N) / w0, diff_t(self.N) / w0
        g1 = subtract2(multiply2(diff_s(self.N), self.W), multiply2(self.N, diff_s(self.W)))
        g2 = subtract2(multiply2(diff_t(self.N), self.W), multiply2(self.N, diff_t(self.W)))
        return g1, g2

    def critical(self):
        """The :class:`CriticalData` of this patch (computed once; :func:`critical_data_of`)."""
        if self._critical is None:
            critical_data_of([self])
        return self._critical


class CriticalData:
    """Split lines, interior critical points and the sorted critical values of ``h``.

    ``xs``/``ys``: the cell grid lines in s and t (including 0 and 1);
    ``points``: interior critical points [(s, t, h)]; ``values``: sorted array of all
    critical values (interior, along grid lines, at grid nodes); ``intervals``: ranges
    of h over the small boxes where a critical point was located but Newton did not
    converge (every offset in them is treated as critical); ``degenerate``: True
    when ``G1, G2`` share a factor in both variables (no cheap path for this patch).
    """

    def __init__(self, xs, ys, points, values, degenerate, intervals=()):
        self.xs, self.ys, self.points = xs, ys, points
        self.values = np.sort(np.asarray(values, dtype=float))
        self.degenerate = degenerate
        self.intervals = list(intervals)

    def near(self, d, eps):
        """True when ``d`` is within ``eps`` of a critical value (or of an interval of
        values around a critical point Newton did not pin down)."""
        if self.degenerate:
            return True
        if any(lo - eps <= d <= hi + eps for lo, hi in self.intervals):
            return True
        v = self.values
        if v.size == 0:
            return False
        k = np.searchsorted(v, d)
        return bool((k < v.size and v[k] - d <= eps) or (k > 0 and d - v[k - 1] <= eps))


def _gcd_lines(g, ctx):
    """For a common factor ``g``: (s-lines, t-lines, degenerate) of its zero set."""
    degs = g.degrees()
    if degs[0] > 0 and degs[1] > 0:
        return [], [], True
    if degs[0] > 0:
        return exact.unit_interval_roots(g), [], False
    swapped = g.compose(ctx.gen(1), ctx.gen(0))
    return [], exact.unit_interval_roots(swapped), False


def _line_tasks(hf, xs, ys):
    """The grid-line restrictions whose roots are critical points of h on the lines: per line
    s = x the polynomial ``G2(x, t)`` in t, per line t = y ``G1(s, y)`` in s, as
    (rows, fixed values, vertical)."""
    g1, g2 = hf.gradient_numerators()
    return [(line_polynomials(g2, xs, []), xs, True), (line_polynomials(g1, [], ys), ys, False)]


def _line_critical_values(hf, xs, ys, tasks, roots):
    """Critical values of h along the grid lines s = x (x in xs), t = y (y in ys) and at the
    nodes, from the roots of the rows of ``tasks`` (:func:`_line_tasks`; ``roots[k][i]`` of
    row i of task k, None: a line along which h is constant gives its value at 1/2)."""
    S, T = [], []
    for (_rows, fixed, vertical), task_roots in zip(tasks, roots):
        for value, r in zip(fixed, task_roots):
            r = np.array([0.5]) if r is None else r
            S.extend(np.full(r.size, value) if vertical else r)
            T.extend(r if vertical else np.full(r.size, value))
    for x in xs:
        for y in ys:
            S.append(x)
            T.append(y)
    return [float(v) for v in hf.value(np.array(S, float), np.array(T, float))]


def critical_data_of(hfs):
    """Compute the :class:`CriticalData` of every height function of ``hfs`` that has none yet:
    each patch's gcd analysis, then the interior critical points of all of them
    (``common_zeros_of``: the patches of one degree subdivided together) and the grid-line
    roots of all of them (one ``batch_real_roots`` call per row length)."""
    setups = []
    for hf in hfs:
        if hf._critical is not None:
            continue
        budget.check("critical values of the patches")
        setup = _critical_setup(hf)
        if isinstance(setup, CriticalData):
            hf._critical = setup
        else:
            setups.append((hf, setup))
    searched = [k for k, (_hf, st) in enumerate(setups) if st[3] is not None]
    zeros = dict(zip(searched, common_zeros_of([setups[k][1][3] for k in searched])))
    grids = []
    for k, (hf, (xs, ys, degenerate, _pair)) in enumerate(setups):
        xs, ys, points, intervals = _critical_points(hf, xs, ys, zeros.get(k, ()))
        grids.append((hf, (xs, ys, points, degenerate, intervals), _line_tasks(hf, xs, ys)))
    groups = {}  # row length -> [(grid, task, row index, row)]
    for g, (_hf, _grid, tasks) in enumerate(grids):
        for k, (rows, _fixed, _vertical) in enumerate(tasks):
            for i, row in enumerate(rows):
                groups.setdefault(len(row), []).append((g, k, i, row))
    roots = [[[None] * len(rows) for rows, _f, _v in tasks] for _hf, _grid, tasks in grids]
    for members in groups.values():
        for (g, k, i, _row), r in zip(members, batch_real_roots(np.array([m[3] for m in members]))):
            roots[g][k][i] = r
    for (hf, (xs, ys, points, degenerate, intervals), tasks), r in zip(grids, roots):
        values = [p[2] for p in points] + _line_critical_values(hf, xs, ys, tasks, r)
        hf._critical = CriticalData(np.array(xs), np.array(ys), points, values, degenerate, intervals)


def _critical_setup(hf):
    """(split lines xs, ys, degenerate, (G1, G2) with their gcd removed or None when no
    interior critical point can exist) of one patch, or its final :class:`CriticalData`
    when h is constant on it."""
    g1, g2 = hf.gradient_numerators()
    ctx = exact.context(("s", "t"))
    xs, ys, degenerate = [0.0, 1.0], [0.0, 1.0], False
    if one_signed(g1) or one_signed(g2):  # no interior critical point (convex hull)
        return xs, ys, False, None
    f1 = exact.from_float_grid(exact.round_relative(g1), ctx)
    f2 = exact.from_float_grid(exact.round_relative(g2), ctx)
    if f1.is_zero() or f2.is_zero():
        g = f2 if f1.is_zero() else f1
        if g.is_zero():  # h constant on the patch
            return CriticalData(np.array(xs), np.array(ys), [], [hf.value(0.5, 0.5)], True)
        lx, ly, degenerate = _gcd_lines(g, ctx)
        return xs + lx, ys + ly, degenerate, None
    g = f1.gcd(f2)
    if not g.is_constant():
        lx, ly, degenerate = _gcd_lines(g, ctx)
        xs, ys = xs + lx, ys + ly
        f1, f2 = f1 / g, f2 / g
        g1 = exact.to_float_grid(f1, tuple(d + 1 for d in f1.degrees()))
        g2 = exact.to_float_grid(f2, tuple(d + 1 for d in f2.degrees()))
    return xs, ys, degenerate, ((g1, g2) if g1.shape[0] > 1 or g1.shape[1] > 1 else None)


def _critical_points(hf, xs, ys, zeros):
    """(xs, ys, interior critical points [(s, t, h)], intervals) from the common zeros found:
    the points strictly inside the patch, their s-lines added to the grid; a point Newton
    did not settle gives the range of h over its box, widened, as an interval of critical
    values."""
    points, intervals = [], []
    for s_p, t_p, converged, size in zeros:
        if 1e-12 < s_p < 1 - 1e-12 and 1e-12 < t_p < 1 - 1e-12:
            points.append((s_p, t_p, float(hf.value(s_p, t_p))))
            if not converged:  # h over the box, widened: all of it counts as critical
                grid = np.linspace(-size, size, 5)
                S, T = np.meshgrid(np.clip(s_p + grid, 0, 1), np.clip(t_p + grid, 0, 1))
                vals = hf.value(S, T)
                spread = float(vals.max() - vals.min())
                intervals.append((float(vals.min()) - spread, float(vals.max()) + spread))
    xs = sorted(set(xs + [p[0] for p in points]))
    ys = sorted(set(ys))
    xs = [x for k, x in enumerate(xs) if k == 0 or x - xs[k - 1] > 1e-9]
    ys = [y for k, y in enumerate(ys) if k == 0 or y - ys[k - 1] > 1e-9]
    return xs, ys, points, intervals
