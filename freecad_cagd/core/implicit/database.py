"""The per-patch implicit database (notes: "Un ejemplo real en CANDEMAT").

Per patch *type* a generic implicit equation and inversion formulas with
symbolic control values are computed once and cached on disk; per patch only
their specialisation (evaluation of the cached coefficient functions),
a filter by evaluation and the error remain.

Type "bilinear" (polynomial degree (1, 1), the patches of ``sample:die``): with
``P = a + b s + c t + d s t`` (``a = P00``, ``b = P10 - P00``, ``c = P01 - P00``,
``d = P11 - P10 - P01 + P00``), ``L1 = (X - a).(c x d)``, ``L2 = (X - a).(b x d)``
and ``k = det(b, c, d)`` the inversion is ``s = L1 / k``, ``t = -L2 / k``
(``implicit_inversion``) and substituting into ``(X - a - b s - c t - d s t).(b x c) = 0``
gives the generic quadric

    H(X) = k (X - a).(b x c) + L1 L2 = 0,

whose 10 coefficients in ``x, y, z`` are polynomials in the 12 control values
(cached as coefficient tables: data, never code).

Type "revolution(n)" (a patch of a surface of revolution, detected from its
circular arcs, ``implicit_revolution``): the notes' generic revolution equation
``sqfree(res_t(q^2 w - |p_r|^2, q z - p_z))`` in the profile's control values,
specialised by one univariate resultant (exact, flint); degree ``2 n``. It is a
formula, not an expanded table: expanding the generic Sylvester determinant
(size ``3n``, 12 for the quartic profile) in the ``4 (n + 1)`` symbolic control
values is not practical, its specialisation costs ~15 ms.

Type "rational-bilinear" (rational degree (1, 1)): with the homogeneous power
form ``A + B s + C t + D s t`` and ``(a, b, c, d) = adj[A B C D] (x, y, z, 1)``,
``H = a d - b c`` and the exact inversion ``s = b / a``, ``t = c / a``; the 10
coefficients (degree 6 in the 16 homogeneous control values) are cached like
the bilinear ones.

Type "planar": the plane of the control net (degree 1).

Other types (bidegree ``(p, q)``, rational or not) have no generic form here:
their entry is the exact Dixon implicitization of the patch
(``implicitize.implicitize_patch``). Each entry records ``path``
("generic-specialised" or "direct") and ``path_reason``.

Filter by evaluation: a specialisation is rejected when it is identically zero,
has the wrong degree, or does not vanish on the patch (normalised residual
above ``1e-6`` on a 7 x 7 grid, e.g. a planar bilinear patch where ``k = 0``);
the patch is then implicitized directly. Error of each entry: mean and max of
the normalised ``|H|`` over the sample points.
"""
import json
import os
import time

import numpy as np
import sympy

from freecad_cagd.core import budget

from freecad_cagd.core.poly.exact import context, fq, poly_str
from freecad_cagd.core.implicit.residuals import normalised_residuals

VERSION = 2
GENERIC_CACHE_VERSION = 3  # v3: coefficient tables (v2 held Python arithmetic text)
REJECT_RESIDUAL = 1e-6
EXACT_DIGITS = 40  # exact coefficients are stored when none is longer (else normalised floats only)
_GENERIC = {}


def default_cache_dir():
    return os.path.join(os.path.expanduser("~"), ".cache", "freecad_cagd")


def patch_type(patch):
    """Type key: "planar", "revolution(n)" (profile degree n), "bilinear", "rational-bilinear",
    or "bezier(p,q)" / "rational-bezier(p,q)"."""
    from freecad_cagd.core.implicit.implicitize import plane_of_net
    from freecad_cagd.core.implicit.revolution import revolution_of_patch
    rev = revolution_of_patch(patch)
    if rev is not None:
        return "revolution(%d)" % rev.profile_degree
    if plane_of_net(patch) is not None:
        return "planar"
    p, q = patch.degree
    if (p, q) == (1, 1):
        return "rational-bilinear" if patch.is_rational else "bilinear"
    return "%sbezier(%d,%d)" % ("rational-" if patch.is_rational else "", p, q)


