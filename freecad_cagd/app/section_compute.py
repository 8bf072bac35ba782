"""Plane sections of the faces of a shape: ``compute_sections(shape, normal, levels, ...)``.

The mathematics is in ``core.sections``; this module is its document side:

* the B-rep's topology (``app.brep``): distinct edges and vertices with their own
  tolerances, free edges, and the plane's crossings with every edge, computed once per
  (edge, level) on the 3-D edge;
* planes, cylinders, cones, spheres and tori go by their exact route
  (``core.sections.analytic``: lines, conics and circles in closed form, the torus's
  quartic in its own parameters), with their trimming loops in their own parameters
  (``convert.FaceLoops``), their pieces as chains checked against the closed forms
  (``core.curves.closed_form``: lines and circles are then recognised exactly by the
  sketch writer); every other face becomes its NURBS surface
  (``convert.face_data``) and goes through the Bézier-patch pipeline
  (``core.sections.surface``);
* a face whose bounding box misses the plane is skipped before any work; a face's
  conversion, loops and per-family data are made once for all the levels;
* every face's untrimmed section is split where the plane crosses the face's edges
  and each piece is classified by one interior point (``core.sections.trim``); edges
  lying in the plane are drawn once, by themselves;
* pieces are joined across faces by the crossings' keys (``core.sections.join.
  join_tagged``): both ends meet at the one point ``plane ∩ edge``, whatever the gap
  the model's tolerance allows. The messages say where the model's tolerance was used
  (a gap larger than ``tol``: the sketch moves the curves' ends to meet there) and which
  free edges leave curves open.

Progress: ``progress(done, total)`` is called per face prepared and per plane
(``total`` = faces + planes); returning ``False`` cancels (``SectionCancelled``).
Without it, ``app.progress.progress_driver`` shows the GUI's Qt dialog with Cancel
(``progress.PROGRESS_FACTORY``) or FreeCAD's ``Base.ProgressIndicator`` (its cancel
also raises ``SectionCancelled``).
"""
import time

import numpy as np

import Part

from freecad_cagd.core import budget
from freecad_cagd.core.curves.certify import certify_components
from freecad_cagd.core.curves.closed_form import closed_form_chains
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.sections import surface as sections
from freecad_cagd.core.geom2d import point_to_polyline
from freecad_cagd.core.sections.trim import Piece, split_carrier
from freecad_cagd.core.validate import tolerance, unit_normal
from freecad_cagd.core.budget import accepts_timeout

from .brep import BRepIndex, EdgeCrossings, box_heights
from .convert import face_data
from .elementary import elementary_face
from .progress import progress_driver


class SectionCancelled(Exception):
    """The user cancelled a section computation."""


def _faces(shape):
    if isinstance(shape, (list, tuple)):
        faces = []
        for s in shape:
            faces.extend(_faces(s))
        return faces
    if not isinstance(shape, Part.Shape) or shape.isNull():
        raise InputError("nothing to section: %r is not a shape" % (shape,))
    if not shape.Faces:
        raise InputError("nothing to section: the shape has no faces")
    return list(shape.Faces)


def _size(faces):
    """The diagonal of the faces' bounding box."""
    box = faces[0].BoundBox
    for f in faces[1:]:
        box.add(f.BoundBox)
    return box.DiagonalLength


def default_tolerance(faces):
    """The default tolerance (``core.sections.surface.default_tolerance``) of the faces' bounding box."""
    return sections.default_tolerance(_size(faces))


