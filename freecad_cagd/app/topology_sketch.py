"""``make_topology_sketch``: the topology of a plane curve f(x, y) = 0 as a parametric sketch.

``make_topology_sketch(poly, box, tol)`` creates a "CAGD Curve topology"
``Part::FeaturePython`` (proxy :class:`CurveTopologyFeature`) that owns one
``Sketcher::SketchObject`` in the XY plane (x, y of the polynomial = sketch
coordinates) and returns the sketch. The feature's inputs are

* ``Polynomial`` (text in x, y), ``Box`` (empty = the whole plane, else xmin,
  xmax, ymin, ymax; +-inf allowed), ``Tolerance``;

changing any of them recomputes the sketch. Its outputs are ``TopologyReport``
(JSON: components, singular points with their numbers of half-branches, isolated
points, vertex and edge counts, the box used, notes), ``Label2`` (a one-line
summary, also on the sketch) and ``Shape`` (the sketch geometry as a compound).
The sketch links back through its ``TopologyFeature`` property, so it is
recomputed after the feature (``ownership.owned_sketches(feature)`` finds it).

Computation (``execute``): the exact topology (``core.topology.analyze``), each
edge traced within tol/2 (``CurveTopology.trace``) and fitted within tol/2
(``sketch_writer.fill_sketch``), so every sketch curve is within tol of the true
curve; singular and isolated points become sketch points; all generated geometry
is Block-constrained. Bad input (or a curve whose topology cannot be certified)
raises in ``execute``: FreeCAD marks the feature with the message, and the sketch
keeps its previous geometry.

Progress and cancel: the analysis reports to 0-50 %, the tracing to 50-100 %,
through ``app.progress.progress_driver`` (the GUI's Qt dialog with Cancel, else
FreeCAD's ``Base.ProgressIndicator``, whose Esc cancel works only for the outermost
indicator: inside ``doc.recompute()``, which runs its own, ours is ignored). So
``make_topology_sketch`` computes *before* creating anything (where Esc works) and
hands the result to the first ``execute``. Either way
``TopologyCancelled`` is raised and nothing is left in the document.
"""
import json
import time

import FreeCAD
import Part

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.validate import tolerance
from freecad_cagd.core.topology import analyze
from freecad_cagd.core.topology.analysis import normalize_box
from freecad_cagd.core.topology.polynomial import as_coefficients
from freecad_cagd.core.budget import accepts_timeout

from . import labels
from .feature_proxy import FeatureProxy, remove_feature
from .labels import relabel
from .ownership import adopt_named_sketches, own, owned_sketches
from .progress import progress_driver
from .sketch_writer import fill_sketch
from .translate import tip
from .view_hooks import attach_view

STEPS = 100
BACK_LINK = "TopologyFeature"


class TopologyCancelled(Exception):
    """The user cancelled a curve topology computation."""


class _Progress:
    """Maps the analysis to steps 0-50 and the tracing to 50-100 of one progress display
    (``app.progress.progress_driver``); raises ``TopologyCancelled`` when the user cancels."""

    def __init__(self, title):
        self.done = 0
        self.step, self.stop = progress_driver(
            title, STEPS, TopologyCancelled, message="curve topology cancelled by the user: nothing was changed")

    def _advance(self, target):
        self.done = min(STEPS, max(self.done, int(target)))
        self.step(self.done)

    def analysis(self, done, total):
        self._advance(50 * done / max(total, 1))

    def tracing(self, done, total):
        self._advance(50 + 50 * done / max(total, 1))


def topology_report(topo, seconds):
    """The report dict of a ``CurveTopology``."""
    return {
        "components": len(topo.components),
        "singular_points": [{"point": list(p), "branches": b} for p, b in topo.singular_points],
        "isolated_points": [list(p) for p in topo.isolated_points],
        "vertices": len(topo.vertices),
        "edges": len(topo.edges),
        "box": [float(v) for v in topo.box],
        "routes": topo.route_summary(),
        "messages": topo.messages,
        "seconds": seconds,
    }


def report_summary(report):
    """One line: components, singular points with branch counts, isolated points."""
    parts = ["%d component%s" % (report["components"], "" if report["components"] == 1 else "s")]
    sing = [p for p in report["singular_points"] if p["branches"] > 0]
    if sing:
        parts.append("singular: " + ", ".join("(%.6g, %.6g) %d branches" % (p["point"][0], p["point"][1],
                                                                            p["branches"]) for p in sing))
    if report["isolated_points"]:
        parts.append("isolated: " + ", ".join("(%.6g, %.6g)" % tuple(p) for p in report["isolated_points"]))
    return "; ".join(parts)


def polynomial_text(poly):
    """Text of an accepted polynomial input (a dict {(i, j): c} written exactly)."""
    if isinstance(poly, str):
        return poly
    if isinstance(poly, dict):
        coeffs = as_coefficients(poly)
        return " + ".join("(%s)*x^%d*y^%d" % (c, i, j) for (i, j), c in sorted(coeffs.items()))
    return str(poly)


