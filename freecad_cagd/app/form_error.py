"""The "CAGD Form error" feature: best rigid fit of measured points to faces, deviations, colours.

``make_form_error(source_faces, points, correspondence=None, tol_band=None, method="auto",
robust=None, trim=0.1, constraint=None, max_iterations=100, doc=None)`` creates a
``Points::FeaturePython`` whose proxy is :class:`FormErrorFeature`:

* inputs: ``Source`` (faces or whole shapes, a link-sub list), the measured points
  ``Measured`` (read once from a point file, a ``Points`` object, a shape's
  vertices or a list; ``PointSource`` keeps a link to an object, re-read on
  recompute; ``PointFile`` records the file they came from), optional
  ``Theoretical`` points (point ``i`` measured at theoretical point ``i``:
  ``correspondence``), ``Method`` (auto, icp, svd, notes), ``Robust`` (none,
  huber, trimmed) and ``Trim``, ``Constraint`` (free, translation, plane-xy,
  plane-yz, plane-zx, fix:rx,ry,...), ``Band`` (tolerance band, 0 = none);
* the fit (``core.fit.form_error``): ``Motion``, a ``Placement`` that maps the
  measured points onto the model (apply it to the cloud; its inverse moves the
  model onto the cloud), ``Iterations``, ``Converged``, ``MethodUsed``;
* the deviations: ``Deviations`` (signed normal distance per point after the
  fit), ``FaceNames`` (the face of each foot point), ``FootPoints``, statistics
  ``Minimum``, ``Maximum``, ``Mean``, ``RMS``, ``FormError`` (``max |d|``),
  ``InsideBand``/``OutsideBand`` and ``Report`` lines (with the colour legend);
* its own ``Points``: the measured points after the fit, coloured per point by
  ``Color`` (blue ``-ColourScale`` .. green 0 .. red ``+ColourScale``; the scale is
  the band, or the form error without one), shown in the GUI in the "Color"
  display mode.

Progress and cancel (``app.progress``): one unit per fit iteration; Cancel raises
``FormErrorCancelled`` and ``make_form_error`` leaves nothing in the document.
"""
import numpy as np

import FreeCAD
import Points

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.fit.deviation import colour_scale, deviation_colours
from freecad_cagd.core.fit.form_error import FaceModel, form_error
from freecad_cagd.core.fit.pointfile import read_points
from freecad_cagd.core.fit.rigid import check_corresponding, check_point_set
from freecad_cagd.core.fit.robust import KINDS
from freecad_cagd.core.budget import accepts_timeout

from .convert import face_data
from . import labels
from .feature_proxy import FeatureProxy, finish, remove_feature
from .labels import relabel
from .progress import progress_driver
from .sources import resolve_source
from .view_hooks import attach_view

TYPE_NAME = "CAGD Form error"
METHODS = ["auto", "icp", "svd", "notes"]
ROBUST = ["none"] + list(KINDS)


class FormErrorCancelled(Exception):
    """The user cancelled a form-error fit (nothing is left in the document)."""


# ---------------------------------------------------------------- inputs
def points_of(source, what="the measured points"):
    """``(points (N, 3), description)`` of a point file path, a ``Points`` object, a document
    object or ``Part.Shape`` (its vertices), or a list of points / ``FreeCAD.Vector``."""
    if isinstance(source, str):
        return np.array(read_points(source)), source
    if hasattr(source, "TypeId") and hasattr(source, "Points") and hasattr(source.Points, "Points"):
        return np.array([tuple(v) for v in source.Points.Points], dtype=float), source.Label
    shape = getattr(source, "Shape", source)
    if hasattr(shape, "Vertexes") and hasattr(shape, "isNull"):
        if shape.isNull() or not shape.Vertexes:
            raise InputError("%s: the shape has no vertices" % what)
        return np.array([tuple(v.Point) for v in shape.Vertexes], dtype=float), getattr(source, "Label", "a shape")
    try:
        return np.array([tuple(p) for p in source], dtype=float).reshape(-1, 3), "a list of points"
    except (TypeError, ValueError):
        raise InputError("%s must be a point file, a Points object, a shape or a list of (x, y, z)" % what)


def face_models(links):
    """``FaceModel`` of each face named by ``[(object, [subnames])]`` (all faces without names)."""
    models = []
    for obj, subs in links:
        names = [s for s in subs if s] or ["Face%d" % (i + 1) for i in range(len(obj.Shape.Faces))]
        for name in names:
            face = obj.Shape.getElement(name)
            try:
                surface = face_data(face).surface
            except InputError:
                raise
            except Exception as exc:
                raise InputError("%s.%s cannot be converted to a B-spline surface: %s" % (obj.Label, name, exc))
            models.append(FaceModel(surface, "%s.%s" % (obj.Name, name),
                                    -1.0 if face.Orientation == "Reversed" else 1.0))
    return models


def motion_placement(motion):
    """The ``FreeCAD.Placement`` of a core ``RigidMotion``."""
    return FreeCAD.Placement(FreeCAD.Matrix(*motion.matrix().ravel().tolist()))


