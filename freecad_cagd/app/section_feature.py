"""The "CAGD Section" feature: parametric plane sections written as Sketcher sketches.

``make_section(source, normal, levels | start/step/count | plane, tol, method)``
creates a ``Part::FeaturePython`` whose proxy is :class:`SectionFeature`:

* ``Source`` (``App::PropertyLinkSubList``): the objects (whole shapes) or faces;
* the planes ``n.x = level`` (``section_planes.plane_family``): ``Normal``,
  ``LevelMode`` (``List`` of ``Levels`` or ``Range`` = ``Start``, ``Start + Step``,
  ... ``Count`` planes; the property editor shows only the fields of the mode),
  ``PlaneReference`` (a datum plane, an ``App::Plane`` or a planar face: then the
  normal is the plane's and the levels are distances from it); ``Tolerance`` (0 =
  automatic, 1e-7 of the model size), ``Method`` (``parametric`` or ``implicit``);
* it owns one ``Sketcher::SketchObject`` per plane (``ownership.owned_sketches``:
  each sketch links back through its ``SectionFeature`` property, so it is
  recomputed after the feature, and holds its plane's index), placed with
  ``sketch_writer.plane_placement`` (sketch normal = plane normal) and filled with
  ``sketch_writer.fill_sketch``: fitted B-splines (lines and arcs where they are),
  isolated and singular points as sketch points, Block constraints on all of it;
* outputs: ``PlaneNormal`` (the unit normal of the planes used, the reference's when
  there is one; ``execute`` never writes an input), ``Shape`` (compound of the section
  wires, polygons through the dense points, and vertices for isolated points) and
  ``Report`` (one line per plane: curves, closed loops, isolated points, singular
  points, messages; also printed to the report view).

Labels (``labels``): the feature ``Sections x = -380 mm ... 0 mm, 10 levels (Sample
die)``, each sketch ``Section sketch x = -380 mm (Sample die)``; ``Start``, ``Step`` and
``Tolerance`` carry units (mm), ``Levels`` are mm.

Changing the source, levels, plane or tolerance recomputes it (sketches are added
or removed to match the number of planes); the proxy state is a small dict so saved
documents restore. Documents saved before the plane position was called *level*
(``Offsets``/``OffsetMode``, sketch names in ``SketchNames``) migrate when opened.
"""
import FreeCAD
import Part

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.sections.join import certified_counts
from freecad_cagd.core.validate import tolerance, unit_normal
from freecad_cagd.core.budget import accepts_timeout

from . import chain_sketch, labels, sketch_writer
from .feature_proxy import FeatureProxy, finish, remove_feature, rename_property
from .ownership import adopt_named_sketches, new_sketch, owned_sketches, renumber
from .section_compute import compute_sections, default_tolerance
from .section_planes import check_levels, old_keyword, plane_family, plane_of, range_levels
from .sources import link_faces, link_value, resolve_source, source_faces
from .labels import relabel
from .translate import tip
from .view_hooks import attach_view, style_sketch

MODES = ["List", "Range"]
METHODS = ["parametric", "implicit"]
RANGE_FIELDS = ("Start", "Step", "Count")
BACK_LINK = "SectionFeature"


