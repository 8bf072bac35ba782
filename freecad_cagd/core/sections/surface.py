"""Sections of B-spline surfaces by a family of parallel planes ``n . x = level``.

``section_surface(surface, normal, levels)`` sections one ``BSplineSurface`` of
the kernel; ``section_patches(patches, normal, levels, tol)`` does the work for
patches of any number of surfaces (the document side passes the patches of all
the faces of a shape, each with its trimming region).

Per Bézier patch the height function ``h = n . P / W`` is built once for the
family (``sections.height``: its critical values and split lines). Then, for
every level:

* patches whose height range misses the level are skipped;
* levels away from every critical value go together through the vectorised
  regular (Morse) path; levels near a critical value, and anything the regular
  path doubts, go through the exact path (``sections.exact_path.exact_section``, the
  curve topology of the notes' section 4) or, with ``method="implicit"``,
  through ``implicit.section``;
* each piece becomes a chain of cubic Hermite spans built from the tracer's true
  points and exact tangents and checked against the true curve within ``CHAIN_SHARE tol``
  (``core.curves``); its chord samples within ``TRIM_CHORD tol`` are the piece's points,
  which the trimming and joining below use (a crossing located on such a chord lies on the
  normal through the chord point nearest it, as does the chain point at the chord's
  parameter, so the chain is cut at the crossing up to second order; the points
  written are made later from the chains);
  the pieces are joined per surface into the untrimmed section's curves, trimmed exactly to the face (``sections.trim``: split
  where the plane crosses the face's edges, each piece classified by one interior
  point) and joined across faces by the B-rep's keys (``sections.join``).

A *region* (a trimmed face) is an object with ``contains(u, v) -> bool array``
(parameters of the surface the patch came from), ``crossings(level) ->
[trim.Crossing]`` (where the plane crosses the face's edges, with their keys) and
optionally ``drop(point) -> bool`` (the point lies on an edge that is itself in the
plane); ``None`` means the whole parameter rectangle. The steps are public for the
document side, which adds faces of its own (``analytic``): ``patch_sections`` (raw
per-face pieces of each level), ``face_pieces`` (trimming) and ``finish_section``
(joining).

The work is bounded by the ambient ``core.budget`` (deadline and cancel), and
``step(k)`` is called after each level ``k`` (1-based) for progress.
"""
import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core import precision
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.sections.height import HeightFunction, critical_data_of
from freecad_cagd.core.curves.assemble import concatenate
from freecad_cagd.core.curves.chain import samples_of, true_cut_ends
from freecad_cagd.core.curves.section_chains import attach_chains, lift, piece_chains
from freecad_cagd.core.sections.carrier import PolylineCarrier
from freecad_cagd.core.sections.join import Component, join_pieces, join_tagged
from freecad_cagd.core.sections.exact_path import exact_section
from freecad_cagd.core.sections.patch import PatchGeometry
from freecad_cagd.core.sections.regular import regular_sections
from freecad_cagd.core.sections.trim import Piece, split_carrier
from freecad_cagd.core.validate import finite, tolerance, unit_normal

METHODS = ("parametric", "implicit")
MAX_LEVELS = 10_000  # planes of one family, checked before any work
_CHUNK = 10  # levels per batch (progress granularity)
TRIM_CHORD = 2.0  # chord tolerance of the pieces' points for trimming and joining, relative to tol


class PlaneSection:
    """The section by one plane ``normal . x = level``.

    ``components``: [Component] (``kind`` closed/open/point, ``points`` (k, 3),
    ``length``, ``end_keys``); ``singular_points`` [(x, y, z)]; ``messages`` [str];
    ``stats`` dict (patches hit, exact analyses); ``open_ends``: the B-rep key (or None)
    of every point where a wire stops."""

    def __init__(self, level, normal, components, singular_points, messages, stats, open_ends=()):
        self.level, self.normal = level, tuple(normal)
        self.components, self.singular_points = components, singular_points
        self.messages, self.stats = messages, stats
        self.open_ends = list(open_ends)

    @property
    def offset(self):
        """The former name of ``level`` (kept for one release)."""
        return self.level

    def count(self, kind):
        return sum(1 for c in self.components if c.kind == kind)

    def summary(self):
        """Report counts: curves, closed loops, isolated points, singular points."""
        return {"curves": self.count("open") + self.count("closed"), "closed": self.count("closed"),
                "isolated_points": self.count("point"), "singular_points": len(self.singular_points)}

    def to_dict(self, points_tol=None):
        out = {"level": self.level, "offset": self.level, "normal": list(self.normal),
               "components": [c.to_dict(points_tol) for c in self.components],
               "singular_points": [list(p) for p in self.singular_points]}
        if self.messages:
            out["messages"] = list(self.messages)
        out["counts"] = self.summary()
        return out


