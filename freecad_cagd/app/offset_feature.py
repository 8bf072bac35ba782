"""The "CAGD Offset" and "CAGD Offset-surface section" features and their public API.

``make_offset(source, distance, side="both", join="sharp", tol=None, doc=None)``
offsets a sketch (e.g. a "CAGD Section" sketch) or any object with planar curves:

* the source becomes ``(placement, pieces)``: the placement of its plane (the
  sketch's own, or ``sketch_writer.plane_placement`` of the wire's plane found by
  ``Shape.findPlane``) and the smooth pieces of ``core.offsets.pieces`` in that
  plane's 2D coordinates. Each edge is converted exactly to a core B-spline
  (``convert.curve_from_part``; lines, arcs and conics through ``Edge.toNurbs``), its
  poles moved into plane coordinates (a rigid motion of the poles moves a rational
  curve exactly) and cut at its C0 knots (``split_at_corners``), so corners of the
  input are corners of the pieces;
* ``core.offsets.trim.offset_chains`` gives the trimmed offset and
  ``core.offsets.critical.critical_distances`` the critical distances, stored in
  ``CriticalDistances`` (one line per side) and ``FirstCritical`` (per side, the
  distance where the offset stops being a faithful copy; -1 = never);
* the feature owns its sketch on the same plane (``sketch_writer.fill_sketch``:
  lines, arcs and B-splines within the tolerance, Block constraints); its
  ``Shape`` is the same curves in 3D. Changing the source, the distance, the side or
  the join recomputes it (the source is a link).

``make_offset_surface_section(source, normal, offset, distance, tol=None, doc=None)``
does the same for ``core.offsets.surface``: the section by the plane ``n.x = D`` of
the offset of the source's faces at distance ``d`` (the path of a ball tool's centre).

Progress and cancel (``app.progress``): one unit per chain offset (plus trimming and
critical distances), one per face traced for the offset surface; in the GUI the Qt
dialog with Cancel shows it. Cancel raises ``OffsetCancelled`` in ``execute``;
``make_*`` then removes the feature and its sketch and re-raises it (in the GUI the
recorded transaction aborts), so nothing is left half-made.
"""
import math

import numpy as np

import FreeCAD
import Part

from freecad_cagd.core import BSplineCurve
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.offsets.critical import critical_distances
from freecad_cagd.core.offsets.pieces import chain_pieces, piece_from_bspline, split_at_corners
from freecad_cagd.core.offsets.trim import JOINS, SIDES, check_distance, offset_chains

from . import chain_sketch, sketch_writer
from .convert import curve_from_part
from .feature_proxy import FeatureProxy, remove_feature
from .progress import progress_driver
from .view_hooks import attach_view


# ---------------------------------------------------------------- planar sources

def default_tolerance(shape):
    """1e-7 of the shape's bounding-box diagonal (as for the sections)."""
    return 1e-7 * max(shape.BoundBox.DiagonalLength, 1e-9)


def _pieces_of_curve(curve3d, placement, tol, label):
    poles2d = sketch_writer.to_sketch_coords(placement, curve3d.poles)
    rot_base = sketch_writer.from_sketch_coords(placement, poles2d)
    if np.abs(rot_base - curve3d.poles).max() > max(tol, 1e-9):
        raise InputError("the source is not planar: a curve leaves the plane by %.3g"
                         % np.abs(rot_base - curve3d.poles).max())
    c2 = BSplineCurve(curve3d.degree, curve3d.knots, poles2d,
                      curve3d.weights if curve3d.is_rational else None)
    return [piece_from_bspline(c, label) for c in split_at_corners(c2)]


def pieces_of_edges(edges, placement, tol):
    """Pieces (plane coordinates) of Part edges lying in the plane of ``placement``."""
    pieces = []
    for k, edge in enumerate(edges):
        if edge.Length <= 0:
            continue
        pieces.extend(_pieces_of_curve(curve_from_part(edge), placement, tol, k))
    return pieces


