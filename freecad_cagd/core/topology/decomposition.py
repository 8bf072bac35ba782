"""Cylindrical decomposition of a sheared curve F(X, Y) = 0 inside a finite box.

Section 4 of the notes (González-Vega & Necula 2002), steps 1-3, with the box:

1. The fibres are the real roots, inside the box's X-range, of the irreducible
   factors of R(X) = Res_Y(F, F_Y) (critical fibres) and of the crossing
   polynomials of the box sides (boundary fibres: side y = c gives F(X, c), side
   x = c gives F(X, (c - X)/a), or X - c when a = 0). Roots of the leading
   coefficient lc_Y(F) are not allowed in the X-range (no vertical asymptote
   there; the caller shears otherwise). Equal factors are merged, so a side
   crossing on a critical fibre is recognised exactly.
2. ``fibres.fibre_points`` gives the real points of each fibre; a point is
   *boundary* when it is a side crossing (the one fibre point whose ball meets
   the crossing's Y), else strictly inside or outside the box (ball comparisons).
3. Between consecutive fibres a rational sample X = gamma: the real roots of
   F(gamma, Y) are the arcs of that cell, sorted by Y. No arc crosses a side
   inside a cell (every crossing is on a fibre), so an arc is inside the box iff
   its sample point is. ``fibres.arc_target`` joins each arc to its end points
   on the two fibres (the branch counts left and right of each point).

The result (``Decomposition``) is the fine graph: fibre points in the closed
box as vertices, arcs inside the box as edges, each with its sample point.
"""
from fractions import Fraction

import flint

from .fibres import FactorData, arc_target, critical_half_branches, fibre_points
from .polynomial import X_GEN, Y_GEN, integer_poly, substitute_y, x_only_poly, y_coefficients
from .realroots import NeedPrecision, real_roots_exact, sample_roots_exact, simplest_between, to_arb


class SideOnCurve(Exception):
    """A box side lies on the curve (the caller moves that side)."""

    def __init__(self, side):
        super().__init__(side)
        self.side = side


class LeadingCoefficientVanishes(Exception):
    """lc_Y(F) has a real root in the box's X-range: shear again."""


SIDES = ("left", "right", "bottom", "top")


def x_range(box, a):
    """[min, max] of X = x - a y over the box (Fractions)."""
    x0, x1, y0, y1 = box
    values = [x - a * y for x in (x0, x1) for y in (y0, y1)]
    return min(values), max(values)


def _key(p):
    if p.leading_coefficient() < 0:
        p = -p
    return tuple(int(c) for c in p.coeffs()), p


def _factors(p):
    """Irreducible factors (fmpz_poly, positive leading coefficient) of p != 0."""
    if p.degree() <= 0:
        return []
    _, facs = p.factor()
    return [_key(f) for f, _ in facs if f.degree() > 0]


class FineVertex:
    __slots__ = ("fibre", "index", "point", "left", "right", "id")

    def __init__(self, fibre, index, point):
        self.fibre, self.index, self.point = fibre, index, point
        self.left = self.right = 0
        self.id = None


class FineEdge:
    __slots__ = ("start", "end", "sample", "cell")

    def __init__(self, start, end, sample, cell):
        self.start, self.end, self.sample, self.cell = start, end, sample, cell


class Fibre:
    __slots__ = ("value", "key", "data", "sides", "points", "critical_index", "exact")

    def __init__(self, value, key, data, sides, exact):
        self.value, self.key, self.data, self.sides, self.exact = value, key, data, sides, exact
        self.points, self.critical_index = [], None