class PreparedPatch:
    """One Bézier patch with its height function for the family's normal, and the trimming
    ``region`` of the surface it belongs to (None: untrimmed)."""
    __slots__ = ("patch", "normal", "region", "geo", "hf", "param_tol", "stack")

    def __init__(self, patch, normal, tol, region=None):
        self.patch, self.normal, self.region = patch, tuple(normal), region
        self.geo = PatchGeometry(patch.Pw)
        self.hf = HeightFunction(patch.Pw, normal)
        P = patch.poles
        speed = max(float(np.max(np.linalg.norm(np.diff(P, axis=0), axis=-1))) * P.shape[0],
                    float(np.max(np.linalg.norm(np.diff(P, axis=1), axis=-1))) * P.shape[1], 1e-300)
        self.param_tol = tol / speed
        self.stack = np.concatenate([self.geo.C, self.hf.N[None]], axis=0)  # X, Y, Z, W, N

    def inside(self, st):
        """Whether the patch parameters ``st`` (k, 2) lie in the trimming region."""
        st = np.atleast_2d(st)
        if self.region is None:
            return np.ones(len(st), bool)
        u, v = self.patch.to_parent(st[:, 0], st[:, 1])
        return np.asarray(self.region.contains(u, v), bool).reshape(-1)


def prepare_patches(surface, normal, tol, region=None):
    """The ``PreparedPatch`` list of a ``BSplineSurface`` for the unit ``normal``."""
    return [PreparedPatch(p, normal, tol, region) for p in surface.bezier_patches()]


def check_levels(levels):
    """``levels`` (a number or a list of numbers) as a non-empty list of floats."""
    if levels is None:
        raise InputError("no plane levels given")
    if np.isscalar(levels):
        levels = [levels]
    budget.require_at_most(len(levels), MAX_LEVELS, "plane levels")
    out = [finite(d, "a plane level") for d in levels]
    if not out:
        raise InputError("no plane levels given")
    return out


def default_tolerance(size):
    """The default tolerance for a model whose bounding-box diagonal is ``size``."""
    return precision.model_tolerance(size)


def section_surface(surface, normal, levels, tol=None, method="parametric"):
    """Sections of the kernel ``BSplineSurface`` ``surface`` by ``normal . x = level`` for each
    level (in the given order): a list of ``PlaneSection``."""
    n = unit_normal(normal)
    ds = check_levels(levels)
    poles = np.asarray(surface.poles).reshape(-1, 3)
    size = float(np.linalg.norm(poles.max(axis=0) - poles.min(axis=0)))
    tol = default_tolerance(size) if tol is None else tolerance(tol, size=size)
    return section_patches(prepare_patches(surface, n, tol), n, ds, tol, method)


def section_patches(patches, normal, levels, tol, method="parametric", step=None):
    """Sections of prepared patches (any number of surfaces) by ``normal . x = level``."""
    out = []
    for raw in patch_sections(patches, normal, levels, tol, method, step):
        pieces = []
        for region, polylines in raw.faces:
            pieces.extend(face_pieces(region, polylines, raw.level, tol))
        out.append(finish_section(raw, pieces, tol))
    return out


class RawSection:
    """The untrimmed work of one level: ``faces`` [(region, [(xyz (k, 3), uv (k, 2), chain, u (k,))])]
    (the pieces of each surface: chord samples of their chains, ``uv`` in the surface's
    parameters, ``u`` the chain's parameters; chain and ``u`` None for a bare polyline), ``isolated`` and
    ``singular`` 3-D points (inside their regions), ``messages``, ``stats``."""

    def __init__(self, level, normal):
        self.level, self.normal = level, tuple(normal)
        self.faces, self.isolated, self.singular, self.messages = [], [], [], []
        self.stats = {"patches_hit": 0, "exact_analyses": 0}
        self._by_region = {}

    def add_piece(self, region, xyz, uv, chain=None, u=None):
        key = id(region)
        if key not in self._by_region:
            self._by_region[key] = []
            self.faces.append((region, self._by_region[key]))
        self._by_region[key].append((xyz, uv, chain, u))


def patch_sections(patches, normal, levels, tol, method="parametric", step=None):
    """The :class:`RawSection` of each level (patch work only: no trimming, no joining)."""
    if method not in METHODS:
        raise InputError("unknown section method %r (parametric or implicit)" % (method,))
    if method == "parametric" and len(levels):  # the regular path reads every hit patch's critical values
        lo, hi = min(levels), max(levels)
        critical_data_of([p.hf for p in patches if p.hf.hmin <= hi and p.hf.hmax >= lo])
    out = []
    for c0 in range(0, len(levels), _CHUNK):
        chunk = levels[c0:c0 + _CHUNK]
        for k, raw in enumerate(_section_chunk(patches, normal, chunk, tol, method)):
            out.append(raw)
            if step is not None:
                step(c0 + k + 1)
    return out