class SectionFeature(FeatureProxy):
    """Proxy of the "CAGD Section" ``Part::FeaturePython`` (see the module docstring)."""

    KIND = "CAGDSection"

    PROPERTIES = (
        ("App::PropertyLinkSubList", "Source", "Section", tip("Faces (or whole shapes) to section")),
        ("App::PropertyVector", "Normal", "Section", tip("Plane normal n (planes n.x = level)")),
        ("App::PropertyEnumeration", "LevelMode", "Section", tip("List of levels or Start/Step/Count")),
        ("App::PropertyFloatList", "Levels", "Section", tip("Plane levels d in mm of the planes n.x = d (List mode)")),
        ("App::PropertyDistance", "Start", "Section", tip("First level (Range mode)")),
        ("App::PropertyDistance", "Step", "Section", tip("Level step (Range mode)")),
        ("App::PropertyInteger", "Count", "Section", tip("Number of planes (Range mode)")),
        ("App::PropertyLinkSub", "PlaneReference", "Section",
         tip("Datum plane or planar face: gives the normal; levels are distances from it")),
        ("App::PropertyLength", "Tolerance", "Section", tip("Tolerance (0: 1e-7 of the model size)")),
        ("App::PropertyEnumeration", "Method", "Section", tip("Per-patch section method")),
        ("App::PropertyBool", "Certify", "Section",
         tip("Bound each span's distance to the true curve (Bernstein bounds; slower) and write the "
             "bounded spans into the sketches as they are (more poles than the compact forms): the report "
             "counts the spans certified within the tolerance")),
        ("App::PropertyVector", "PlaneNormal", "Output",
         tip("Unit normal of the planes used (the reference's if set)")),
        ("App::PropertyStringList", "Report", "Output",
         tip("Per plane: curves, closed loops, isolated points, singular points")),
    )
    ENUMS = {"LevelMode": MODES, "Method": METHODS}
    READ_ONLY = ("PlaneNormal", "Report")

    def __init__(self, obj):
        super().__init__(obj)
        show_mode_fields(obj)

    def onChanged(self, obj, prop):
        if prop in ("LevelMode", "PlaneReference") and "Restore" not in obj.State:
            show_mode_fields(obj)

    def migrate(self, obj):
        # saved before the plane position was called level, and before sketches were linked only
        rename_property(obj, "OffsetMode", "LevelMode")
        rename_property(obj, "Offsets", "Levels")
        adopt_named_sketches(obj, BACK_LINK)
        show_mode_fields(obj)

    @staticmethod
    def planes(obj):
        """(normal, levels) of the feature's current properties (``section_planes.plane_family``)."""
        ref = obj.PlaneReference
        reference = (ref[0], ref[1][0] if ref[1] else "") if ref is not None and ref[0] is not None else None
        n = obj.Normal
        if obj.LevelMode == "Range":
            return plane_family((n.x, n.y, n.z), None, obj.Start.Value, obj.Step.Value, obj.Count, reference)
        return plane_family((n.x, n.y, n.z), obj.Levels, reference=reference)

    def execute(self, obj):
        faces = link_faces(obj.Source)
        normal, levels = self.planes(obj)
        tol = obj.Tolerance.Value or None
        sections = compute_sections(faces, normal, levels, tol=tol, method=obj.Method, certify=obj.Certify)
        obj.PlaneNormal = FreeCAD.Vector(*sections[0].normal)
        tol_used = tol if tol is not None else default_tolerance(faces)
        self.computed = (sections, tol_used)  # for offsets of the sketches (not saved)
        chain_sketch.prepare(sections, tol_used)  # every plane's written forms in one batch
        sketches, created = self._sketches(obj, len(sections))
        report, shapes = [], []
        source = [link[0] for link in obj.Source]
        relabel(obj, labels.with_source("Section%s %s" % ("s" if len(levels) > 1 else "",
                                                           labels.levels(sections[0].normal, levels)), source))
        for sec, sketch in zip(sections, sketches):
            geometries = _write_sketch(sketch, sec, tol_used)
            relabel(sketch, labels.with_source("Section sketch " + labels.plane(sec.normal, sec.level), source))
            shapes.extend(section_shapes(sec, geometries))
            report.append(report_line(sec))
        for sk in created:  # created during this recompute: not in its schedule
            sk.recompute()
        obj.Report = report
        obj.Shape = Part.makeCompound(shapes) if shapes else Part.Compound([])
        FreeCAD.Console.PrintMessage("CAGD Section %s:\n  %s\n" % (obj.Label, "\n  ".join(report)))

    @staticmethod
    def _sketches(obj, count):
        """The owned sketches, created or removed to be ``count`` (and the new ones)."""
        sketches = owned_sketches(obj)
        created = [new_sketch(obj, "SectionSketch", BACK_LINK, k) for k in range(len(sketches), count)]
        for sk in created:
            style_sketch(sk, "SectionColor")
        sketches += created
        while len(sketches) > count:
            obj.Document.removeObject(sketches.pop().Name)
        renumber(sketches)
        return sketches, created