def report_lines(report, scale):
    """Readable lines: method, convergence, statistics, band, colour legend, messages."""
    fit, st = report.fit, report.statistics
    lines = ["method %s: %d iterations, %s" % (fit.method, fit.iterations,
                                                "converged" if fit.converged else "NOT converged"),
             "rotation %.6g deg, translation (%.6g, %.6g, %.6g) (maps the measured points onto the model)"
             % ((np.degrees(report.motion.angle()),) + tuple(report.motion.translation)),
             "deviation min %.6g max %.6g mean %.6g rms %.6g; form error max|d| = %.6g"
             % (st["min"], st["max"], st["mean"], st["rms"], st["form_error"])]
    if report.band is not None:
        lines.append("band +-%.6g: %d inside, %d outside (%d above, %d below)" % (
            report.band["band"], report.band["inside"], report.band["outside"], report.band["above"],
            report.band["below"]))
    lines.append("colours: blue <= %.6g, green 0, red >= %.6g" % (-scale, scale))
    return lines + list(fit.messages)


# ---------------------------------------------------------------- the proxy
class FormErrorFeature(FeatureProxy):
    """Proxy of the "CAGD Form error" ``Points::FeaturePython`` (see the module docstring)."""

    KIND = "CAGDFormError"
    PROPERTIES = tuple((kind, name, group, tip) for kind, name, group, tip in (
        ("App::PropertyLinkSubList", "Source", "Form error", "Faces (or whole shapes) of the model"),
        ("App::PropertyVectorList", "Measured", "Form error", "The measured points"),
        ("App::PropertyLink", "PointSource", "Form error",
         "Points object or shape whose points are re-read on recompute"),
        ("App::PropertyFile", "PointFile", "Form error", "The file the measured points were read from"),
        ("App::PropertyVectorList", "Theoretical", "Form error",
         "Theoretical point of each measured point (empty: no correspondence, ICP)"),
        ("App::PropertyEnumeration", "Method", "Form error",
         "auto: svd with theoretical points, icp without; notes: the notes' closed form"),
        ("App::PropertyEnumeration", "Robust", "Form error",
         "Robust weights against bad measurements: huber or trimmed"),
        ("App::PropertyFloat", "Trim", "Form error", "Fraction of the points left out by the trimmed fit"),
        ("App::PropertyString", "Constraint", "Form error",
         "free, translation, plane-xy, plane-yz, plane-zx or fix:rx,ry,rz,tx,ty,tz"),
        ("App::PropertyLength", "Band", "Form error", "Tolerance band: |d| <= Band is inside (0: none)"),
        ("App::PropertyInteger", "MaxIterations", "Form error", "Largest number of fit iterations"),
        ("App::PropertyPlacement", "Motion", "Result",
         "Rigid motion mapping the measured points onto the model (its inverse moves the model)"),
        ("App::PropertyInteger", "Iterations", "Result", "Fit iterations"),
        ("App::PropertyBool", "Converged", "Result", "The fit converged"),
        ("App::PropertyString", "MethodUsed", "Result", "The fit that ran"),
        ("App::PropertyDistance", "Minimum", "Result", "Smallest signed deviation"),
        ("App::PropertyDistance", "Maximum", "Result", "Largest signed deviation"),
        ("App::PropertyDistance", "Mean", "Result", "Mean signed deviation"),
        ("App::PropertyLength", "RMS", "Result", "Root mean square deviation"),
        ("App::PropertyLength", "FormError", "Result", "Form error max |d|"),
        ("App::PropertyInteger", "InsideBand", "Result", "Points inside the band"),
        ("App::PropertyInteger", "OutsideBand", "Result", "Points outside the band"),
        ("App::PropertyLength", "ColourScale", "Result", "Deviation shown fully red (+) or blue (-)"),
        ("App::PropertyFloatList", "Deviations", "Result", "Signed normal distance of each point after the fit"),
        ("App::PropertyStringList", "FaceNames", "Result", "Face of each point's foot point"),
        ("App::PropertyVectorList", "FootPoints", "Result", "Foot point of each point on the model"),
        ("App::PropertyStringList", "Report", "Result", "Fit, statistics, band, colour legend"),
        ("App::PropertyColorList", "Color", "Result", "Colour of each point (by its deviation)"),
    ))
    READ_ONLY = ("Motion", "Iterations", "Converged", "MethodUsed", "Minimum", "Maximum", "Mean", "RMS",
                 "FormError", "InsideBand", "OutsideBand", "ColourScale", "Deviations", "FaceNames",
                 "FootPoints", "Report")
    HIDDEN = ("Measured", "Theoretical", "FootPoints", "Color", "FaceNames")
    ENUMS = {"Method": METHODS, "Robust": ROBUST}

    def __init__(self, obj):
        super().__init__(obj)
        obj.Trim = 0.1
        obj.MaxIterations = 100
        obj.Constraint = "free"

    def execute(self, obj):
        self.cancelled = None
        try:
            self.compute(obj)
        except FormErrorCancelled as exc:
            self.cancelled = exc   # make_form_error re-raises it after removing the feature
            raise

    def compute(self, obj):
        if obj.PointSource is not None:
            obj.Measured = [FreeCAD.Vector(*p) for p in points_of(obj.PointSource)[0]]
        links = [(o, [s for s in subs if s]) for o, subs in obj.Source]
        if not links:
            raise InputError("the form error has no source faces")
        faces = face_models(links)
        measured = np.array([tuple(v) for v in obj.Measured], dtype=float)
        theoretical = np.array([tuple(v) for v in obj.Theoretical], dtype=float) if obj.Theoretical else None
        band = float(obj.Band) or None
        step, stop = progress_driver("CAGD form error", obj.MaxIterations, FormErrorCancelled,
                                     message="form error cancelled by the user: nothing was changed")
        try:
            report = form_error(faces, measured, theoretical, obj.Method,
                                None if obj.Robust == "none" else obj.Robust, obj.Trim, obj.Constraint, band,
                                max_iterations=obj.MaxIterations, progress=lambda done, _total: step(done))
        finally:
            stop()
        self.store(obj, report, band)

    @staticmethod
    def store(obj, report, band):
        st = report.statistics
        fit = report.fit
        obj.Motion = motion_placement(report.motion)
        obj.Iterations, obj.Converged, obj.MethodUsed = int(fit.iterations), bool(fit.converged), fit.method
        obj.Minimum, obj.Maximum, obj.Mean = st["min"], st["max"], st["mean"]
        obj.RMS, obj.FormError = st["rms"], st["form_error"]
        obj.InsideBand = report.band["inside"] if report.band else len(report.deviations)
        obj.OutsideBand = report.band["outside"] if report.band else 0
        scale = colour_scale(report.deviations, band)
        obj.ColourScale = scale
        obj.Deviations = report.deviations.tolist()
        obj.FaceNames = report.face_names
        obj.FootPoints = [FreeCAD.Vector(*p) for p in report.feet]
        obj.Report = report_lines(report, scale)
        relabel(obj, labels.with_source("Form error %s" % labels.length(st["form_error"]),
                                        [link[0] for link in obj.Source]))
        fitted = Points.Points()
        fitted.addPoints([FreeCAD.Vector(*p) for p in report.motion.apply(
            np.array([tuple(v) for v in obj.Measured], dtype=float))])
        obj.Points = fitted
        obj.Color = [tuple(c) for c in deviation_colours(report.deviations, scale)]
        vobj = getattr(obj, "ViewObject", None)
        if vobj is not None and "Color" in vobj.listDisplayModes():
            vobj.DisplayMode = "Color"
        FreeCAD.Console.PrintMessage("%s %s:\n  %s\n" % (TYPE_NAME, obj.Label, "\n  ".join(obj.Report)))


