"""The "CAGD Section" feature: parametric plane sections written as Sketcher sketches.

``make_section(source, normal, offsets | start/step/count | plane, tol, method)``
creates a ``Part::FeaturePython`` whose proxy is :class:`SectionFeature`:

* ``Source`` (``App::PropertyLinkSubList``): the objects (whole shapes) or faces;
* ``Normal``, ``OffsetMode`` (``List`` of ``Offsets`` or ``Range`` = ``Start``,
  ``Start + Step``, ... ``Count`` planes), ``PlaneReference`` (a datum plane, an
  ``App::Plane`` or a planar face: then the normal is the plane's and the offsets
  are distances from it), ``Tolerance`` (0 = automatic, 1e-7 of the model size),
  ``Method`` (``parametric`` or ``implicit``);
* it owns one ``Sketcher::SketchObject`` per plane (``Sketches``; each sketch links
  back through its ``SectionFeature`` property, so it is recomputed after the
  feature), placed with ``sketch_writer.plane_placement`` (sketch normal = plane
  normal) and filled with ``sketch_writer.fill_sketch``: fitted B-splines (lines
  and arcs where they are), isolated and singular points as sketch points, Block
  constraints on all of it;
* ``Shape``: compound of the section wires (polygons through the dense points)
  and vertices for isolated points; ``Report``: one line per plane (curves, closed
  loops, isolated points, singular points, messages), also printed to the report
  view.

Changing the source, offsets, plane or tolerance recomputes it (sketches are
added or removed to match the number of planes); the proxy state is a small dict
so saved documents restore.
"""
import math

import FreeCAD
import Part

from freecad_cagd.core.validate import finite
from freecad_cagd.core.errors import InputError

from . import chain_sketch, sketch_writer
from .feature_proxy import FeatureProxy, remove_feature
from .section_compute import compute_sections
from .view_hooks import attach_view

MODES = ["List", "Range"]
METHODS = ["parametric", "implicit"]


# ---------------------------------------------------------------- input resolution
def resolve_source(source):
    """``source`` as [(object, [subnames])]; ``InputError`` unless it names faces.

    Accepted: an object with a Shape, ``(object, "FaceN")``, ``(object, [subnames])``,
    or a list of those (GUI selections give that form)."""
    if source is None:
        raise InputError("no faces selected: select faces or a shape to section")
    items = source if isinstance(source, list) else [source]
    if isinstance(source, tuple) and len(source) == 2 and isinstance(source[1], (str, list, tuple)) \
            and hasattr(source[0], "TypeId"):
        items = [source]
    out = []
    for item in items:
        if isinstance(item, tuple):
            obj, subs = item
            subs = [subs] if isinstance(subs, str) else list(subs)
        else:
            obj, subs = item, []
        if not hasattr(obj, "Shape") or not hasattr(obj, "TypeId"):
            raise InputError("%r is not a document object with a shape" % (obj,))
        shape = obj.Shape
        if shape.isNull() or not shape.Faces:
            raise InputError("%s has no faces to section" % obj.Label)
        for sub in subs:
            if not sub.startswith("Face"):
                raise InputError("%s.%s is not a face: select faces (or the whole object)" % (obj.Label, sub))
            try:
                shape.getElement(sub)
            except Exception:
                raise InputError("%s has no %s" % (obj.Label, sub))
        out.append((obj, subs))
    if not out:
        raise InputError("no faces selected: select faces or a shape to section")
    return out


def source_faces(links):
    """The Part faces named by [(object, [subnames])] (all faces when no subnames)."""
    faces = []
    for obj, subs in links:
        shape = obj.Shape
        if subs:
            faces.extend(shape.getElement(s) for s in subs)
        else:
            faces.extend(shape.Faces)
    if not faces:
        raise InputError("nothing to section: the source has no faces")
    return faces


