"""``python3 -m freecad_cagd.demo OUTDIR``: the README's demo on ``sample:die``.

Sections the notes' industrial die by the family of horizontal planes
``z = 40, 45, ..., 85`` (its contour lines: one "CAGD Section" feature owning a
sketch per plane), offsets every section curve by a ball-nose tool radius of 5 on both
sides ("CAGD Offset" features), marks the isolated point of the die's top plane
(the plane ``z = h`` through the highest point, where the section is one point), saves
``OUTDIR/demo.FCStd`` and renders ``OUTDIR/demo.png`` (the die shaded, isometric) with
the real FreeCAD GUI under Xvfb.
"""
import os
import sys
import time

import freecad_cagd  # noqa: F401

from .gui_run import run_in_gui

PLANES = {"normal": (0.0, 0.0, 1.0), "start": 40.0, "step": 5.0, "count": 10}
TOOL_RADIUS = 5.0


def build_document(path):
    """Create and save the demo document at ``path``; return report lines."""
    import FreeCAD
    from freecad_cagd.app import make_offset, make_sample, make_section, owned_sketches
    doc = FreeCAD.newDocument("CAGDDemo")
    lines = []
    die = make_sample("die", doc)
    t0 = time.perf_counter()
    section = make_section(die, doc=doc, **PLANES)
    doc.recompute()
    t1 = time.perf_counter()
    lines.append("sections of sample:die by %d planes z = %g + k*%g: %.3f s"
                 % (PLANES["count"], PLANES["start"], PLANES["step"], t1 - t0))
    lines.extend("  " + line for line in section.Report)
    offsets = [make_offset(sketch, TOOL_RADIUS, side="both", doc=doc) for sketch in owned_sketches(section)]
    doc.recompute()
    t2 = time.perf_counter()
    lines.append("offsets at d = %g (both sides) of %d sections: %.3f s"
                 % (TOOL_RADIUS, len(offsets), t2 - t1))
    point = top_isolated_point(die)
    marker = doc.addObject("Part::Sphere", "IsolatedPoint")
    marker.Radius = 6.0
    marker.Placement.Base = FreeCAD.Vector(*point)
    marker.Label = "Isolated point at z = %.6g mm (Sample die)" % point[2]
    doc.recompute()
    lines.append("isolated point of the plane z = %.9g: (%.6g, %.6g, %.6g)" % ((point[2],) + tuple(point)))
    broken = [o.Label for o in doc.Objects if "Invalid" in o.State or "Error" in o.State]
    if broken:
        raise RuntimeError("recompute failed for: " + ", ".join(broken))
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    return lines


def top_isolated_point(die):
    """The section of ``die`` by the plane through its highest point (OCC's distance to a plane
    above it): a single isolated point, computed by ``compute_sections``."""
    import FreeCAD
    import Part
    from freecad_cagd.app import compute_sections
    box = die.Shape.BoundBox
    above = Part.makePlane(4 * box.XLength, 4 * box.YLength,
                           FreeCAD.Vector(box.XMin - box.XLength, box.YMin - box.YLength, box.ZMax + 100))
    _, pairs, _ = die.Shape.distToShape(above)
    section = compute_sections(die.Shape.Faces, (0, 0, 1), [pairs[0][0].z])[0]
    points = [c.points[0] for c in section.components if c.kind == "point"] + list(section.singular_points)
    if not points:
        raise RuntimeError("the top plane of the die gave no isolated point: %s" % section.messages)
    return tuple(float(c) for c in points[0])


_RENDER = '''
import os, FreeCAD, FreeCADGui
doc = FreeCAD.openDocument({fcstd!r})
offset_sketches = set(o.Name for o in doc.Objects if hasattr(o, "OffsetFeature"))
for obj in doc.Objects:  # documents saved headless carry no view data: set it explicitly
    vo = obj.ViewObject
    vo.Visibility = obj.TypeId.startswith("Sketcher") or obj.Name.startswith(("Sample", "IsolatedPoint"))
    if obj.Name.startswith("Sample"):
        vo.ShapeColor = (0.72, 0.76, 0.82)
        vo.DisplayMode = "Shaded"
    elif obj.Name.startswith("IsolatedPoint"):
        vo.ShapeColor = (0.9, 0.0, 0.1)
    elif obj.TypeId.startswith("Sketcher"):
        vo.LineWidth = 3
        vo.LineColor = (0.85, 0.35, 0.0) if obj.Name in offset_sketches else (0.1, 0.2, 0.8)
        vo.PointColor = (0.8, 0.0, 0.0)
FreeCADGui.updateGui()
view = FreeCADGui.activeDocument().activeView()
view.viewIsometric()
view.fitAll()
FreeCADGui.updateGui()
view.saveImage({png!r}, 1600, 1000, "White")
os._exit(0)
'''


def render_png(fcstd, png):
    """Render ``fcstd`` to ``png`` with FreeCAD's GUI under Xvfb (needs xvfb-run)."""
    if os.path.exists(png):
        os.remove(png)
    run_in_gui(_RENDER.format(fcstd=fcstd, png=png), os.path.dirname(png), timeout=300)
    return os.path.exists(png)


def main(argv):
    outdir = os.path.abspath(argv[0] if argv else "demo-output")
    os.makedirs(outdir, exist_ok=True)
    fcstd = os.path.join(outdir, "demo.FCStd")
    png = os.path.join(outdir, "demo.png")
    for line in build_document(fcstd):
        print(line)
    print("wrote %s" % fcstd)
    if not render_png(fcstd, png):
        print("could not render %s" % png, file=sys.stderr)
        return 1
    print("wrote %s" % png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
