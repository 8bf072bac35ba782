"""The "CAGD Offset-surface section" feature: the path of a ball tool's centre on a plane.

``make_offset_surface_section(source, normal, level, distance, tol=None, side="front",
doc=None)`` (``offset=`` is the old name of ``level``, still accepted) creates a
``Part::FeaturePython`` whose proxy is :class:`OffsetSurfaceSectionFeature`: the
section by the plane ``n.x = level`` of the offset at ``distance`` of the source's
faces (``core.offsets.surface``), which is not the 2D offset of the section. A trimmed
face contributes the ball centres over its own region only (its loops from
``convert.face_data``); the distances that trim the offset are OpenCASCADE's to the
faces (:class:`FaceDistance`).

* inputs: ``Source`` (faces or whole shapes), ``Normal``, ``Level``, ``Distance``
  (the ball radius), ``Side`` (``front``: along the face normals, or ``back``),
  ``Tolerance``;
* outputs: its owned sketch on the plane (``offset_base.OneSketchFeature``), ``Shape``,
  ``CriticalDistances`` (per face, the smallest radius of curvature on that side:
  beyond it the offset surface has cusps) and ``Report``.

Progress: one unit per face traced (``app.progress.progress_driver``); cancel raises
``OffsetCancelled`` and ``make_offset_surface_section`` leaves nothing behind.
Labels: ``Ball-centre z = 40 mm, r = 5 mm front (SOURCE)``, its sketch ``Ball-centre
sketch ...`` (``labels``). Documents saved when the plane position was the property ``Offset`` migrate to
``Level`` when opened.
"""
import math

import numpy as np

import FreeCAD
import Part

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.offsets.trim import check_distance
from freecad_cagd.core.validate import finite, unit_normal
from freecad_cagd.core.budget import accepts_timeout

from . import labels, sketch_writer
from .convert import face_data
from .feature_proxy import finish, remove_feature, rename_property
from .offset_base import OffsetCancelled, OneSketchFeature, check_tolerance
from .progress import progress_driver
from .section_planes import old_keyword
from .sources import default_tolerance, link_faces, link_value, resolve_source, source_faces
from .translate import tip
from .view_hooks import attach_view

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
    """The section ``n.x = level`` of the offset at ``distance`` of faces: ``components``,
    ``messages``, ``focal`` (per face: smallest radius of curvature on that side, None = never)."""

    def __init__(self, normal, level, distance, side, components, messages, focal):
        self.normal, self.level, self.distance, self.side = normal, level, distance, side
        self.components, self.messages, self.focal = components, messages, focal


def check_plane(normal, level, side):
    """(unit normal as an array, level) of the arguments; ``InputError`` for bad ones."""
    n = unit_normal(normal)
    level = finite(level, "the plane level")
    if side not in SURFACE_SIDES:
        raise InputError("side must be 'front' or 'back', got %r" % (side,))
    return n, level


def _face_sign(face, side):
    """+1 when the offset goes along ``face``'s own surface normal, else -1."""
    s = 1 if side == "front" else -1
    return -s if face.Orientation == "Reversed" else s


def focal_lines(focal):
    """One line per face: where the offset surface starts to have cusps."""
    return ["face %d: cusps from d = %s" % (k + 1, "none" if f is None else "%.9g" % f)
            for k, f in enumerate(focal)]


class FaceDistance:
    """Distances of 3-D points to Part ``faces``, OpenCASCADE's ``distToShape`` face by face:
    for each point the faces are visited in the order of the distance to their bounding
    boxes, which bounds the distance to the face from below, and the visit stops at the first
    box farther than the nearest face found (the same minimum as ``distToShape`` of all the
    faces at once, which measures every face: on a 126-face model about 5 ms a point, where a
    point near a few faces takes a few face distances)."""

    def __init__(self, faces):
        self.faces = list(faces)
        boxes = [f.BoundBox for f in self.faces]
        self.lo = np.array([[b.XMin, b.YMin, b.ZMin] for b in boxes])
        self.hi = np.array([[b.XMax, b.YMax, b.ZMax] for b in boxes])

    def __call__(self, points):
        out = []
        for p in np.asarray(points, float).reshape(-1, 3):
            gap = np.hypot.reduce(np.maximum(np.maximum(self.lo - p, p - self.hi), 0.0), axis=1)
            vertex, best = Part.Vertex(FreeCAD.Vector(*p)), math.inf
            for k in np.argsort(gap, kind="stable"):
                if gap[k] >= best:
                    break
                best = min(best, self.faces[k].distToShape(vertex)[0])
            out.append(best)
        return np.array(out)


def offset_surface_section(faces, normal, level, distance, tol=None, side="front", progress=None):
    """``SurfaceSection`` of the offset of Part ``faces`` (the ball-centre path), see core.offsets.surface.

    Progress: one unit per face traced (``app.progress.progress_driver``); cancel raises
    ``OffsetCancelled``."""
    from freecad_cagd.core.offsets.surface import (focal_distance, offset_sheets, trace_sheets,
                                                  trimmed_section_of_offset)
    d = check_distance(distance)
    n, level = check_plane(normal, level, side)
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
            s = _face_sign(face, side)
            data = face_data(face)
            lines.extend(trace_sheets(offset_sheets(data.surface, d, s), n, level, tol,
                                      contains=None if data.is_natural else data.contains))
            focal.append(focal_distance(data.surface, s))
            step(k + 1)
    finally:
        stop()
    placement = sketch_writer.plane_placement(n, level)
    origin = np.array(placement.Base)
    e1 = np.array(placement.Rotation.multVec(FreeCAD.Vector(1, 0, 0)))
    e2 = np.array(placement.Rotation.multVec(FreeCAD.Vector(0, 1, 0)))

    distance_to_surface = FaceDistance(faces)
    chains, messages = trimmed_section_of_offset(lines, d, tol, distance_to_surface, (origin, e1, e2))
    comps = [SurfaceComponent(ch) for ch in chains]
    return SurfaceSection(tuple(n), level, d, side, comps, messages, focal)