class SectionContext:
    """The family's shared data: the B-rep index, the edges' crossings, edges in the plane."""

    def __init__(self, faces, n, tol, shape=None):
        self.index = BRepIndex(faces)
        self.names = self.index.edge_names(shape)
        self.n, self.tol = n, tol
        self.edges = EdgeCrossings(self.index, n, tol)
        self._face_cache = {}

    def face_crossings(self, fi, d):
        """(crossings, in-plane edge indices) of face ``fi``'s edges for level ``d``."""
        key = (fi, d)
        if key not in self._face_cache:
            crossings, flat = [], []
            for k in self.index.face_edges[fi]:
                cs, in_plane = self.edges.at(k, d)
                if in_plane:
                    flat.append(k)
                for c in cs:
                    if not any(c.key == o.key for o in crossings):
                        crossings.append(c)
            self._face_cache[key] = (crossings, flat)
        return self._face_cache[key]

    def dropper(self, fi, d):
        """``drop(point)`` for face ``fi``: the point lies on one of its edges in the plane."""
        flat = self.face_crossings(fi, d)[1]
        if not flat:
            return None
        polylines = [(self.edges.in_plane_polyline(k)[0], max(10 * self.tol, 4 * self.index.edge_tol[k]))
                     for k in flat]
        return lambda p: any(len(pl) >= 2 and point_to_polyline(p[:3], pl[:, :3]) <= r for pl, r in polylines)

    def key_edges(self, key):
        """Edges a crossing key lies on: its edge, or the edges at its vertex."""
        if key is None or key[0] not in ("e", "v"):
            return []
        if key[0] == "e":
            return [key[1]]
        return [k for k, vs in enumerate(self.index.edge_vertices) if key[1] in vs]

    def key_name(self, key):
        return self.names[key[1]] if key[0] == "e" else "a vertex at %s" % (tuple(np.round(self.index.vertices[key[1]], 6)),)

    def key_tolerance(self, key):
        return self.index.edge_tol[key[1]] if key[0] == "e" else self.index.vertex_tol[key[1]]

    def in_plane_pieces(self, d, faces_hit):
        """Edges of the hit faces lying in the plane: one Piece each (keys: its vertices)."""
        out, seen = [], set()
        for fi in faces_hit:
            for k in self.face_crossings(fi, d)[1]:
                if k in seen:
                    continue
                seen.add(k)
                pts, (v0, v1), closed = self.edges.in_plane_polyline(k)
                pts = pts - np.outer(pts @ self.n - d, self.n)       # onto the plane (edge within its tolerance)
                if closed or v0 < 0:
                    out.append(Piece(pts, (None, None), closed=True))
                else:
                    out.append(Piece(pts, (("v", v0), ("v", v1))))
        return out


class FaceRegion:
    """A B-spline face's trimming region for ``core.sections.surface``: FreeCAD's loops
    (``face_data(...).contains``), the B-rep crossings of its edges, and the edges in the
    plane."""

    def __init__(self, data, fi, ctx):
        self.contains, self.surface = data.contains, data.surface
        self.fi, self.ctx = fi, ctx
        self._drop_level, self._drop = None, None

    def crossings(self, level):
        return self.ctx.face_crossings(self.fi, level)[0]

    def drop(self, point):
        return False if self._drop is None else self._drop(point)

    def at_level(self, level):
        self._drop = self.ctx.dropper(self.fi, level)
        return self


def _analytic_pieces(face_rec, fi, ctx, d):
    """Trimmed pieces and isolated points of an elementary face at level ``d``."""
    sec = face_rec.section(ctx.n, d, ctx.tol)
    crossings, _flat = ctx.face_crossings(fi, d)
    drop = ctx.dropper(fi, d)
    pieces, curves = [], []
    for c in sec.carriers:
        c.start_key = None if c.start_key is None else ("f", fi, c.start_key)
        c.end_key = None if c.end_key is None else ("f", fi, c.end_key)
        for piece in split_carrier(c, crossings, face_rec.contains_uv, ctx.tol, drop):
            pieces.append(piece)
            curves.append((c.xyz, piece.span[0], piece.span[1], c.straight, None if c.straight else face_rec.implicit()))
    for piece, chain in zip(pieces, closed_form_chains(curves, ctx.n, d, ctx.tol)):
        piece.chain = chain
    points = [p for p in sec.points if face_rec.contains_point(p, ctx.tol)]
    return pieces, points