def _derive_bilinear():
    """Generic bilinear implicit equation and inversion (sympy, control values symbolic)."""
    ctrl = sympy.symbols("x00 y00 z00 x10 y10 z10 x01 y01 z01 x11 y11 z11")
    P = {key: sympy.Matrix(ctrl[3 * k:3 * k + 3]) for k, key in enumerate(("00", "10", "01", "11"))}
    X = sympy.Matrix(sympy.symbols("x y z"))
    a, b, c = P["00"], P["10"] - P["00"], P["01"] - P["00"]
    d = P["11"] - P["10"] - P["01"] + P["00"]
    k = sympy.Matrix.hstack(b, c, d).det()
    L1 = (X - a).dot(c.cross(d))
    L2 = (X - a).dot(b.cross(d))
    H = sympy.Poly(sympy.expand(k * (X - a).dot(b.cross(c)) + L1 * L2), *X)
    return {"symbols": [str(s) for s in ctrl],
            "coefficients": _coefficient_table(H, ctrl),
            "inversion": {"s": str(L1 / k), "t": str(-L2 / k)}}


def _derive_rational_bilinear():
    """Generic rational bilinear quadric and inversion (sympy, homogeneous control values symbolic).

    Homogeneous power form ``Xh(s, t) = A + B s + C t + D s t`` (``A = P00``,
    ``B = P10 - P00``, ``C = P01 - P00``, ``D = P11 - P10 - P01 + P00``, vectors
    ``(wx, wy, wz, w)``) and ``M = [A B C D]``: ``xi = (x, y, z, 1)`` is a surface point iff
    ``M^-1 xi`` is proportional to ``(1, s, t, s t)``, i.e. with ``(a, b, c, d) = adj(M) xi``

        H = a d - b c = 0,     s = b / a,   t = c / a

    (exact rational inversion). The 10 coefficients are degree-6 polynomials in the
    16 control values (66 or 116 terms each)."""
    ctrl = sympy.symbols("X00 Y00 Z00 W00 X10 Y10 Z10 W10 X01 Y01 Z01 W01 X11 Y11 Z11 W11")
    P = {key: sympy.Matrix(ctrl[4 * k:4 * k + 4]) for k, key in enumerate(("00", "10", "01", "11"))}
    A, B, C = P["00"], P["10"] - P["00"], P["01"] - P["00"]
    D = P["11"] - P["10"] - P["01"] + P["00"]
    adj = sympy.Matrix.hstack(A, B, C, D).adjugate()
    X = sympy.symbols("x y z")
    forms = [(adj[i, :] * sympy.Matrix(list(X) + [1]))[0] for i in range(4)]
    H = sympy.Poly(sympy.expand(forms[0] * forms[3] - forms[1] * forms[2]), *X)
    return {"symbols": [str(s) for s in ctrl],
            "coefficients": _coefficient_table(H, ctrl),
            "inversion": {"s": "b / a", "t": "c / a", "(a, b, c, d)": "adj(M) (x, y, z, 1)"}}


def _coefficient_table(H, ctrl):
    """``{"i,j,k": [[exponents of ctrl..., numerator, denominator], ...]}``: each coefficient of
    ``H`` (a polynomial in the control values ``ctrl``) as its list of exact terms."""
    table = {}
    for m, cf in H.terms():
        terms = sympy.Poly(cf, *ctrl).terms()
        table[",".join(map(str, m))] = [[int(e) for e in mon] + [int(c.p), int(c.q)] for mon, c in terms]
    return table