def preview_surface_section(source, normal, level, distance, side="front", tol=None):
    """The ball-centre curves of ``source`` (what the task panel draws before OK): 3-D
    polylines and no points; nothing is added to the document."""
    section = offset_surface_section(source_faces(resolve_source(source)), normal, level, distance, tol, side)
    return [c.points for c in section.components], []


def preview_focal_distances(source, side="front"):
    """Per face of ``source``, the smallest radius of curvature on ``side`` (lines for the panel)."""
    from freecad_cagd.core.offsets.surface import focal_distance
    faces = source_faces(resolve_source(source))
    return focal_lines([focal_distance(face_data(f).surface, _face_sign(f, side)) for f in faces])


class OffsetSurfaceSectionFeature(OneSketchFeature):
    """Proxy of the "CAGD Offset-surface section" ``Part::FeaturePython`` (module docstring)."""

    KIND = "CAGDOffsetSurfaceSection"
    PROPERTIES = (
        ("App::PropertyLinkSubList", "Source", "Offset", tip("Faces (or whole shapes) of the surface")),
        ("App::PropertyVector", "Normal", "Offset", tip("Plane normal n (plane n.x = Level)")),
        ("App::PropertyDistance", "Level", "Offset", tip("Plane level (plane n.x = Level)")),
        ("App::PropertyLength", "Distance", "Offset", tip("Ball radius d > 0")),
        ("App::PropertyEnumeration", "Side", "Offset", tip("front (along the face normals) or back")),
        ("App::PropertyLength", "Tolerance", "Offset", tip("Tolerance (0: 1e-7 of the source size)")),
        ("App::PropertyStringList", "CriticalDistances", "Output",
         tip("Per face: smallest radius of curvature on that side (the offset surface gets cusps)")),
        ("App::PropertyStringList", "Report", "Output", tip("Curves and messages")),
    )
    ENUMS = {"Side": SURFACE_SIDES}
    READ_ONLY = ("CriticalDistances", "Report")

    def migrate(self, obj):
        rename_property(obj, "Offset", "Level")  # saved when the plane position was called offset
        super().migrate(obj)

    def execute(self, obj):
        faces = link_faces(obj.Source)
        n = obj.Normal
        sec = self.computing(offset_surface_section, faces, (n.x, n.y, n.z), obj.Level.Value, obj.Distance.Value,
                             obj.Tolerance.Value or None, obj.Side)
        tol = obj.Tolerance.Value or default_tolerance(Part.makeCompound(faces))
        placement = sketch_writer.plane_placement(sec.normal, sec.level)
        polylines = []
        for c in sec.components:
            for pts, _kind in c.parts:
                polylines.append((sketch_writer.to_sketch_coords(placement, pts),
                                  c.kind == "closed" and len(c.parts) == 1))
        obj.CriticalDistances = focal_lines(sec.focal)
        obj.Report = ["d = %.9g on the plane n.x = %.9g: %d curves (%d closed)"
                      % (sec.distance, sec.level, len(sec.components),
                         sum(c.kind == "closed" for c in sec.components))] + sec.messages
        label = "Ball-centre %s, r = %s %s" % (labels.plane(sec.normal, sec.level), labels.length(sec.distance),
                                               sec.side)
        self.write(obj, placement, polylines, tol, labels.with_source(label, [link[0] for link in obj.Source]))


@accepts_timeout
def make_offset_surface_section(source_faces_or_shape, normal, level=None, distance=None, tol=None,
                                side="front", doc=None, offset=None):
    """Create a "CAGD Offset-surface section": the section by ``normal . x = level`` of the
    offset at ``distance`` of the source faces (object, (object, "FaceN") or a list of those).
    ``offset`` is the old name of ``level``. Bad input raises ``InputError`` and leaves the
    document unchanged."""
    level = old_keyword(level, offset, "level", "offset")
    if level is None:
        raise InputError("no plane level given")
    links = resolve_source(source_faces_or_shape, doc)
    source_faces(links)  # the source names faces
    d = check_distance(distance)
    tol = check_tolerance(tol)
    n, level = check_plane(normal, level, side)
    doc = doc or links[0][0].Document
    obj = doc.addObject("Part::FeaturePython", "CAGDOffsetSurfaceSection")
    try:
        OffsetSurfaceSectionFeature(obj)
        attach_view(obj, "CAGD_OffsetSurfaceSection")
        obj.Label = "CAGD Offset-surface section"
        obj.Source = link_value(links)
        obj.Normal = FreeCAD.Vector(*n)
        obj.Level = level
        obj.Distance = d
        obj.Side = side
        obj.Tolerance = tol or 0.0
    except Exception:
        remove_feature(obj)
        raise
    return finish(obj, "offset-surface section")