def _exact_pieces(patch, d, method):
    if method == "implicit":
        from freecad_cagd.core.implicit.section import section_patch_implicit
        return section_patch_implicit(patch.patch, patch.normal, d, patch.param_tol)
    return exact_section(patch.hf, d, patch.param_tol)


def _section_chunk(patches, n, chunk, tol, method):
    per_plane = [RawSection(d, n) for d in chunk]
    regular, regular_keys, exact = [], [], []
    for k, d in enumerate(chunk):
        for p in patches:
            hf = p.hf
            if d < hf.hmin or d > hf.hmax:
                continue
            per_plane[k].stats["patches_hit"] += 1
            if method == "implicit":
                exact.append((k, p))
                continue
            crit = hf.critical()
            if crit.near(d, precision.CRITICAL_RELATIVE * hf.scale):
                exact.append((k, p))
            else:
                regular.append((p.geo, hf, d, crit.xs, crit.ys))
                regular_keys.append((k, p))
    budget.check("tracing regular sections")
    lines, line_d, owners = [], [], []
    for (k, p), res in zip(regular_keys, regular_sections(regular) if regular else []):
        if res is None:
            exact.append((k, p))
            continue
        for pl in res:
            lines.append(pl)
            line_d.append(chunk[k])
            owners.append((k, p))
    for k, p in exact:
        budget.check("exact section analysis")
        d = chunk[k]
        raw = per_plane[k]
        raw.stats["exact_analyses"] += 1
        pls, iso, sing, msgs = _exact_pieces(p, d, method)
        raw.messages.extend(msgs)
        for pl in pls:
            lines.append(np.asarray(pl, float))
            line_d.append(d)
            owners.append((k, p))
        for st in iso:
            if p.inside(st)[0]:
                raw.isolated.append(p.geo.lift(np.array([st]))[0])
        for st, _branches in sing:
            if p.inside(st)[0]:
                raw.singular.append(p.geo.lift(np.array([st]))[0])
    budget.check("building section chains")
    chains = piece_chains([(d, p.stack, pl) for (_, p), d, pl in zip(owners, line_d, lines)], n, tol)
    sampled = iter(samples_of([c for c in chains if c is not None], TRIM_CHORD * tol))
    for (k, p), d, chain, pl in zip(owners, line_d, chains, lines):
        if chain is None:
            continue
        u, pts, q = next(sampled)
        xyz = lift(pts, d, n)
        if _is_loop(pl):
            true = p.geo.lift(np.asarray(pl, float))  # the tracer's nodes: true points
            # the box first: a big loop costs no point pairs
            if np.ptp(true, axis=0).max() < tol and _diameter(true) < tol:
                if p.inside(pl[0])[0]:
                    per_plane[k].isolated.append(true[0])
                    per_plane[k].messages.append(
                        "a closed loop of diameter %.3g, below the tolerance %.3g, is drawn as the point "
                        "(%.9g, %.9g, %.9g)" % ((_diameter(true), tol) + tuple(true[0])))
                continue
        pu, pv = p.patch.to_parent(q[:, 0], q[:, 1])
        per_plane[k].add_piece(p.region, xyz, np.stack([pu, pv], axis=-1), chain, u)
    return per_plane


def _diameter(xyz):
    """Largest distance between two of the points ``xyz`` (k, 3)."""
    return float(np.max(np.linalg.norm(xyz[:, None] - xyz[None], axis=-1)))


def face_pieces(region, polylines, level, tol):
    """The trimmed pieces (``trim.Piece``) of one surface's ``polylines`` [(xyz, uv, chain, u)]
    (``RawSection.faces``) in ``region`` (None: the whole surface), with their chains cut
    to them."""
    if region is None:
        return [Piece(np.asarray(e[0], float), (None, None), closed=_is_loop(e[0]), chain=e[2]) for e in polylines]
    joined, _ = join_pieces([(np.hstack([e[0], e[1]]), _is_loop(e[0])) for e in polylines],
                            join_tol=precision.join_tolerance(tol))
    crossings = region.crossings(level)
    drop = getattr(region, "drop", None)

    def contains(uv):
        return bool(np.asarray(region.contains(np.array([uv[0]]), np.array([uv[1]]))).reshape(-1)[0])

    out = []
    for comp in joined:
        if comp.params is None:
            continue
        carrier = PolylineCarrier(comp.points, comp.params, closed=comp.kind == "closed")
        pieces = split_carrier(carrier, crossings, contains, tol, drop)
        chain, s = _joined_chain(comp, polylines)
        for piece in pieces:
            piece.chain = None if chain is None else _cut(chain, s, piece.span)
        out.extend(pieces)
    true_cut_ends([p.chain for p in out])
    return out