def sketch_source(sketch, tol):
    """(placement, pieces) of a sketch's non-construction curves (sketch coordinates)."""
    placement = sketch.getGlobalPlacement() if hasattr(sketch, "getGlobalPlacement") else sketch.Placement
    edges = []
    for i, geo in enumerate(sketch.Geometry):
        if isinstance(geo, Part.Point) or sketch.getConstruction(i):
            continue
        edges.append(geo.toShape())
    if not edges:
        raise InputError("%s is empty: no curves to offset" % sketch.Label)
    # the geometry is in sketch coordinates already: identity placement for the conversion
    return placement, pieces_of_edges(edges, FreeCAD.Placement(), tol)


def shape_source(shape, tol, label="the source"):
    """(placement, pieces) of the edges of a planar shape (its plane from ``findPlane``)."""
    edges = [e for e in shape.Edges if e.Length > 0]
    if not edges:
        raise InputError("%s has no curves to offset" % label)
    plane = shape.findPlane(max(tol, 1e-7)) if hasattr(shape, "findPlane") else None
    if plane is None:
        raise InputError("%s is not planar (or a single straight line): no plane to offset in" % label)
    n = plane.Axis
    p = plane.Position
    placement = sketch_writer.plane_placement((n.x, n.y, n.z), n.x * p.x + n.y * p.y + n.z * p.z)
    return placement, pieces_of_edges(edges, placement, tol)


def object_source(obj, tol=None):
    """(placement, pieces, tol) of a document object: a sketch or anything with planar edges."""
    if obj is None or not hasattr(obj, "Shape"):
        raise InputError("the offset source must be a sketch or an object with planar curves")
    shape = obj.Shape
    if shape.isNull() or not shape.Edges:
        raise InputError("%s is empty: no curves to offset" % obj.Label)
    tol = tol if tol else default_tolerance(shape)
    if obj.TypeId == "Sketcher::SketchObject":
        placement, pieces = sketch_source(obj, tol)
    else:
        placement, pieces = shape_source(shape, tol, obj.Label)
    if not pieces:
        raise InputError("%s has no curves to offset" % obj.Label)
    return placement, pieces, tol


def chains_of(pieces, tol):
    """Chains of pieces meeting within ``10 tol`` (closed ones counter-clockwise)."""
    return chain_pieces(pieces, 10.0 * tol)


def section_pieces(section, tol):
    """(placement, pieces) of one ``PlaneSection``'s curve components: the geometries of their
    chains' branches (``chain_sketch``: lines, arcs, the chains' own B-splines), or for a
    component without chains a curve fitted within ``tol``."""
    placement = sketch_writer.plane_placement(section.normal, section.offset)
    pieces = []
    for k, comp in enumerate(section.components):
        if comp.kind == "point":
            continue
        if getattr(comp, "branches", None):
            geos = [chain_sketch.branch_geometry(b, tol) for b in comp.branches]
        elif len(comp.points) >= 2:
            pts = sketch_writer.to_sketch_coords(placement, comp.points)
            geos = [sketch_writer.fit_curve_2d(pts, tol, closed=comp.kind == "closed")]
        else:
            continue
        pieces.extend(pieces_of_edges([g.toShape() for g in geos], FreeCAD.Placement(), tol))
    return placement, pieces


# ---------------------------------------------------------------- the offset computation

class OffsetCancelled(Exception):
    """The user cancelled an offset computation (nothing is left in the document)."""


def offset_pieces(pieces, distance, side, join, tol, progress=None):
    """(OffsetResult, critical distances) of planar pieces.

    Progress (``app.progress.progress_driver``: ``progress(done, total)`` returning
    False, the GUI's Qt dialog or ``Base.ProgressIndicator``): one unit per chain
    offset, one for the trimming, one for the critical distances; cancel raises
    ``OffsetCancelled``."""
    chains = chains_of(pieces, tol)
    step, stop = progress_driver("CAGD offset", len(chains) + 2, OffsetCancelled, progress,
                                 "offset cancelled by the user: nothing was changed")
    try:
        result = offset_chains(chains, distance, side, join, tol, progress=lambda done, _total: step(done))
        critical = critical_distances(chains, side, tol)
        step(len(chains) + 2)
    finally:
        stop()
    return result, critical