def plane_of(reference):
    """(unit normal, offset) of a datum/origin plane or planar face ``reference``.

    ``reference``: an object (``App::Plane``, ``PartDesign::Plane``, a one-face planar
    shape) or ``(object, "FaceN")``."""
    if isinstance(reference, (tuple, list)):
        obj, sub = reference[0], reference[1]
        if isinstance(sub, (list, tuple)):
            sub = sub[0] if sub else ""
    else:
        obj, sub = reference, ""
    face = None
    if sub:
        if not sub.startswith("Face"):
            raise InputError("%s.%s is not a face: the plane must be a datum plane or a planar face"
                             % (getattr(obj, "Label", obj), sub))
        face = obj.Shape.getElement(sub)
    elif hasattr(obj, "Shape") and not obj.Shape.isNull() and len(obj.Shape.Faces) == 1:
        face = obj.Shape.Faces[0]
    if face is not None:
        surf = face.Surface
        if not isinstance(surf, Part.Plane):
            plane = face.findPlane() if hasattr(face, "findPlane") else None
            if plane is None:
                raise InputError("%s is not planar" % (sub or getattr(obj, "Label", "the face")))
            surf = plane
        n, p = surf.Axis, surf.Position
    elif hasattr(obj, "Placement") and obj.TypeId in ("App::Plane",):
        pl = obj.getGlobalPlacement() if hasattr(obj, "getGlobalPlacement") else obj.Placement
        n, p = pl.Rotation.multVec(FreeCAD.Vector(0, 0, 1)), pl.Base
    else:
        raise InputError("%s is neither a datum plane nor a planar face" % getattr(obj, "Label", obj))
    n = n.normalize() if hasattr(n, "normalize") else n
    return (n.x, n.y, n.z), n.x * p.x + n.y * p.y + n.z * p.z


def range_offsets(start, step, count):
    """``start + k * step`` for k < count (count >= 1)."""
    start = finite(start, "start")
    step = finite(step if step is not None else 0.0, "step")
    try:
        count = int(count)
    except (TypeError, ValueError):
        raise InputError("count must be a whole number, got %r" % (count,))
    if count < 1:
        raise InputError("count must be at least 1, got %d" % count)
    if count > 1 and step == 0.0:
        raise InputError("step must not be 0 for several planes")
    return [start + k * step for k in range(count)]