def _read_table(data, kind):
    """``(monomials, evaluate)`` from cached generic data, or None when the data is not a
    well-formed coefficient table of ``kind`` (it is then derived again)."""
    symbols, table = data.get("symbols"), data.get("coefficients")
    nvars = {"bilinear": 12, "rational-bilinear": 16}[kind]
    if not (isinstance(symbols, list) and len(symbols) == nvars and isinstance(table, dict) and table
            and isinstance(data.get("inversion"), dict)):
        return None
    monos, rows, owner = [], [], []
    for key, terms in table.items():
        try:
            mono = tuple(int(v) for v in key.split(","))
        except ValueError:
            return None
        if len(mono) != 3 or not isinstance(terms, list):
            return None
        for term in terms:
            if not (isinstance(term, list) and len(term) == nvars + 2
                    and all(isinstance(v, int) and not isinstance(v, bool) for v in term)
                    and all(0 <= e <= 8 for e in term[:nvars]) and term[-1] > 0):
                return None
            rows.append(term)
            owner.append(len(monos))
        monos.append(mono)
    exps = np.array([r[:nvars] for r in rows], dtype=float)
    coeffs = np.array([r[nvars] / r[nvars + 1] for r in rows])
    owner = np.array(owner)

    def evaluate(*values):
        terms = coeffs * np.prod(np.asarray(values, dtype=float)[None, :] ** exps, axis=1)
        return list(np.bincount(owner, weights=terms, minlength=len(monos)))
    return monos, evaluate


_DERIVE = {"bilinear": _derive_bilinear, "rational-bilinear": _derive_rational_bilinear}


def generic_entry(kind, cache_dir=None):
    """The compiled generic data of type ``kind`` ("bilinear" or "rational-bilinear"), cached in
    memory and on disk."""
    folder = cache_dir or default_cache_dir()
    path = os.path.join(folder, "implicit_generic_v%d_%s.json" % (GENERIC_CACHE_VERSION, kind))
    if path in _GENERIC:
        return _GENERIC[path]
    data, table = None, None
    if os.path.isfile(path):
        try:
            with open(path) as fh:
                data = json.load(fh)
        except (OSError, ValueError):
            data = None
        table = _read_table(data, kind) if isinstance(data, dict) else None
    if table is None:
        data = _DERIVE[kind]()
        table = _read_table(data, kind)
        _write_cache(path, data)
    monos, func = table
    compiled = {"monomials": monos, "func": func, "path": path, "inversion": data["inversion"]}
    _GENERIC[path] = compiled
    return compiled


def _write_cache(path, data):
    """Store derived generic data atomically; an unwritable cache only costs the derivation
    next time."""
    folder = os.path.dirname(path)
    try:
        os.makedirs(folder, exist_ok=True)
        tmp = "%s.%d.tmp" % (path, os.getpid())
        with open(tmp, "w") as fh:
            json.dump(data, fh)
        os.replace(tmp, path)
    except OSError:
        pass


class PatchEntry:
    """One patch of the database (``to_dict``/``from_dict`` for JSON and document storage)."""

    FIELDS = ("index", "type", "degree", "method", "seconds", "error_mean", "error_max", "status",
              "path", "path_reason", "coefficients", "inversion", "Pw", "domain", "equation", "exact")

    def __init__(self, **kw):
        for f in self.FIELDS:
            setattr(self, f, kw.get(f))

    def to_dict(self):
        out = {f: getattr(self, f) for f in self.FIELDS}
        out["coefficients"] = [[list(m), c] for m, c in self.coefficients]
        return out

    @classmethod
    def from_dict(cls, data):
        """An entry from stored data; ``InputError`` when its equation is not a table of
        exponent triples and numbers (exact ones as ``"p/q"`` text, read by ``Fraction``)."""
        from fractions import Fraction
        from freecad_cagd.core.errors import InputError
        data = dict(data)
        try:
            data["coefficients"] = [(tuple(int(e) for e in m), float(c)) for m, c in data["coefficients"]]
            if data.get("exact"):
                data["exact"] = [[[int(e) for e in m], str(Fraction(c))] for m, c in data["exact"]]
        except (KeyError, TypeError, ValueError, ZeroDivisionError) as exc:
            raise InputError("malformed implicit database entry: %s" % exc)
        return cls(**{k: v for k, v in data.items() if k in cls.FIELDS})

    def equation_poly(self):
        """``H`` as a flint polynomial: the exact rational coefficients when stored (``exact``:
        short ones, e.g. a revolution equation from snapped data), else the normalised float
        coefficients taken exactly."""
        from fractions import Fraction
        ctx = context(("x", "y", "z"))
        if self.exact:
            return ctx.from_dict({tuple(m): fq(Fraction(c)) for m, c in self.exact})
        return ctx.from_dict({m: fq(c) for m, c in self.coefficients if c != 0.0})

    def patch(self):
        from freecad_cagd.core.splines.bezier import BezierPatch
        return BezierPatch(np.array(self.Pw, float), domain=self.domain, index=self.index)

    def inverse(self):
        """The inversion as a callable ``Inversion`` (exact formulas when stored, else rebuilt)."""
        from freecad_cagd.core.implicit.inversion import bilinear_inversion, rational_bilinear_inversion
        from freecad_cagd.core.implicit.implicitize import implicitize_patch
        patch = self.patch()
        return (bilinear_inversion(patch) or rational_bilinear_inversion(patch)
                or implicitize_patch(patch).inversion)