def _messages(ctx, pieces, open_ends, tol):
    """Where the model's tolerance closed a gap above ``tol`` (the sketch moves the curves' ends
    there to meet, ``chain_sketch.meet_ends``), and which free edges leave curves open."""
    idx, msgs = ctx.index, []
    used = {}
    for p in pieces:
        for key, gap in p.gaps.items():
            if gap > tol:
                used[key] = max(gap, used.get(key, 0.0))
    if used:
        worst = max(used, key=used.get)
        msgs.append("model tolerance used at %d edge crossing(s): curve ends up to %.3g from the crossing, above "
                    "the tolerance %.3g, are moved to meet there (largest at %s, its tolerance %.3g)"
                    % (len(used), used[worst], tol, ctx.key_name(worst), ctx.key_tolerance(worst)))
    free, other = [], 0
    for key in open_ends:
        edge_ids = ctx.key_edges(key)
        free_here = [k for k in edge_ids if idx.is_free(k)]
        if free_here:
            free.extend(free_here)
        else:
            other += 1
    if free:
        msgs.append("open curves end at free edges: %s" % ", ".join(ctx.names[k] for k in sorted(set(free))))
    if other:
        msgs.append("%d curve end(s) not on a free edge (the plane touches the surface there, or a gap the model's "
                    "tolerance does not cover)" % other)
    return msgs


@accepts_timeout
def compute_sections(shape, normal, levels=None, tol=None, progress=None, method="parametric", offsets=None,
                     certify=False):
    """Sections of ``shape``'s faces by the planes ``normal . x = level`` for each level.

    Returns a list of ``core.sections.surface.PlaneSection``, one per level (in the
    given order); ``offsets=`` is the former name of ``levels``. ``certify``: every curve
    span's distance to the true curve bounded too (``core.curves.certify.certify_components``:
    the branches' and the component chains' ``check``; the sketches then write the branches
    as they are; one more progress step per plane). ``InputError`` for bad input;
    ``SectionCancelled`` when cancelled."""
    if method not in sections.METHODS:
        raise InputError("unknown section method %r (parametric or implicit)" % (method,))
    n = unit_normal(normal)
    ds = sections.check_levels(levels if levels is not None else offsets)
    faces = _faces(shape)
    tol = default_tolerance(faces) if tol is None else tolerance(tol, size=_size(faces))
    started = time.perf_counter()
    done = len(faces) + len(ds)
    step, stop = progress_driver("CAGD sections", done + (len(ds) if certify else 0), SectionCancelled, progress,
                                 "section computation cancelled")
    try:
        result = _compute(faces, n, ds, tol, method, step, shape if isinstance(shape, Part.Shape) else None)
        for k, section in enumerate(result if certify else ()):  # one progress step per plane
            budget.check("certifying the curves")
            certify_components(section.components)
            step(done + k + 1)
    finally:
        stop()
    for s in result:
        s.stats["seconds_total"] = time.perf_counter() - started
    return result


def _compute(faces, n, ds, tol, method, step, shape):
    ctx = SectionContext(faces, n, tol, shape)
    ctx.edges.prefetch(ds)
    ranges = [box_heights(f.BoundBox, n) for f in faces]
    lo, hi = min(ds) - tol, max(ds) + tol
    patches, elementary, regions = [], {}, []
    for fi, f in enumerate(faces):
        budget.check("preparing faces")
        if ranges[fi][1] >= lo and ranges[fi][0] <= hi:
            rec = elementary_face(f) if method == "parametric" else None
            if rec is not None:
                elementary[fi] = rec
            else:
                region = FaceRegion(face_data(f), fi, ctx)
                regions.append(region)
                patches.extend(sections.prepare_patches(region.surface, n, tol, region))
        step(fi + 1)
    raws = sections.patch_sections(patches, n, ds, tol, method) if patches else [sections.RawSection(d, n) for d in ds]
    out = []
    for k, (d, raw) in enumerate(zip(ds, raws)):
        budget.check("trimming and joining sections")
        hit = [fi for fi in range(len(faces)) if ranges[fi][0] - tol <= d <= ranges[fi][1] + tol]
        pieces = []
        for region, polylines in raw.faces:
            pieces.extend(sections.face_pieces(region.at_level(d), polylines, d, tol))
        for fi in hit:
            if fi in elementary:
                fp, pts = _analytic_pieces(elementary[fi], fi, ctx, d)
                pieces.extend(fp)
                raw.isolated.extend(pts)
        pieces.extend(ctx.in_plane_pieces(d, hit))
        raw.stats["faces_hit"] = len(hit)
        section = sections.finish_section(raw, pieces, tol)
        section.messages.extend(_messages(ctx, pieces, section.open_ends, tol))
        if section.components and "plane misses the shape" in section.messages:
            section.messages.remove("plane misses the shape")
        out.append(section)
        step(len(faces) + k + 1)
    return out