class Decomposition:
    """Fibres, cells and the fine graph of F = 0 in ``box`` for the shear ``a``."""

    def __init__(self, F, box, a, cache, progress=None):
        self.a, self.box = a, box
        self.progress = progress
        self.F = F
        self.Fy = y_coefficients(F)
        self.dFy = [j * c for j, c in enumerate(self.Fy)][1:]   # F_Y
        self.dFx = _trim([c.derivative() for c in self.Fy])     # F_X
        self.n = len(self.Fy) - 1
        self.xlo, self.xhi = x_range(box, a)
        self.box_arb = tuple(to_arb(v) for v in box)
        self.xlo_arb, self.xhi_arb = to_arb(self.xlo), to_arb(self.xhi)
        lc = self.Fy[-1]
        if cache.get("lc_checked") != a:
            for root in real_roots_exact(integer_poly(_squarefree(lc))):
                if self._in_range(root, lc):
                    raise LeadingCoefficientVanishes()
            cache["lc_checked"] = a
        self.cache = cache
        self._build_fibres(F)
        self._build_points()
        self._build_cells()

    def int_dict(self):
        """{(i, j): int} of the unsheared polynomial f(x, y) = F(x - a y, y)."""
        f = self.F.compose(X_GEN - self.a * Y_GEN, Y_GEN) if self.a else self.F
        return {m: int(c) for m, c in f.to_dict().items()}

    # ---------------------------------------------------------------- fibres
    def _in_range(self, root, poly):
        lo, hi = self.xlo_arb, self.xhi_arb
        if root > hi or root < lo:
            return False
        if root > lo and root < hi:
            return True
        # touching an end of the range: only a rational root can equal it
        for end in (self.xlo, self.xhi):
            if poly(flint.fmpq(end.numerator, end.denominator)) == 0 and root.overlaps(to_arb(end)):
                return True
        raise NeedPrecision("fibre not separated from the box's X-range")

    def _side_polys(self):
        x0, x1, y0, y1 = self.box
        out = {}
        for side, c in (("bottom", y0), ("top", y1)):
            out[side] = substitute_y(self.Fy, c)
        for side, c in (("left", x0), ("right", x1)):
            cq = flint.fmpq(c.numerator, c.denominator)
            if self.a == 0:
                # the side is the fibre X = c; it lies on the curve iff F(c, Y) = 0
                if all(F(cq) == 0 for F in self.Fy):
                    raise SideOnCurve(side)
                out[side] = flint.fmpq_poly([-cq, 1])
            else:
                y_of_x = flint.fmpq_poly([cq, -1]) / self.a
                acc = flint.fmpq_poly([])
                for F in reversed(self.Fy):
                    acc = acc * y_of_x + flint.fmpq_poly(F)
                out[side] = acc
        for side, p in out.items():
            if p.is_zero():
                raise SideOnCurve(side)
        return out

    def _build_fibres(self, F):
        cache = self.cache
        if "factors" not in cache:
            R = x_only_poly(F.resultant(F.derivative(1), "y"))
            table = {}
            for key, p in _factors(R):
                table.setdefault(key, [p, set()])[1].add("critical")
            for key, p in _factors(integer_poly(_squarefree(self.Fy[-1]))):
                table.setdefault(key, [p, set()])[1].add("lc")
            for side, h in self._side_polys().items():
                for key, p in _factors(integer_poly(h)):
                    table.setdefault(key, [p, set()])[1].add(side)
            cache["factors"] = table
            cache["data"] = {}
        fibres = []
        for key, (p, tags) in cache["factors"].items():
            for root in real_roots_exact(p):
                fibres.append((root, key, p, tags))
        fibres.sort(key=lambda t: float(t[0].mid()))
        for a, b in zip(fibres, fibres[1:]):
            if not a[0] < b[0]:
                raise NeedPrecision("fibres not separated")
        self.all_values = [f[0] for f in fibres]
        self.fibres = []
        self.first_index = None
        for i, (root, key, p, tags) in enumerate(fibres):
            if not self._in_range(root, p):
                continue
            if self.first_index is None:
                self.first_index = i
            critical = "critical" in tags
            if key not in cache["data"]:
                cache["data"][key] = FactorData(p, self.Fy, self.dFy, self.dFx, critical)
            exact = None
            if p.degree() == 1:
                exact = Fraction(-int(p[0]), int(p[1]))
            self.fibres.append(Fibre(root, key, cache["data"][key], tags & set(SIDES), exact))

    def _tick(self, done):
        """Progress: one step per fibre, then one per cell."""
        if self.progress is not None:
            self.progress(done, 2 * len(self.fibres))

    def _build_points(self):
        x0, x1, y0, y1 = self.box_arb
        a = self.a
        for k, fib in enumerate(self.fibres):
            self._tick(k)
            fib.points, fib.critical_index = fibre_points(fib.data, fib.value)
            # crossings of sides y = c
            for side, c in (("bottom", self.box[2]), ("top", self.box[3])):
                if side not in fib.sides:
                    continue
                x = fib.value + a * to_arb(c)
                if not self._within(x, self.box[0], self.box[1], fib, lambda e: e + a * c):
                    continue
                self._tag(fib, side, to_arb(c))
            # crossings of sides x = c
            for side, c in (("left", self.box[0]), ("right", self.box[1])):
                if side not in fib.sides:
                    continue
                if a == 0:
                    for p in fib.points:
                        if p.sides:
                            continue  # a corner, already tagged by y = y0 / y1
                        if p.y > y0 and p.y < y1:
                            p.sides.add(side)
                        elif p.y.overlaps(y0) or p.y.overlaps(y1):
                            raise NeedPrecision("fibre point near a box corner")
                    continue
                y = (to_arb(c) - fib.value) / a
                if not self._within(y, self.box[2], self.box[3], fib, lambda e: (c - e) / a):
                    continue
                self._tag(fib, side, y)
            for p in fib.points:
                if p.sides:
                    p.status = "boundary"
                    continue
                x = fib.value + a * p.y
                if x > x0 and x < x1 and p.y > y0 and p.y < y1:
                    p.status = "inside"
                elif x < x0 or x > x1 or p.y < y0 or p.y > y1:
                    p.status = "outside"
                else:
                    raise NeedPrecision("fibre point not separated from the box")

    @staticmethod
    def _within(value, lo, hi, fib, exact_of):
        """Is the ball ``value`` in [lo, hi]? Equality only on a rational fibre."""
        if value > to_arb(lo) and value < to_arb(hi):
            return True
        if value < to_arb(lo) or value > to_arb(hi):
            return False
        if fib.exact is not None:
            v = exact_of(fib.exact)
            return lo <= v <= hi
        raise NeedPrecision("side crossing near a box corner")

    @staticmethod
    def _tag(fib, side, ball):
        """Mark the fibre point that is the side's crossing. The crossing's Y (in ``ball``)
        is exactly a root of F(alpha, Y), so it is the one point whose ball meets it."""
        hits = [p for p in fib.points if p.y.overlaps(ball)]
        if len(hits) != 1:
            raise NeedPrecision("side crossing not identified on its fibre")
        hits[0].sides.add(side)

    # ----------------------------------------------------------------- cells
    def _sample_roots(self, gamma):
        P = integer_poly(substitute_y_x(self.Fy, gamma))
        return sample_roots_exact(P)

    def _build_cells(self):
        x0, x1, y0, y1 = self.box_arb
        a = self.a
        self.vertices, self.edges = [], []
        index = {}
        for fi, fib in enumerate(self.fibres):
            for pi, p in enumerate(fib.points):
                if p.status != "outside":
                    v = FineVertex(fi, pi, p)
                    v.id = len(self.vertices)
                    index[(fi, pi)] = v
                    self.vertices.append(v)
        self.cells = []
        counts = []
        for i in range(len(self.fibres) - 1):
            self._tick(len(self.fibres) + i)
            gamma = simplest_between(self.fibres[i].value, self.fibres[i + 1].value)
            roots = self._sample_roots(gamma)
            counts.append(len(roots))
            self.cells.append((gamma, roots))
        # arcs beyond the first / last fibre: only counted (branch numbers)
        self.outer_counts = self._outer_counts()
        left_counts = [self.outer_counts[0]] + counts
        right_counts = counts + [self.outer_counts[1]]
        for fi, fib in enumerate(self.fibres):
            c = fib.critical_index
            if c is not None:
                s = len(fib.points)
                crit = fib.points[c]
                crit_left = critical_half_branches(left_counts[fi], s) if left_counts[fi] is not None else None
                crit_right = critical_half_branches(right_counts[fi], s) if right_counts[fi] is not None else None
                crit.total = (crit_left, crit_right)
        for i, (gamma, roots) in enumerate(self.cells):
            ga = to_arb(gamma)
            left, right = self.fibres[i], self.fibres[i + 1]
            for j, y in enumerate(roots):
                x = ga + a * y
                if x > x0 and x < x1 and y > y0 and y < y1:
                    pass
                elif x < x0 or x > x1 or y < y0 or y > y1:
                    continue
                else:
                    raise NeedPrecision("sample point not separated from the box")
                si = arc_target(len(roots), len(left.points), left.critical_index, j)
                ei = arc_target(len(roots), len(right.points), right.critical_index, j)
                start, end = index.get((i, si)), index.get((i + 1, ei))
                if start is None or end is None:
                    raise ArithmeticError("an arc inside the box ends outside it")
                start.right += 1
                end.left += 1
                self.edges.append(FineEdge(start, end, (gamma, y), i))

    def _outer_counts(self):
        """Arc counts just left of the first and right of the last fibre (None if no fibre)."""
        if not self.fibres:
            return (None, None)
        out = []
        first = self.first_index
        last = first + len(self.fibres) - 1
        values = self.all_values
        for side in (0, 1):
            if side == 0:
                lo = values[first - 1] if first > 0 else values[first] - 1
                hi = values[first]
            else:
                lo = values[last]
                hi = values[last + 1] if last + 1 < len(values) else values[last] + 1
            gamma = simplest_between(lo, hi)
            lc = self.Fy[-1](flint.fmpq(gamma.numerator, gamma.denominator))
            out.append(len(self._sample_roots(gamma)) if lc != 0 else None)
        return tuple(out)


def _trim(polys):
    """Drop trailing zero polynomials."""
    while polys and polys[-1].is_zero():
        polys.pop()
    return polys


def substitute_y_x(Fy, gamma):
    """F(gamma, Y) as an fmpq_poly in Y for rational gamma."""
    g = flint.fmpq(gamma.numerator, gamma.denominator)
    return flint.fmpq_poly([F(g) for F in Fy])


def _squarefree(p):
    """Square-free part of a univariate polynomial."""
    if p.degree() <= 0:
        return p
    _, facs = p.factor_squarefree()
    out = flint.fmpz_poly([1])
    for f, _ in facs:
        out *= f
    return out