def show_mode_fields(obj):
    """Editor modes of the level fields: Start/Step/Count only in Range mode, Levels only in List
    mode; Normal read-only while a plane reference gives the normal."""
    if "LevelMode" not in obj.PropertiesList:
        return
    if "PlaneReference" in obj.PropertiesList:
        ref = obj.PlaneReference
        obj.setEditorMode("Normal", 1 if ref is not None and ref[0] is not None else 0)
    in_range = obj.LevelMode == "Range"
    for name in RANGE_FIELDS:
        if name in obj.PropertiesList:
            obj.setEditorMode(name, 0 if in_range else 2)
    if "Levels" in obj.PropertiesList:
        obj.setEditorMode("Levels", 2 if in_range else 0)


def report_line(section):
    """One line of the report for a plane section."""
    s = section.summary()
    line = ("level = %.9g: %d curves (%d closed), %d isolated points, %d singular points"
            % (section.level, s["curves"], s["closed"], s["isolated_points"], s["singular_points"]))
    checks = [c.chain.check for c in section.components if c.chain is not None and c.chain.check]
    counts = certified_counts(checks)
    if counts:
        line += (", %d of %d spans of its curves certified within the tolerance (a bound over each whole span; "
                 "the sketch holds these spans)" % counts)
    if checks and not (counts and counts[0] == counts[1]):
        line += (", %scurves checked against the true curve at %d points per span (largest error %.2g; "
                 "sampled, not certified)" % ("the other " if counts else "",
                                             max(c.get("points_per_span", 0) for c in checks),
                                             max(c.get("max_error", 0.0) for c in checks)))
    if section.messages:
        line += " [%s]" % "; ".join(section.messages)
    return line


def section_shapes(section, geometries=()):
    """Part shapes of a plane section: the sketch ``geometries`` placed on the plane,
    polygon wires of the components they do not cover (``geometries`` None for those),
    and vertices."""
    out = []
    placement = sketch_writer.plane_placement(section.normal, section.level)
    for c, geos in zip(section.components, list(geometries) + [None] * len(section.components)):
        if geos:
            out.extend(sketch_writer.placed_edges(geos, placement))
        elif c.kind == "point":
            out.append(Part.Vertex(FreeCAD.Vector(*c.points[0])))
        elif len(c.points) >= 2:
            out.append(Part.makePolygon([FreeCAD.Vector(*p) for p in c.points]))
    for p in section.singular_points:
        out.append(Part.Vertex(FreeCAD.Vector(*p)))
    return out


def _write_sketch(sketch, section, tol):
    placement = sketch_writer.plane_placement(section.normal, section.level)
    sketch_writer.place_sketch(sketch, placement)
    polylines, points = [], []
    per_component = [chain_sketch.component_geometries(c, tol) for c in section.components]
    for c, geos in zip(section.components, per_component):
        if c.kind == "point":
            points.append(tuple(sketch_writer.to_sketch_coords(placement, c.points)[0]))
        elif geos is None:
            polylines.append((sketch_writer.to_sketch_coords(placement, c.points), c.kind == "closed"))
    for p in section.singular_points:
        points.append(tuple(sketch_writer.to_sketch_coords(placement, [p])[0]))
    sketch_writer.fill_sketch(sketch, polylines, points=points, tol=tol,
                              geometries=[g for geos in per_component if geos for g in geos])
    return per_component