# ---------------------------------------------------------------- the proxy
class SectionFeature(FeatureProxy):
    """Proxy of the "CAGD Section" ``Part::FeaturePython`` (see the module docstring)."""

    KIND = "CAGDSection"

    PROPERTIES = (
        ("App::PropertyLinkSubList", "Source", "Section", "Faces (or whole shapes) to section"),
        ("App::PropertyVector", "Normal", "Section", "Plane normal n (planes n.x = d)"),
        ("App::PropertyEnumeration", "OffsetMode", "Section", "List of offsets or Start/Step/Count"),
        ("App::PropertyFloatList", "Offsets", "Section", "Plane offsets d (List mode)"),
        ("App::PropertyFloat", "Start", "Section", "First offset (Range mode)"),
        ("App::PropertyFloat", "Step", "Section", "Offset step (Range mode)"),
        ("App::PropertyInteger", "Count", "Section", "Number of planes (Range mode)"),
        ("App::PropertyLinkSub", "PlaneReference", "Section",
         "Datum plane or planar face: gives the normal; offsets are distances from it"),
        ("App::PropertyFloat", "Tolerance", "Section", "Tolerance (0: 1e-7 of the model size)"),
        ("App::PropertyEnumeration", "Method", "Section", "Per-patch section method"),
        ("App::PropertyStringList", "SketchNames", "Output", "The sketches owned by this section"),
        ("App::PropertyStringList", "Report", "Output",
         "Per plane: curves, closed loops, isolated points, singular points"),
    )
    READ_ONLY = ("Report",)
    HIDDEN = ("SketchNames",)

    def __init__(self, obj):
        super().__init__(obj)
        obj.OffsetMode = MODES
        obj.Method = METHODS

    def planes(self, obj):
        """(normal, offsets) of the feature's current properties."""
        if obj.OffsetMode == "Range":
            offsets = range_offsets(obj.Start, obj.Step, obj.Count)
        else:
            offsets = [finite(d, "offset") for d in obj.Offsets]
            if not offsets:
                raise InputError("no plane offsets given")
        if obj.PlaneReference is not None and obj.PlaneReference[0] is not None:
            ref_obj, subs = obj.PlaneReference
            normal, base = plane_of((ref_obj, subs[0] if subs else ""))
            return normal, [base + d for d in offsets]
        n = obj.Normal
        return (n.x, n.y, n.z), offsets

    def execute(self, obj):
        links = [(o, [sub for sub in subs if sub]) for o, subs in obj.Source]
        faces = source_faces(links)
        normal, offsets = self.planes(obj)
        tol = obj.Tolerance if obj.Tolerance > 0 else None
        sections = compute_sections(faces, normal, offsets, tol=tol, method=obj.Method)
        if obj.PlaneReference is not None and obj.PlaneReference[0] is not None:
            obj.Normal = FreeCAD.Vector(*normal)
        tol_used = tol if tol is not None else _default_tol(faces)
        sketches, created = self._sketches(obj, len(sections))
        report, shapes = [], []
        for sec, sketch in zip(sections, sketches):
            shapes.extend(section_shapes(sec, _write_sketch(sketch, sec, tol_used)))
            report.append(report_line(sec))
        for sk in created:  # created during this recompute: not in its schedule
            sk.recompute()
        obj.Report = report
        obj.Shape = Part.makeCompound(shapes) if shapes else Part.Compound([])
        FreeCAD.Console.PrintMessage("CAGD Section %s:\n  %s\n" % (obj.Label, "\n  ".join(report)))

    def _sketches(self, obj, count):
        """The owned sketches, created or removed to be ``count`` (new ones recomputed)."""
        doc = obj.Document
        names = [nm for nm in obj.SketchNames if doc.getObject(nm) is not None]
        created = []
        while len(names) < count:
            sk = doc.addObject("Sketcher::SketchObject", "SectionSketch")
            sk.addProperty("App::PropertyLink", "SectionFeature", "Section", "The section that owns this sketch")
            sk.SectionFeature = obj
            names.append(sk.Name)
            created.append(sk)
        while len(names) > count:
            doc.removeObject(names.pop())
        obj.SketchNames = names
        return [doc.getObject(nm) for nm in names], created


def _default_tol(faces):
    from .section_compute import default_tolerance
    return default_tolerance(faces)


def report_line(section):
    """One line of the report for a plane section."""
    s = section.summary()
    line = ("d = %.9g: %d curves (%d closed), %d isolated points, %d singular points"
            % (section.offset, s["curves"], s["closed"], s["isolated_points"], s["singular_points"]))
    if section.messages:
        line += " [%s]" % "; ".join(section.messages)
    return line


def section_shapes(section, geometries=None):
    """Part shapes of a plane section: its curves (the sketch ``geometries`` placed on the
    plane when given, else polygon wires) and vertices."""
    out = []
    if geometries is not None:
        placement = sketch_writer.plane_placement(section.normal, section.offset)
        for g in geometries:
            edge = g.toShape()
            edge.Placement = placement
            out.append(edge)
    for c in section.components:
        if geometries is not None and c.kind != "point":
            continue
        if c.kind == "point":
            out.append(Part.Vertex(FreeCAD.Vector(*c.points[0])))
        elif len(c.points) >= 2:
            out.append(Part.makePolygon([FreeCAD.Vector(*p) for p in c.points]))
    for p in section.singular_points:
        out.append(Part.Vertex(FreeCAD.Vector(*p)))
    return out