def _normalised(coeff_map):
    scale = max((abs(c) for _, c in coeff_map), default=0.0)
    return [(m, c / scale) for m, c in coeff_map] if scale > 0 else list(coeff_map)


def _float_coefficients(H):
    """``[(monomial, float)]`` of ``H`` scaled exactly to a largest coefficient 1 (no overflow)."""
    coeffs = H.coeffs()
    top = max(abs(c) for c in coeffs)
    return [(tuple(int(e) for e in m), float(c / top)) for m, c in zip(H.monoms(), coeffs)]


def _grid(patch, samples=7):
    g = np.linspace(0.0, 1.0, samples)
    S, T = np.meshgrid(g, g, indexing="ij")
    return patch.evaluate(S.ravel(), T.ravel())


def _control_values(kind, patch):
    if kind == "bilinear":
        return [float(v) for corner in ((0, 0), (1, 0), (0, 1), (1, 1)) for v in patch.poles[corner]]
    return [float(v) for corner in ((0, 0), (1, 0), (0, 1), (1, 1)) for v in patch.Pw[corner]]


def specialise(kind, patch, cache_dir=None):
    """``(coefficients, status)`` of the generic equation of ``kind`` at this patch."""
    gen = generic_entry(kind, cache_dir)
    coeffs = list(zip(gen["monomials"], gen["func"](*_control_values(kind, patch))))
    scale = max(abs(c) for _, c in coeffs)
    if scale == 0.0:
        return coeffs, "rejected: identically zero"
    if max(abs(c) for m, c in coeffs if sum(m) == 2) <= 1e-12 * scale:
        return coeffs, "rejected: wrong degree"
    return _normalised(coeffs), "ok"


NOT_GENERIC = ("no generic equation with symbolic control values for this type: the generic "
               "(p, q) Dixon determinant is not expandable (bicubic: 18 x 18 matrix, degree 18 in "
               "x, y, z with 48 symbolic control values; see docs/implicit.md)")