def _is_loop(xyz):
    """Whether a patch's piece is a closed loop (the exact path's ``close_loops``: its last
    point IS its first), kept closed whatever its size against the join distance."""
    return len(xyz) >= 3 and bool(np.array_equal(xyz[0], xyz[-1]))


def _joined_chain(comp, polylines):
    """(chain, s): the chains of a joined component's parts run in order, and the chain
    parameter of each of its points (None, None when a part has no chain)."""
    if not comp.parts or any(polylines[i][2] is None for i, _ in comp.parts):
        return None, None
    chains, params, offset = [], [], 0.0
    for i, forward in comp.parts:
        c, u = polylines[i][2], np.asarray(polylines[i][3], float)
        b0, b1 = c.breaks[0], c.breaks[-1]
        chains.append(c if forward else c.reversed())
        s = offset + (u - b0 if forward else (b1 - u)[::-1])
        params.append(s if not params else s[1:])
        offset += b1 - b0
    s = np.concatenate(params)
    if len(s) != len(comp.points):
        return None, None
    return concatenate(chains), s


CUT_ROUNDING = 1e-12  # relative parameter length below which a cut-off part is rounding


def _cut(chain, s, span):
    """The part of ``chain`` over the carrier parameters ``span`` (fractional point indices,
    mapped to chain parameters through ``s``; past the end on a closed carrier it wraps)."""
    index = np.arange(len(s), dtype=float)
    period = index[-1]
    ta, tb = span
    # a part shorter than rounding (a cut landing on the seam) would be a span of zero length
    eps = CUT_ROUNDING * max(float(s[-1] - s[0]), 1e-300)
    ua = float(np.interp(ta, index, s))
    if tb <= period:
        ub = float(np.interp(tb, index, s))
        return chain.piece(ua, ub) if ub > ua + eps else None
    ub = float(np.interp(tb - period, index, s))
    parts = [c for c in ((chain.piece(ua, s[-1]) if s[-1] > ua + eps else None),
                         (chain.piece(s[0], ub) if ub > s[0] + eps else None)) if c is not None]
    true_cut_ends(parts)  # before they are joined into one chain, which keeps no cut ends
    return concatenate(parts) if parts else None


def _points_below_tolerance(comps, singular, tol):
    """(components, messages): a curve whose points all lie within ``tol`` of one another (the
    plane touching a face where it ends: pieces of no length between two edge crossings, joined
    into a loop) becomes the isolated point at their mean, with a message, as a patch's loop
    below the tolerance does; at a singular point it is that point already, and is dropped with a
    message. It has no curve to write (OCCT's ``Pump_Nut`` at x = 65.3625: a closed curve of 34
    equal points at a singular point of a torus face made the whole plane fail)."""
    out, msgs = [], []
    for c in comps:
        pts = np.asarray(c.points, float)[:, :3]
        if c.kind == "point" or not len(pts) or np.ptp(pts, axis=0).max() >= tol or _diameter(pts) >= tol:
            out.append(c)
            continue
        p = pts.mean(axis=0)
        what = "a%s curve of extent %.3g, below the tolerance %.3g," % (
            " closed" if c.kind == "closed" else "n open", _diameter(pts), tol)
        if any(np.linalg.norm(np.asarray(q, float) - p) <= precision.join_tolerance(tol) for q in singular):
            msgs.append("%s is dropped at the singular point (%.9g, %.9g, %.9g)" % ((what,) + tuple(p)))
            continue
        out.append(Component("point", p[None, :]))
        msgs.append("%s is drawn as the point (%.9g, %.9g, %.9g)" % ((what,) + tuple(p)))
    return out, msgs


def finish_section(raw, pieces, tol, messages=()):
    """Join trimmed ``pieces`` (``trim.Piece``) and the raw section's points into a
    :class:`PlaneSection` (keys first, distance ``10 tol`` for ends without one)."""
    comps, sing, open_ends = join_tagged([(p.points, p.keys, p.closed) for p in pieces], raw.isolated,
                                         raw.singular, join_tol=precision.join_tolerance(tol),
                                         aliases=[a for p in pieces for a in p.aliases])
    comps, small = _points_below_tolerance(comps, sing, tol)
    attach_chains(comps, [p.chain for p in pieces], raw.level, raw.normal, tol)
    msgs = list(dict.fromkeys(list(raw.messages) + list(messages) + small))
    if not comps and not msgs:
        msgs.append("plane misses the shape")
    return PlaneSection(raw.level, raw.normal, comps, sing, msgs, dict(raw.stats), open_ends)
