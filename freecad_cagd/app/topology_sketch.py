"""``make_topology_sketch``: the topology of a plane curve f(x, y) = 0 as a Sketcher sketch.

The curve's exact topology (``freecad_cagd.core.topology.analyze``) is traced edge
by edge within tol/2 (``CurveTopology.trace``) and each edge polyline is fitted
within tol/2 (``sketch_writer.fit_curve_2d``), so every sketch curve is within tol
of the true curve. Singular and isolated points become sketch points; all the
generated geometry is Block-constrained. The sketch lies in the XY plane (x, y
of the polynomial = sketch coordinates) and keeps the input and a report:

* ``Polynomial`` (string), ``Box`` (the box used, four floats), ``Tolerance``;
* ``TopologyReport``: JSON with components, singular points (with their numbers
  of half-branches), isolated points, vertex and edge counts and notes;
* ``Label2``: a one-line summary of the report.
"""
import json
import math
import time

import FreeCAD

from freecad_cagd.core.errors import InputError
from freecad_cagd.core.topology import analyze

from .sketch_writer import fill_sketch


def _progress(text, steps):
    """FreeCAD's progress indicator (status bar, Esc cancels), when there is one."""
    if hasattr(FreeCAD.Base, "ProgressIndicator") and FreeCAD.GuiUp and steps > 0:
        bar = FreeCAD.Base.ProgressIndicator()
        bar.start(text, steps)
        return bar
    return None


def topology_report(topo, seconds):
    """The report dict of a ``CurveTopology``."""
    return {
        "components": len(topo.components),
        "singular_points": [{"point": list(p), "branches": b} for p, b in topo.singular_points],
        "isolated_points": [list(p) for p in topo.isolated_points],
        "vertices": len(topo.vertices),
        "edges": len(topo.edges),
        "box": [float(v) for v in topo.box],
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


def make_topology_sketch(poly, box=None, tol=1e-6, doc=None, name="CurveTopology"):
    """Sketch (XY plane) of the real curve ``poly`` = 0 in ``box`` (xmin, xmax, ymin, ymax;
    +-inf allowed, None = whole plane): edges as fitted curves within ``tol``, singular
    and isolated points as sketch points. InputError for bad input (nothing created)."""
    try:
        tol = float(tol)
    except (TypeError, ValueError):
        raise InputError("tolerance must be a number, got %r" % (tol,))
    if not (tol > 0 and math.isfinite(tol)):
        raise InputError("tolerance must be > 0, got %r" % (tol,))
    start = time.perf_counter()
    topo = analyze(poly, box)
    bar = _progress("Curve topology: tracing %d edges" % len(topo.edges), len(topo.edges))
    try:
        traces = topo.trace(tol / 2, progress=(lambda done, total: bar.next(True)) if bar else None)
    finally:
        if bar is not None:
            bar.stop()
    polylines = [(pl, topo.edges[eid].start == topo.edges[eid].end) for eid, pl in traces]
    points = [p for p, _ in topo.singular_points]
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    sketch = doc.addObject("Sketcher::SketchObject", name)
    try:
        fill_sketch(sketch, polylines, points=points, tol=tol / 2)
    except Exception:
        doc.removeObject(sketch.Name)
        raise
    report = topology_report(topo, time.perf_counter() - start)
    for prop, kind, doc_text in (
            ("Polynomial", "App::PropertyString", "the curve's polynomial in x, y"),
            ("Box", "App::PropertyFloatList", "box used: xmin, xmax, ymin, ymax"),
            ("Tolerance", "App::PropertyFloat", "max distance of the sketch curves to the curve"),
            ("TopologyReport", "App::PropertyString", "JSON report of the topology")):
        sketch.addProperty(kind, prop, "CurveTopology", doc_text)
    sketch.Polynomial = poly if isinstance(poly, str) else str(poly)
    sketch.Box = report["box"]
    sketch.Tolerance = tol
    sketch.TopologyReport = json.dumps(report)
    sketch.Label2 = report_summary(report)
    for prop in ("Polynomial", "Box", "Tolerance", "TopologyReport"):
        sketch.setEditorMode(prop, 1)  # read-only: the sketch is a result, not an input
    doc.recompute()
    return sketch