# ---------------------------------------------------------------- public API
@accepts_timeout
def make_form_error(source_faces, points, correspondence=None, tol_band=None, method="auto", robust=None,
                    trim=0.1, constraint=None, max_iterations=100, doc=None, name="FormError"):
    """Create and compute a "CAGD Form error" of ``points`` against ``source_faces``; return it.

    ``source_faces``: an object, ``(object, "FaceN")``, ``(object, [names])`` or a list of those.
    ``points`` / ``correspondence`` (theoretical points, one per measured point): a point file
    path, a ``Points`` object, an object or shape (its vertices) or a list of points.
    ``tol_band``: the tolerance band (None: none). Bad input raises ``InputError`` and leaves
    the document unchanged; Cancel raises ``FormErrorCancelled``."""
    links = resolve_source(source_faces, doc)
    measured, described = points_of(points)
    check_point_set(measured, "the measured points")
    theoretical = None
    if correspondence is not None:
        theoretical = check_corresponding(measured, points_of(correspondence, "the theoretical points")[0],
                                          ("measured", "theoretical"))[1]
    if method not in METHODS:
        raise InputError("unknown method %r (use %s)" % (method, ", ".join(METHODS)))
    if (robust or "none") not in ROBUST:
        raise InputError("robust must be none, huber or trimmed, got %r" % (robust,))
    doc = doc or links[0][0].Document
    obj = doc.addObject("Points::FeaturePython", name)
    try:
        FormErrorFeature(obj)
        attach_view(obj, "CAGD_FormError")
        obj.Label = TYPE_NAME
        obj.Source = [(o, list(subs)) if subs else o for o, subs in links]
        obj.Measured = [FreeCAD.Vector(*p) for p in measured]
        if isinstance(points, str):
            obj.PointFile = points
        elif hasattr(points, "TypeId"):
            obj.PointSource = points
        if theoretical is not None:
            obj.Theoretical = [FreeCAD.Vector(*p) for p in theoretical]
        obj.Method = method
        obj.Robust = robust or "none"
        obj.Trim = float(trim)
        obj.Constraint = constraint or "free"
        obj.Band = float(tol_band or 0.0)
        obj.MaxIterations = int(max_iterations)
        obj.Label2 = "points: %s" % described
    except Exception:
        remove_feature(obj)
        raise
    return finish(obj, "form error")
