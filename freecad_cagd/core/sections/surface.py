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
  path doubts, go through the exact path (``sections.patch.exact_section``, the
  curve topology of the notes' section 4) or, with ``method="implicit"``,
  through ``implicit.section``;
* the pieces are densified to the tolerance, clipped to the patch's trimming
  region (if any) and joined across patches into wires (``sections.join``).

A *region* is an object with ``contains(u, v) -> bool array`` (parameters of
the surface the patch came from) and ``snap(point, normal, level, tol) -> point``
(moves a cut point onto the region's boundary curve and the plane); ``None``
means the whole parameter rectangle.

The work is bounded by the ambient ``core.budget`` (deadline and cancel), and
``step(k)`` is called after each level ``k`` (1-based) for progress.
"""
import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.curves.section_chains import attach_chains, piece_chains
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.sections.height import HeightFunction
from freecad_cagd.core.sections.join import clip_to_region, join_pieces
from freecad_cagd.core.sections.patch import PatchGeometry, densify, exact_section, project_group, regular_sections
from freecad_cagd.core.validate import finite, tolerance, unit_normal

METHODS = ("parametric", "implicit")
MODEL_TOLERANCE = 1e-7  # default tolerance, relative to the model's size
_CHUNK = 10  # levels per batch (progress granularity)


class PlaneSection:
    """The section by one plane ``normal . x = level``.

    ``components``: [Component] (``kind`` closed/open/point, ``points`` (k, 3),
    ``length``); ``singular_points`` [(x, y, z)]; ``messages`` [str]; ``stats`` dict
    (patches hit, exact analyses)."""

    def __init__(self, level, normal, components, singular_points, messages, stats):
        self.level, self.normal = level, tuple(normal)
        self.components, self.singular_points = components, singular_points
        self.messages, self.stats = messages, stats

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
    out = [finite(d, "a plane level") for d in levels]
    if not out:
        raise InputError("no plane levels given")
    return out


def default_tolerance(size):
    """The default tolerance for a model whose bounding-box diagonal is ``size``."""
    return MODEL_TOLERANCE * max(size, 1e-9)


def section_surface(surface, normal, levels, tol=None, method="parametric"):
    """Sections of the kernel ``BSplineSurface`` ``surface`` by ``normal . x = level`` for each
    level (in the given order): a list of ``PlaneSection``."""
    n = unit_normal(normal)
    ds = check_levels(levels)
    if tol is None:
        poles = np.asarray(surface.poles).reshape(-1, 3)
        tol = default_tolerance(float(np.linalg.norm(poles.max(axis=0) - poles.min(axis=0))))
    tol = tolerance(tol)
    return section_patches(prepare_patches(surface, n, tol), n, ds, tol, method)


def section_patches(patches, normal, levels, tol, method="parametric", step=None):
    """Sections of prepared patches (any number of surfaces) by ``normal . x = level``."""
    if method not in METHODS:
        raise InputError("unknown section method %r (parametric or implicit)" % (method,))
    sections = []
    for c0 in range(0, len(levels), _CHUNK):
        chunk = levels[c0:c0 + _CHUNK]
        for k, section in enumerate(_section_chunk(patches, normal, chunk, tol, method)):
            sections.append(section)
            if step is not None:
                step(c0 + k + 1)
    return sections


def _exact_pieces(patch, d, method):
    if method == "implicit":
        from freecad_cagd.core.implicit.section import section_patch_implicit
        return section_patch_implicit(patch.patch, patch.normal, d, patch.param_tol)
    return exact_section(patch.hf, d, patch.param_tol)


def _section_chunk(patches, n, chunk, tol, method):
    per_plane = [{"pieces": [], "isolated": [], "singular": [], "messages": [], "hit": 0, "exact": 0}
                 for _ in chunk]
    regular, regular_keys, exact = [], [], []
    for k, d in enumerate(chunk):
        for p in patches:
            hf = p.hf
            if d < hf.hmin or d > hf.hmax:
                continue
            per_plane[k]["hit"] += 1
            if method == "implicit":
                exact.append((k, p))
                continue
            crit = hf.critical()
            if crit.near(d, 1e-8 * hf.scale):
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
        per_plane[k]["exact"] += 1
        pls, iso, sing, msgs = _exact_pieces(p, d, method)
        per_plane[k]["messages"].extend(msgs)
        for pl in pls:
            lines.append(np.asarray(pl, float))
            line_d.append(d)
            owners.append((k, p))
        for st in iso:
            if p.inside(st)[0]:
                per_plane[k]["isolated"].append(p.geo.lift(np.array([st]))[0])
        for st, _branches in sing:
            if p.inside(st)[0]:
                per_plane[k]["singular"].append(p.geo.lift(np.array([st]))[0])
    entries, planes, ends = [], [], []  # untrimmed pieces from the tracer's nodes; trimmed ones densified and cut
    cut = [i for i, (_, p) in enumerate(owners) if p.region is not None]
    for i, (k, p) in enumerate(owners):
        if p.region is None:
            entries.append((chunk[k], p.stack, lines[i]))
            planes.append(k)
            ends.append(None)
    dense = densify([lines[i] for i in cut], [id(owners[i][1]) for i in cut], [line_d[i] for i in cut],
                    {id(owners[i][1]): owners[i][1].stack for i in cut}, tol)
    for i, (uv, xyz) in zip(cut, dense):
        k, p = owners[i]
        for piece_uv, pts in _trim(p, chunk[k], uv, xyz, n, tol):
            entries.append((chunk[k], p.stack, piece_uv))
            planes.append(k)
            ends.append((pts[0], pts[-1]))
    chains, polylines = piece_chains(entries, n, tol, ends)
    for k, chain, poly in zip(planes, chains, polylines):
        per_plane[k]["pieces"].append((poly, False, chain))
    out = []
    for k, d in enumerate(chunk):
        info = per_plane[k]
        comps, sing = join_pieces(info["pieces"], info["isolated"], info["singular"],
                                  join_tol=max(10 * tol, 1e-12))
        attach_chains(comps, tol, d, n)
        msgs = list(dict.fromkeys(info["messages"]))
        if not comps and not msgs:
            msgs.append("plane misses the shape")
        out.append(PlaneSection(d, tuple(n), comps, sing, msgs,
                                {"patches_hit": info["hit"], "exact_analyses": info["exact"]}))
    return out


def _trim(patch, d, uv, xyz, normal, tol):
    """Parts of one densified piece inside the patch's trimming region: list of (uv, xyz) arrays."""
    if patch.region is None:
        return [(uv, xyz)]

    def refine(a, b):
        for _ in range(40):
            m = project_group(patch.stack, np.array([d]), (0.5 * (a + b))[None], iterations=2)[0]
            if patch.inside(m[None])[0]:
                a = m
            else:
                b = m
            if np.linalg.norm(b - a) < 1e-13:
                break
        return a

    out = []
    for piece, start_cut, end_cut in clip_to_region(uv, patch.inside, refine):
        pts = patch.geo.lift(piece)
        if start_cut:
            pts[0] = patch.region.snap(pts[0], normal, d, tol)
        if end_cut:
            pts[-1] = patch.region.snap(pts[-1], normal, d, tol)
        out.append((piece, pts))
    return out
