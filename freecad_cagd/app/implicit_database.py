"""The "CAGD Implicit database" document object (``make_implicit_database``).

A FeaturePython object linked to source faces (``Source``, a link-sub list, or
``SourceShape`` for a shape that is not in the document). On recompute it
splits each face (after ``toNurbs``) into its Bezier patches and builds the
database of ``core.implicit.database`` (generic specialisation filtered by
evaluation, or direct implicitization), stored as JSON text in ``Entries`` (so
it survives save and reopen) with one ``Report`` line per patch. Because the
object depends on its source, FreeCAD recomputes it when those faces change.
``export_json`` / ``import_json`` move the entries to and from files.
"""
import json
import os

import FreeCAD
import Part

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.implicit import database as db
from freecad_cagd.core.budget import accepts_timeout

from . import labels
from .feature_proxy import FeatureProxy
from .files import write_text
from .sources import link_value, resolve_source
from .progress import progress_driver
from .view_hooks import attach_view

TYPE_NAME = "CAGD Implicit database"


def patches_of_face(face):
    """The Bezier patches of a face's NURBS surface; ``InputError`` when it cannot be converted."""
    from freecad_cagd.app.convert import face_data
    try:
        data = face_data(face)
    except InputError:
        raise
    except Exception as exc:
        raise InputError("the face cannot be converted to a B-spline surface: %s" % exc)
    return data.surface.bezier_patches()


def _faces_of_source(obj):
    faces = []
    for linked, subs in obj.Source:
        shape = linked.Shape
        names = [s for s in subs if s.startswith("Face")] or ["Face%d" % (i + 1) for i in range(len(shape.Faces))]
        faces.extend((linked.Name + "." + n, shape.getElement(n)) for n in names)
    if not faces and not obj.SourceShape.isNull():
        faces = [("Face%d" % (i + 1), f) for i, f in enumerate(obj.SourceShape.Faces)]
    return faces


def report_lines(entries):
    """One line per patch: patch, type, implicit degree, method, path (why), time, error (mean / max)."""
    lines = []
    for e in entries:
        lines.append("%s patch %s | %s | degree %d | %s | %s (%s) | %.2f ms | error mean %.3g max %.3g" % (
            getattr(e, "face", ""), tuple(e.index), e.type, e.degree, e.method, e.path, e.path_reason,
            1e3 * e.seconds, e.error_mean, e.error_max))
    return lines


class ImplicitDatabase(FeatureProxy):
    """Proxy of the "CAGD Implicit database" object."""

    KIND = "ImplicitDatabase"
    PROPERTIES = tuple((kind, name, "Implicit database", tip) for kind, name, tip in (
        ("App::PropertyLinkSubList", "Source", "Faces implicitized (their patches)"),
        ("Part::PropertyPartShape", "SourceShape", "Shape used when no Source link is given"),
        ("App::PropertyString", "Entries", "The database as JSON (per patch: H, inversion, error)"),
        ("App::PropertyStringList", "Report", "patch | type | degree | method | path | time | error"),
        ("App::PropertyInteger", "PatchCount", "Number of patches"),
        ("App::PropertyFloat", "MeanError", "Mean of the per-patch mean normalised |H|"),
        ("App::PropertyFloat", "MaxError", "Max normalised |H| over all sample points"),
        ("App::PropertyString", "CacheDir", "Folder of the cached generic equations")))
    READ_ONLY = ("Entries", "Report", "PatchCount", "MeanError", "MaxError")

    def execute(self, obj):
        faces = _faces_of_source(obj)
        if not faces:
            if obj.Entries:
                return  # imported database without a source: keep its entries
            raise InputError("the implicit database has no source faces")
        items = []
        for label, face in faces:
            items.extend((label, p) for p in patches_of_face(face))
        step, stop = progress_driver("CAGD implicit database", len(items), InterruptedError,
                                     message="implicit database cancelled")
        try:
            entries = db.build_database(items, cache_dir=obj.CacheDir or None,
                                        progress=lambda done, _total: step(done))
        finally:
            stop()
        self.store(obj, entries)

    @staticmethod
    def store(obj, entries):
        obj.Entries = db.database_to_json(entries)
        obj.Report = report_lines(entries)
        obj.PatchCount = len(entries)
        obj.MeanError = sum(e.error_mean for e in entries) / len(entries) if entries else 0.0
        obj.MaxError = max((e.error_max for e in entries), default=0.0)


def entries_of(obj):
    """The ``PatchEntry`` list stored in a database object."""
    return db.database_from_json(obj.Entries) if obj.Entries else []


def _source_links(faces_or_shape, doc):
    """(links for Source, shape for SourceShape) from the accepted inputs: what
    ``sources.resolve_source`` takes, Part faces, or a Part shape."""
    if isinstance(faces_or_shape, Part.Shape):
        if faces_or_shape.isNull() or not faces_or_shape.Faces:
            raise InputError("the shape has no faces")
        return [], faces_or_shape
    items = faces_or_shape if isinstance(faces_or_shape, list) else [faces_or_shape]
    if items and all(isinstance(i, Part.Face) for i in items):
        return [], Part.makeCompound(items)
    return resolve_source(faces_or_shape, doc), None


@accepts_timeout
def make_implicit_database(faces_or_shape, doc=None, name="ImplicitDatabase", cache_dir=None):
    """Create and compute a "CAGD Implicit database" object for the faces.

    ``faces_or_shape``: a document object, a list of objects or ``(object, "FaceN")``
    pairs, Part faces, or a Part shape. Nothing is left in the document when it fails.
    """
    links, shape = _source_links(faces_or_shape, doc)
    doc = doc or (links[0][0].Document if links else None) or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    obj = doc.addObject("App::FeaturePython", name)
    try:
        ImplicitDatabase(obj)
        attach_view(obj, "CAGD_Implicitize")
        obj.Label = name if name != "ImplicitDatabase" else labels.with_source(
            "Implicit database", [link[0] for link in links] or ["a shape"])
        if cache_dir:
            obj.CacheDir = cache_dir
        if links:
            obj.Source = link_value(links)
        else:
            obj.SourceShape = shape
        obj.Proxy.execute(obj)
        obj.purgeTouched()
    except Exception:
        doc.removeObject(obj.Name)
        raise
    return obj


def export_json(obj, path):
    """Write the object's entries to ``path`` (JSON, atomically: ``app.files.write_text``)."""
    return write_text(path, json.dumps(json.loads(obj.Entries), indent=1), "database file")


def import_json(path, doc=None, name="ImplicitDatabase"):
    """A database object holding the entries of a JSON file (no source link)."""
    if not os.path.isfile(path):
        raise InputError("%s: no such file" % path)
    with open(path) as fh:
        entries = db.database_from_json(fh.read())
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    obj = doc.addObject("App::FeaturePython", name)
    ImplicitDatabase(obj)
    ImplicitDatabase.store(obj, entries)
    obj.purgeTouched()
    return obj