def _write_sketch(sketch, section, tol):
    placement = sketch_writer.plane_placement(section.normal, section.offset)
    if "AttachmentSupport" in sketch.PropertiesList:
        sketch.AttachmentSupport = None
    elif "Support" in sketch.PropertiesList:
        sketch.Support = None
    sketch.MapMode = "Deactivated"
    sketch.Placement = placement
    polylines, points = [], []
    geometries = chain_sketch.component_geometries(section.components, tol) \
        if chain_sketch.chained(section.components) else None
    for c in section.components:
        if c.kind == "point":
            points.append(tuple(sketch_writer.to_sketch_coords(placement, c.points)[:1][0]))
        elif geometries is None:
            polylines.append((sketch_writer.to_sketch_coords(placement, c.points), c.kind == "closed"))
    for p in section.singular_points:
        points.append(tuple(sketch_writer.to_sketch_coords(placement, [p])[0]))
    sketch_writer.fill_sketch(sketch, polylines, points=points, tol=tol, geometries=geometries or ())
    sketch.Label = "Section d=%.6g" % section.offset
    return geometries


# ---------------------------------------------------------------- public API
def make_section(source, normal=(0, 0, 1), offsets=None, start=None, step=None, count=None,
                 plane=None, tol=None, method="parametric", doc=None):
    """Create a "CAGD Section" of ``source`` by planes ``normal . x = d``; return the feature.

    Planes: ``offsets`` (a number or a list), or ``start``/``step``/``count``; with
    ``plane`` (datum plane, ``App::Plane`` or ``(object, "FaceN")`` planar face) the
    normal is the plane's and offsets are distances from it (default 0). ``tol``:
    None = 1e-7 of the model size. Bad input raises ``InputError`` and leaves the
    document unchanged."""
    links = resolve_source(source)
    faces = source_faces(links)
    if method not in METHODS:
        raise InputError("unknown method %r (parametric or implicit)" % (method,))
    if tol is not None:
        tol = finite(tol, "tolerance")
        if tol <= 0:
            raise InputError("the tolerance must be > 0, got %g" % tol)
    if start is not None or count is not None:
        if offsets is not None:
            raise InputError("give either offsets or start/step/count, not both")
        range_offsets(start if start is not None else 0.0, step, count if count is not None else 1)
        mode = "Range"
    else:
        if offsets is None:
            if plane is None:
                raise InputError("no plane offsets given")
            offsets = [0.0]
        offsets = [offsets] if isinstance(offsets, (int, float)) else list(offsets)
        offsets = [finite(d, "offset") for d in offsets]
        if not offsets:
            raise InputError("no plane offsets given")
        mode = "List"
    plane_ref = None
    if plane is not None:
        if isinstance(plane, (tuple, list)):
            plane_ref = (plane[0], [plane[1]] if isinstance(plane[1], str) else list(plane[1]))
        else:
            plane_ref = (plane, [])
        n, _ = plane_of((plane_ref[0], plane_ref[1][0] if plane_ref[1] else ""))
    else:
        try:
            n = tuple(finite(c, "normal component") for c in normal)
        except TypeError:
            raise InputError("the normal must be three numbers, got %r" % (normal,))
        if len(n) != 3:
            raise InputError("the normal must be three numbers, got %r" % (normal,))
        if math.sqrt(sum(c * c for c in n)) == 0.0:
            raise InputError("the plane normal must not be the zero vector")
    del faces
    doc = doc or (links[0][0].Document if links else FreeCAD.ActiveDocument)
    obj = doc.addObject("Part::FeaturePython", "CAGDSection")
    try:
        SectionFeature(obj)
        attach_view(obj, "CAGD_Section")
        obj.Label = "CAGD Section"
        obj.Source = [(o, list(subs)) if subs else o for o, subs in links]
        obj.Normal = FreeCAD.Vector(*n)
        obj.Method = method
        obj.Tolerance = tol or 0.0
        if mode == "Range":
            obj.OffsetMode = "Range"
            obj.Start = float(start or 0.0)
            obj.Step = float(step or 0.0)
            obj.Count = int(count if count is not None else 1)
        else:
            obj.OffsetMode = "List"
            obj.Offsets = offsets
        if plane_ref is not None:
            obj.PlaneReference = (plane_ref[0], plane_ref[1])
        doc.recompute()
        if not obj.isValid():
            raise InputError("section failed: %s" % " ".join(obj.getStatusString().split()))
    except Exception:
        remove_feature(obj)
        raise
    return obj