def critical_lines(critical):
    """One readable line per side."""
    def fmt(v):
        return "none" if v is None else "%.9g" % v
    out = []
    for c in critical:
        line = "%s: cusps from d = %s, collisions from d = %s" % (c["side"], fmt(c["cusp"]), fmt(c["collision"]))
        if c["concave_corners"]:
            line += ", %d concave corners (trimmed at any d)" % len(c["concave_corners"])
        out.append(line)
    return out


def preview_critical_distances(source, side="both", tol=None):
    """The critical-distance lines of ``source`` (what the task panel shows before OK)."""
    placement, pieces, tol = object_source(source, tol)
    return critical_lines(critical_distances(chains_of(pieces, tol), side, tol))


def _check_options(distance, side, join, tol):
    d = check_distance(distance)
    if side not in SIDES:
        raise InputError("side must be one of %s, got %r" % (", ".join(SIDES), side))
    if join not in JOINS:
        raise InputError("join must be 'sharp' or 'round', got %r" % (join,))
    if tol is not None:
        try:
            tol = float(tol)
        except (TypeError, ValueError):
            raise InputError("tolerance must be a number, got %r" % (tol,))
        if not (math.isfinite(tol) and tol > 0):
            raise InputError("tolerance must be a finite number > 0, got %r" % (tol,))
    return d, tol


def _place_sketch(sketch, placement):
    if "AttachmentSupport" in sketch.PropertiesList:
        sketch.AttachmentSupport = None
    elif "Support" in sketch.PropertiesList:
        sketch.Support = None
    sketch.MapMode = "Deactivated"
    sketch.Placement = placement


def _shape_of(sketch, indices, placement):
    edges = []
    for i in indices:
        e = sketch.Geometry[i].toShape()
        e.Placement = placement
        edges.append(e)
    return Part.makeCompound(edges) if edges else Part.Compound([])


class _OwnsSketch(FeatureProxy):
    """Shared by both proxies: the owned sketch (created on demand, linked back)."""

    def computing(self, compute, *args):
        """``compute(*args)``, remembering a cancel (``make_*`` re-raises it after removing
        the feature; a recompute marks the feature with it)."""
        self.cancelled = None
        try:
            return compute(*args)
        except OffsetCancelled as exc:
            self.cancelled = exc
            raise

    @staticmethod
    def sketch(obj):
        doc = obj.Document
        sk = doc.getObject(obj.SketchName) if obj.SketchName else None
        if sk is None:
            sk = doc.addObject("Sketcher::SketchObject", "OffsetSketch")
            sk.addProperty("App::PropertyLink", "OffsetFeature", "Offset", "The offset that owns this sketch")
            sk.OffsetFeature = obj
            obj.SketchName = sk.Name
        return sk

    def _write(self, obj, placement, polylines, tol, label):
        sk = self.sketch(obj)
        _place_sketch(sk, placement)
        written = sketch_writer.fill_sketch(sk, polylines, tol=0.5 * tol)  # + sampling tol/4 < tol
        sk.Label = label
        obj.Shape = _shape_of(sk, written["curves"], placement)
        sk.recompute()


