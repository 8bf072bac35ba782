"""``python3 -m freecad_cagd.demo OUTDIR``: the README's demo on the built-in samples.

Writes ``OUTDIR/demo.FCStd`` (the samples and their Bezier patch boundaries,
i.e. the isoparametric curves at every knot) and ``OUTDIR/demo.png``, a picture
of the document rendered by the real FreeCAD GUI under Xvfb.
"""
import os
import subprocess
import sys
import textwrap

import freecad_cagd  # noqa: F401


def _patch_boundaries(face):
    """The iso-curves of ``face``'s B-spline surface at each distinct knot, as edges."""
    import Part
    surf = face.Surface
    edges = []
    (u0, u1), (v0, v1) = (surf.bounds()[0:2], surf.bounds()[2:4])
    for k in surf.getUKnots():
        edges.append(Part.Edge(surf.uIso(k), v0, v1))
    for k in surf.getVKnots():
        edges.append(Part.Edge(surf.vIso(k), u0, u1))
    return Part.makeCompound(edges)


def build_document(path):
    """Create and save the demo document at ``path``; return the list of object labels."""
    import FreeCAD
    from freecad_cagd.app.samples import make_sample
    doc = FreeCAD.newDocument("CAGDDemo")
    for name in ("die", "bicubic", "revolution"):
        obj = make_sample(name, doc)
        bounds = doc.addObject("Part::Feature", "PatchBoundaries_" + name)
        bounds.Shape = _patch_boundaries(obj.Shape.Faces[0])
    doc.recompute()
    doc.saveAs(path)
    labels = [o.Label for o in doc.Objects]
    FreeCAD.closeDocument(doc.Name)
    return labels


_RENDER = '''
import os, FreeCAD, FreeCADGui
doc = FreeCAD.openDocument({fcstd!r})
for obj in doc.Objects:
    if obj.Name.startswith("PatchBoundaries"):
        obj.ViewObject.LineColor = (0.8, 0.1, 0.1)
        obj.ViewObject.LineWidth = 3
    # documents saved headless carry no view data: set every visibility explicitly
    obj.ViewObject.Visibility = obj.Name.endswith("_die")
FreeCADGui.updateGui()
view = FreeCADGui.activeDocument().activeView()
view.viewIsometric()
view.fitAll()
FreeCADGui.updateGui()
view.saveImage({png!r}, 1024, 768, "White")
os._exit(0)
'''


def render_png(fcstd, png):
    """Render ``fcstd`` to ``png`` with FreeCAD's GUI under Xvfb (needs xvfb-run)."""
    script = os.path.splitext(png)[0] + "_render.py"
    with open(script, "w") as fh:
        fh.write(textwrap.dedent(_RENDER.format(fcstd=fcstd, png=png)))
    env = dict(os.environ, QTWEBENGINE_DISABLE_SANDBOX="1")
    subprocess.run(["xvfb-run", "-a", "freecad", script], env=env, check=False, timeout=300,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.remove(script)
    return os.path.exists(png)


def main(argv):
    outdir = os.path.abspath(argv[0] if argv else "demo-output")
    os.makedirs(outdir, exist_ok=True)
    fcstd = os.path.join(outdir, "demo.FCStd")
    png = os.path.join(outdir, "demo.png")
    labels = build_document(fcstd)
    print("wrote %s (%s)" % (fcstd, ", ".join(labels)))
    if render_png(fcstd, png):
        print("wrote %s" % png)
    else:
        print("could not render %s" % png, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