def compute_topology(poly, box, tol):
    """(CurveTopology, [(polyline, closed)], points, seconds): analysis and tracing with
    progress (``TopologyCancelled`` on cancel); ``box`` None or empty = whole plane."""
    box = list(box) if box is not None else []
    if box and len(box) != 4:
        raise InputError("Box must be empty (whole plane) or four numbers xmin xmax ymin ymax, "
                         "got %d" % len(box))
    tol = tolerance(tol)
    start = time.perf_counter()
    progress = _Progress("Curve topology")
    try:
        topo = analyze(poly, box or None, progress=progress.analysis)
        traces = topo.trace(tol / 2, progress=progress.tracing)
    finally:
        progress.stop()
    polylines = [(pl, topo.edges[eid].start == topo.edges[eid].end) for eid, pl in traces]
    points = [p for p, _ in topo.singular_points]
    return topo, polylines, points, time.perf_counter() - start


class CurveTopologyFeature(FeatureProxy):
    """Proxy of the "CAGD Curve topology" ``Part::FeaturePython`` (module docstring)."""

    KIND = "CAGDCurveTopology"

    PROPERTIES = (
        ("App::PropertyString", "Polynomial", "Curve", tip("f(x, y): the curve is f = 0 (^ or ** for powers)")),
        ("App::PropertyFloatList", "Box", "Curve",
         tip("xmin, xmax, ymin, ymax (inf allowed); empty: the whole plane")),
        ("App::PropertyLength", "Tolerance", "Curve", tip("max distance of the sketch curves to the curve")),
        ("App::PropertyString", "TopologyReport", "Output", tip("JSON report of the topology")),
    )
    READ_ONLY = ("TopologyReport",)

    def migrate(self, obj):
        adopt_named_sketches(obj, BACK_LINK)  # saved when the sketch was tracked by name

    @staticmethod
    def inputs(obj):
        """The inputs that determine the result."""
        return (obj.Polynomial, tuple(obj.Box), obj.Tolerance.Value)

    def execute(self, obj):
        self.error = None
        done, self.precomputed = getattr(self, "precomputed", None), None
        try:
            if done is not None and done[0] == self.inputs(obj):
                topo, polylines, points, seconds = done[1]
            else:
                topo, polylines, points, seconds = compute_topology(obj.Polynomial, obj.Box, obj.Tolerance.Value)
            sketch, created = self._sketch(obj)
            fill_sketch(sketch, polylines, points=points, tol=obj.Tolerance.Value / 2)
        except Exception as exc:
            self.error = exc  # make_topology_sketch re-raises it; FreeCAD marks the feature
            raise
        report = topology_report(topo, seconds)
        obj.TopologyReport = json.dumps(report)
        obj.Label2 = sketch.Label2 = report_summary(report)
        curve = labels.shortened(obj.Polynomial)
        relabel(obj, "Curve topology (%s = 0)" % curve)
        relabel(sketch, "Curve topology sketch (%s = 0)" % curve)
        shapes = [g.toShape() for g in sketch.Geometry]
        obj.Shape = Part.makeCompound(shapes) if shapes else Part.Compound([])
        if created:  # created during this recompute: not in its schedule
            sketch.recompute()
        FreeCAD.Console.PrintMessage("CAGD Curve topology %s: %s\n" % (obj.Label, obj.Label2))
        for note in report["messages"]:
            FreeCAD.Console.PrintWarning("CAGD Curve topology %s: %s\n" % (obj.Label, note))

    @staticmethod
    def _sketch(obj):
        """(the owned sketch, created now): recreated if it was deleted."""
        owned = owned_sketches(obj)
        if owned:
            return owned[0], False
        return own(obj, obj.Document.addObject("Sketcher::SketchObject", "CurveTopology"), BACK_LINK), True


@accepts_timeout
def make_topology_sketch(poly, box=None, tol=1e-6, doc=None, name="CurveTopology"):
    """Sketch (XY plane) of the real curve ``poly`` = 0 in ``box`` (xmin, xmax, ymin, ymax;
    +-inf allowed, None = whole plane), owned by a parametric "CAGD Curve topology"
    feature (``sketch.TopologyFeature``): edges as fitted curves within ``tol``, singular
    and isolated points as sketch points. InputError for bad input (also
    ``UncertifiedTopology``), ``TopologyCancelled`` on cancel; then nothing is left in
    the document."""
    tol = tolerance(tol)
    text = polynomial_text(poly)
    box = [float(v) for v in normalize_box(box)] if box is not None else []
    result = compute_topology(text, box, tol)  # errors and cancel before anything is created
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    feature = doc.addObject("Part::FeaturePython", name + "Feature")
    sketch = doc.addObject("Sketcher::SketchObject", name)
    try:
        proxy = CurveTopologyFeature(feature)
        attach_view(feature, "CAGD_CurveTopology")  # GUI: icon, the sketch as its tree child
        feature.Label = "CAGD Curve topology"
        feature.Polynomial = text
        feature.Box = box
        feature.Tolerance = tol
        own(feature, sketch, BACK_LINK)
        proxy.precomputed = (proxy.inputs(feature), result)
        doc.recompute()
        error = getattr(proxy, "error", None)
        if error is not None:
            raise error
        if not feature.isValid() or not sketch.isValid():
            raise InputError("curve topology failed: %s"
                             % " ".join((feature.getStatusString() + " " + sketch.getStatusString()).split()))
    except BaseException:
        remove_feature(feature, sketch)
        raise
    return sketch