class OffsetFeature(_OwnsSketch):
    """Proxy of the "CAGD Offset" ``Part::FeaturePython`` (see the module docstring)."""

    KIND = "CAGDOffset"
    PROPERTIES = (
        ("App::PropertyLink", "Source", "Offset", "Sketch or planar wire to offset"),
        ("App::PropertyFloat", "Distance", "Offset", "Offset distance d > 0"),
        ("App::PropertyEnumeration", "Side", "Offset", "left, right or both (closed curves: left = inside)"),
        ("App::PropertyEnumeration", "Join", "Offset", "Joins at corners of the input: sharp or round"),
        ("App::PropertyFloat", "Tolerance", "Offset", "Tolerance (0: 1e-7 of the source size)"),
        ("App::PropertyString", "SketchName", "Output", "The sketch owned by this offset"),
        ("App::PropertyStringList", "CriticalDistances", "Output", "Per side: where cusps and collisions begin"),
        ("App::PropertyFloatList", "FirstCritical", "Output",
         "Per side (as listed): smallest critical distance, -1 = none"),
        ("App::PropertyStringList", "Report", "Output", "Curves, corners and messages"),
    )
    READ_ONLY = ("SketchName", "CriticalDistances", "FirstCritical", "Report")

    def __init__(self, obj):
        super().__init__(obj)
        obj.Side = list(SIDES)
        obj.Join = list(JOINS)

    def execute(self, obj):
        d, tol = _check_options(obj.Distance, obj.Side, obj.Join, obj.Tolerance or None)
        placement, pieces, tol = object_source(obj.Source, tol)
        result, critical = self.computing(offset_pieces, pieces, d, obj.Side, obj.Join, tol)
        obj.CriticalDistances = critical_lines(critical)
        obj.FirstCritical = [c["first"] if c["first"] is not None else -1.0 for c in critical]
        report = ["d = %.9g, side %s, join %s: %d curves (%d closed), %d corners"
                  % (d, obj.Side, obj.Join, len(result.chains), sum(c.closed for c in result.chains),
                     len(result.corners()))] + result.messages
        obj.Report = report
        self._write(obj, placement, result.polylines(), tol, "Offset d=%.6g" % d)
        FreeCAD.Console.PrintMessage("CAGD Offset %s:\n  %s\n" % (obj.Label, "\n  ".join(report)))


def _finish(doc, obj, what):
    """Recompute; on any failure remove what was made and raise ``InputError`` (or
    ``OffsetCancelled`` when the user cancelled)."""
    try:
        doc.recompute()
        cancelled = getattr(obj.Proxy, "cancelled", None)
        if cancelled is not None:
            raise cancelled
        if not obj.isValid():
            raise InputError("%s failed: %s" % (what, " ".join(obj.getStatusString().split())))
    except Exception:
        remove_feature(obj)
        raise
    return obj


def make_offset(source, distance, side="both", join="sharp", tol=None, doc=None):
    """Create a "CAGD Offset" of ``source`` (a sketch or an object with planar curves).

    ``distance`` > 0; ``side`` "left", "right" or "both" (for closed curves left is
    the inside); ``join`` "sharp" or "round" at corners of the input; ``tol`` None =
    1e-7 of the source size. Bad input raises ``InputError`` and leaves the document
    unchanged. Returns the feature (its sketch: ``doc.getObject(feature.SketchName)``)."""
    d, tol = _check_options(distance, side, join, tol)
    object_source(source, tol)  # validates: planar, not empty
    doc = doc or source.Document
    obj = doc.addObject("Part::FeaturePython", "CAGDOffset")
    try:
        OffsetFeature(obj)
        attach_view(obj, "CAGD_Offset")  # GUI: icon, the sketch as its tree child
        obj.Label = "CAGD Offset"
        obj.Source = source
        obj.Distance = d
        obj.Side = side
        obj.Join = join
        obj.Tolerance = tol or 0.0
    except Exception:
        remove_feature(obj)
        raise
    return _finish(doc, obj, "offset")


# ---------------------------------------------------------------- offset-surface sections

SURFACE_SIDES = ("front", "back")


class SurfaceComponent:
    """One curve of an offset-surface section: ``kind`` ("closed"/"open"), ``points`` (k, 3),
    ``length``, ``corners`` (points where trimmed parts meet)."""

    def __init__(self, chain):
        self.kind = "closed" if chain.closed else "open"
        self.points = chain.points()
        self.length = chain.length()
        self.corners = [np.asarray(c, float) for c in chain.corners]
        self.parts = chain.parts