def make_entry(patch, cache_dir=None):
    """The database entry of one patch: the generic equation of its type specialised (path
    "generic-specialised") where one exists and passes the filter by evaluation, else the
    patch's own implicitization (path "direct"); ``path_reason`` says why."""
    from freecad_cagd.core.implicit.implicitize import implicitize_patch
    kind = patch_type(patch)
    if kind in _DERIVE:
        generic_entry(kind, cache_dir)  # computed once (and cached): not part of the patch's time
    start = time.perf_counter()
    pts = _grid(patch)
    inversion = None
    if kind in _DERIVE:
        coeffs, status = specialise(kind, patch, cache_dir)
        method = "generic %s quadric (cached), specialised" % kind
        if status == "ok":
            ctx = context(("x", "y", "z"))
            H = ctx.from_dict({m: fq(c) for m, c in coeffs if c != 0.0})
            res = normalised_residuals(H, pts)
            if res.max() > REJECT_RESIDUAL:
                status = "rejected: does not vanish on the patch (max residual %.2g)" % res.max()
        if status == "ok":
            from freecad_cagd.core.implicit.inversion import bilinear_inversion, rational_bilinear_inversion, newton_inversion
            inv = bilinear_inversion(patch) or rational_bilinear_inversion(patch) or newton_inversion(patch)
            inv.measure(patch)
            inversion = inv.to_dict()
            path, reason = "generic-specialised", "generic %s quadric passed the filter by evaluation" % kind
        else:
            reason = "generic %s quadric %s" % (kind, status)
    elif kind.startswith("revolution"):
        reason = "surface of revolution detected"
    elif kind == "planar":
        reason = "planar control net: the plane (degree 1) is exact; a generic quadric would degenerate"
    else:
        reason = NOT_GENERIC
    exact = None
    if inversion is None:
        result = implicitize_patch(patch)
        H = exact = result.equation
        coeffs = _float_coefficients(H)
        method = result.method + ("" if kind not in _DERIVE else " (generic %s rejected)" % kind)
        inversion = result.inversion.to_dict()
        expected = result.extra.get("expected_degree")
        path = "generic-specialised" if kind.startswith("revolution") else "direct"
        if path == "generic-specialised" and (result.residual_max > REJECT_RESIDUAL
                                              or result.degree != expected):
            reason += ("; generic revolution equation rejected (degree %d, expected %d, max residual "
                       "%.2g): Dixon" % (result.degree, expected, result.residual_max))
            result = implicitize_patch(patch, method="dixon")
            H = exact = result.equation
            path, method = "direct", result.method
            coeffs = _float_coefficients(H)
            inversion = result.inversion.to_dict()
    ctx = context(("x", "y", "z"))
    H = ctx.from_dict({m: fq(c) for m, c in coeffs if c != 0.0})
    res = normalised_residuals(H, pts)
    if exact is not None and any(len(str(c)) > EXACT_DIGITS for c in exact.coeffs()):
        exact = None
    if exact is not None:
        exact = [[[int(e) for e in m], str(c)] for m, c in zip(exact.monoms(), exact.coeffs())]
    return PatchEntry(index=list(patch.index), type=kind, degree=max(sum(m) for m, c in coeffs if c != 0),
                      method=method, seconds=time.perf_counter() - start, error_mean=float(res.mean()),
                      error_max=float(res.max()), status="ok", path=path, path_reason=reason,
                      coefficients=[(tuple(int(e) for e in m), float(c)) for m, c in coeffs if c != 0],
                      inversion=inversion, Pw=np.asarray(patch.Pw).tolist(),
                      domain=[list(d) for d in patch.domain], equation=poly_str(H), exact=exact)


def build_database(patches, cache_dir=None, progress=None):
    """Entries for ``patches`` (iterable of ``(face_index, BezierPatch)``); ``progress(done, total)``
    returning False cancels (``InterruptedError``)."""
    patches = list(patches)
    entries = []
    for k, (face, patch) in enumerate(patches):
        budget.check("implicitizing patch %d of %d" % (k + 1, len(patches)))
        entry = make_entry(patch, cache_dir)
        entry.face = face
        entries.append(entry)
        if progress is not None and progress(k + 1, len(patches)) is False:
            raise InterruptedError("implicit database cancelled")
    return entries


def database_to_json(entries, indent=None):
    return json.dumps({"format": "freecad_cagd implicit database", "version": VERSION,
                       "entries": [dict(e.to_dict(), face=getattr(e, "face", None)) for e in entries]},
                      indent=indent)


def database_from_json(text):
    from freecad_cagd.core.errors import InputError
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise InputError("not an implicit database JSON: %s" % exc)
    if not isinstance(data, dict) or data.get("format") != "freecad_cagd implicit database":
        raise InputError("not an implicit database JSON (missing format tag)")
    entries = []
    for item in data.get("entries", []):
        face = item.pop("face", None)
        entry = PatchEntry.from_dict(item)
        entry.face = face
        entries.append(entry)
    return entries