def section_of_sketch(sketch):
    """``(PlaneSection, tolerance)`` that a CAGD Section wrote into ``sketch``, or None for any
    other sketch: the feature's last result (kept in memory by its proxy) or, after a reopen,
    that plane computed again with the feature's source, tolerance and method."""
    feature = getattr(sketch, BACK_LINK, None)
    proxy = getattr(feature, "Proxy", None)
    if not isinstance(proxy, SectionFeature) or "OwnerIndex" not in sketch.PropertiesList:
        return None
    index = sketch.OwnerIndex
    computed = getattr(proxy, "computed", None)
    if computed is None or index >= len(computed[0]):
        normal, levels = proxy.planes(feature)
        if index >= len(levels):
            return None
        tol = feature.Tolerance.Value or None
        faces = link_faces(feature.Source)
        (section,) = compute_sections(faces, normal, [levels[index]], tol=tol, method=feature.Method,
                                      certify=getattr(feature, "Certify", False))
        return section, tol if tol is not None else default_tolerance(faces)
    return computed[0][index], computed[1]


# ---------------------------------------------------------------- public API
@accepts_timeout
def make_section(source, normal=(0, 0, 1), levels=None, start=None, step=None, count=None,
                 plane=None, tol=None, method="parametric", doc=None, offsets=None, certify=False):
    """Create a "CAGD Section" of ``source`` by planes ``normal . x = level``; return the feature.

    Planes: ``levels`` (a number or a list; ``offsets`` is its old name, still
    accepted), or ``start``/``step``/``count``; with ``plane`` (datum plane,
    ``App::Plane`` or ``(object, "FaceN")`` planar face) the normal is the plane's and
    levels are distances from it (default 0). ``tol``: None = 1e-7 of the model size.
    ``certify``: bound every curve span's distance to the true curve and write those spans
    into the sketches as they are (``Certify``; the report then counts the spans certified
    within the tolerance). The sketches: ``freecad_cagd.app.owned_sketches(feature)``. Bad input raises
    ``InputError`` and leaves the document unchanged."""
    levels = old_keyword(levels, offsets, "levels", "offsets")
    links = resolve_source(source, doc)
    source_faces(links)  # the source names faces
    if method not in METHODS:
        raise InputError("unknown method %r (parametric or implicit)" % (method,))
    if tol is not None:
        tol = tolerance(tol)
    if start is not None or count is not None:
        if levels is not None:
            raise InputError("give either levels or start/step/count, not both")
        range_levels(start if start is not None else 0.0, step, count if count is not None else 1)
    else:
        if levels is None and plane is None:
            raise InputError("no plane levels given")
        levels = check_levels(levels if levels is not None else [0.0])
    plane_ref = None
    if plane is not None:
        if isinstance(plane, (tuple, list)):
            plane_ref = (plane[0], [plane[1]] if isinstance(plane[1], str) else list(plane[1]))
        else:
            plane_ref = (plane, [])
        n, _ = plane_of((plane_ref[0], plane_ref[1][0] if plane_ref[1] else ""))
    else:
        n = tuple(unit_normal(normal).tolist())
    doc = doc or (links[0][0].Document if links else FreeCAD.ActiveDocument)
    obj = doc.addObject("Part::FeaturePython", "CAGDSection")
    try:
        SectionFeature(obj)
        attach_view(obj, "CAGD_Section")
        obj.Label = "CAGD Section"
        obj.Source = link_value(links)
        obj.Normal = FreeCAD.Vector(*n)
        obj.Method = method
        obj.Tolerance = tol or 0.0
        obj.Certify = bool(certify)
        if levels is None:
            obj.LevelMode = "Range"
            obj.Start = float(start or 0.0)
            obj.Step = float(step or 0.0)
            obj.Count = int(count if count is not None else 1)
        else:
            obj.LevelMode = "List"
            obj.Levels = levels
        if plane_ref is not None:
            obj.PlaneReference = (plane_ref[0], plane_ref[1])
    except Exception:
        remove_feature(obj)
        raise
    return finish(obj, "section")