class SurfaceSection:
    """The section ``n.x = offset`` of the offset at ``distance`` of faces: ``components``,
    ``messages``, ``focal`` (per face: smallest radius of curvature on that side, None = never)."""

    def __init__(self, normal, offset, distance, side, components, messages, focal):
        self.normal, self.offset, self.distance, self.side = normal, offset, distance, side
        self.components, self.messages, self.focal = components, messages, focal


def _unit(normal):
    try:
        n = np.array([float(c) for c in normal], dtype=float)
    except (TypeError, ValueError):
        raise InputError("the normal must be three numbers, got %r" % (normal,))
    if n.shape != (3,) or not np.all(np.isfinite(n)) or np.linalg.norm(n) == 0:
        raise InputError("the plane normal must be three finite numbers, not all zero")
    return n / np.linalg.norm(n)


def offset_surface_section(faces, normal, offset, distance, tol=None, side="front", progress=None):
    """``SurfaceSection`` of the offset of Part ``faces`` (the ball-centre path), see core.offsets.surface.

    Progress: one unit per face traced (``app.progress.progress_driver``); cancel raises
    ``OffsetCancelled``."""
    from freecad_cagd.core.offsets.surface import (focal_distance, offset_sheets, trace_sheets,
                                                  trimmed_section_of_offset)
    from .convert import face_data
    d = check_distance(distance)
    n = _unit(normal)
    try:
        offset = float(offset)
    except (TypeError, ValueError):
        raise InputError("the plane offset must be a number, got %r" % (offset,))
    if not math.isfinite(offset):
        raise InputError("the plane offset must be finite")
    if side not in SURFACE_SIDES:
        raise InputError("side must be 'front' or 'back', got %r" % (side,))
    faces = list(faces)
    if not faces:
        raise InputError("no faces to offset")
    shell = Part.makeCompound(faces)
    tol = tol or default_tolerance(shell)
    lines, focal = [], []
    step, stop = progress_driver("CAGD offset-surface section", len(faces), OffsetCancelled, progress,
                                 "offset-surface section cancelled by the user: nothing was changed")
    try:
        for k, face in enumerate(faces):
            s = 1 if side == "front" else -1
            if face.Orientation == "Reversed":
                s = -s
            surf = face_data(face).surface
            lines.extend(trace_sheets(offset_sheets(surf, d, s), n, offset, tol))
            focal.append(focal_distance(surf, s))
            step(k + 1)
    finally:
        stop()
    placement = sketch_writer.plane_placement(n, offset)
    origin = np.array(placement.Base)
    e1 = np.array(placement.Rotation.multVec(FreeCAD.Vector(1, 0, 0)))
    e2 = np.array(placement.Rotation.multVec(FreeCAD.Vector(0, 1, 0)))

    def distance_to_surface(points):
        return np.array([shell.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0] for p in points])
    chains, messages = trimmed_section_of_offset(lines, d, tol, distance_to_surface, (origin, e1, e2))
    comps = [SurfaceComponent(ch) for ch in chains]
    return SurfaceSection(tuple(n), offset, d, side, comps, messages, focal)


def preview_focal_distances(source, side="front"):
    """Per face of ``source``, the smallest radius of curvature on ``side`` (lines for the panel)."""
    from freecad_cagd.core.offsets.surface import focal_distance
    from .convert import face_data
    from .section_feature import resolve_source, source_faces
    lines = []
    for k, face in enumerate(source_faces(resolve_source(source))):
        s = 1 if side == "front" else -1
        if face.Orientation == "Reversed":
            s = -s
        f = focal_distance(face_data(face).surface, s)
        lines.append("face %d: cusps from d = %s" % (k + 1, "none" if f is None else "%.9g" % f))
    return lines


class OffsetSurfaceSectionFeature(_OwnsSketch):
    """Proxy of the "CAGD Offset-surface section" ``Part::FeaturePython``."""

    KIND = "CAGDOffsetSurfaceSection"
    PROPERTIES = (
        ("App::PropertyLinkSubList", "Source", "Offset", "Faces (or whole shapes) of the surface"),
        ("App::PropertyVector", "Normal", "Offset", "Plane normal n (plane n.x = Offset)"),
        ("App::PropertyFloat", "Offset", "Offset", "Plane offset"),
        ("App::PropertyFloat", "Distance", "Offset", "Ball radius d > 0"),
        ("App::PropertyEnumeration", "Side", "Offset", "front (along the face normals) or back"),
        ("App::PropertyFloat", "Tolerance", "Offset", "Tolerance (0: 1e-7 of the source size)"),
        ("App::PropertyString", "SketchName", "Output", "The sketch owned by this feature"),
        ("App::PropertyStringList", "CriticalDistances", "Output",
         "Per face: smallest radius of curvature on that side (the offset surface gets cusps)"),
        ("App::PropertyStringList", "Report", "Output", "Curves and messages"),
    )
    READ_ONLY = ("SketchName", "CriticalDistances", "Report")

    def __init__(self, obj):
        super().__init__(obj)
        obj.Side = list(SURFACE_SIDES)

    def execute(self, obj):
        from .section_feature import source_faces
        faces = source_faces([(o, [s for s in subs if s]) for o, subs in obj.Source])
        n = obj.Normal
        sec = self.computing(offset_surface_section, faces, (n.x, n.y, n.z), obj.Offset, obj.Distance,
                             obj.Tolerance or None, obj.Side)
        tol = obj.Tolerance or default_tolerance(Part.makeCompound(faces))
        placement = sketch_writer.plane_placement(sec.normal, sec.offset)
        polylines = []
        for c in sec.components:
            for pts, _kind in c.parts:
                polylines.append((sketch_writer.to_sketch_coords(placement, pts),
                                  c.kind == "closed" and len(c.parts) == 1))
        obj.CriticalDistances = ["face %d: cusps from d = %s" % (k + 1, "none" if f is None else "%.9g" % f)
                                 for k, f in enumerate(sec.focal)]
        obj.Report = ["d = %.9g on the plane n.x = %.9g: %d curves (%d closed)"
                      % (sec.distance, sec.offset, len(sec.components),
                         sum(c.kind == "closed" for c in sec.components))] + sec.messages
        self._write(obj, placement, polylines, tol, "Offset-surface section d=%.6g" % sec.distance)


def make_offset_surface_section(source_faces_or_shape, normal, offset, distance, tol=None, side="front",
                                doc=None):
    """Create a "CAGD Offset-surface section": the section by ``normal . x = offset`` of the
    offset at ``distance`` of the source faces (object, (object, "FaceN") or a list of those).
    Bad input raises ``InputError`` and leaves the document unchanged."""
    from .section_feature import resolve_source, source_faces
    links = resolve_source(source_faces_or_shape)
    faces = source_faces(links)
    d, tol = _check_options(distance, "both", "sharp", tol)
    n = _unit(normal)
    if side not in SURFACE_SIDES:
        raise InputError("side must be 'front' or 'back', got %r" % (side,))
    try:
        offset = float(offset)
    except (TypeError, ValueError):
        raise InputError("the plane offset must be a number, got %r" % (offset,))
    if not math.isfinite(offset):
        raise InputError("the plane offset must be finite")
    del faces
    doc = doc or links[0][0].Document
    obj = doc.addObject("Part::FeaturePython", "CAGDOffsetSurfaceSection")
    try:
        OffsetSurfaceSectionFeature(obj)
        attach_view(obj, "CAGD_OffsetSurfaceSection")
        obj.Label = "CAGD Offset-surface section"
        obj.Source = [(o, list(subs)) if subs else o for o, subs in links]
        obj.Normal = FreeCAD.Vector(*n)
        obj.Offset = offset
        obj.Distance = d
        obj.Side = side
        obj.Tolerance = tol or 0.0
    except Exception:
        remove_feature(obj)
        raise
    return _finish(doc, obj, "offset-surface section")
