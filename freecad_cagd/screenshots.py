"""``python3 -m freecad_cagd.screenshots [OUTDIR]`` (``make screenshots``): the README's GUI pictures.

Runs the real FreeCAD GUI under Xvfb (``gui_run``) and writes into OUTDIR (default
``docs/images``):

* ``gui-section-panel.png``: the workbench with the CAGD toolbar and the section task
  panel opened on ``sample:die``: its defaults (10 planes across the die's longest
  axis) and the live preview in the 3D view;
* ``gui-die-sections.png``: the 3D view of the die with the section family made by OK;
* ``gui-trimmed-offset.png``: a section of ``sample:bicubic`` (z = 0.1) offset by 0.15
  on both sides, beyond its critical distances, so the offset is trimmed; the property
  editor shows the critical distances.
"""
import os
import sys

from .gui_run import run_in_gui

FILES = ("gui-section-panel.png", "gui-die-sections.png", "gui-trimmed-offset.png")

_SCRIPT = '''
import os
import FreeCAD, FreeCADGui
from PySide import QtCore
import freecad_cagd.app as cagd
from freecad_cagd.gui import section_command
OUT = {out!r}
window = FreeCADGui.getMainWindow()
window.showMaximized()
FreeCADGui.activateWorkbench("CAGDWorkbench")


def settle(ms=1500):
    until = QtCore.QTime.currentTime().addMSecs(ms)
    while QtCore.QTime.currentTime() < until:
        FreeCADGui.updateGui()


def view():
    return FreeCADGui.ActiveDocument.ActiveView


def grab_window(name):
    """The main window, with the 3D view rendered by saveImage painted in (a grab of an OpenGL
    widget under Xvfb is blank)."""
    from PySide import QtGui
    settle()
    picture = window.grab()
    area = window.findChild(QtGui.QMdiArea)
    sub = area.viewport() if area is not None else None
    if sub is not None:
        corner = sub.mapTo(window, QtCore.QPoint(0, 0))
        tmp = os.path.join(OUT, "_view.png")
        view().saveImage(tmp, sub.width(), sub.height(), "White")
        painter = QtGui.QPainter(picture)
        painter.drawImage(corner, QtGui.QImage(tmp))
        painter.end()
        os.remove(tmp)
    picture.save(os.path.join(OUT, name))


doc = FreeCAD.newDocument("Die")
die = cagd.make_sample("die", doc)
doc.recompute()
view().viewIsometric()
view().fitAll()
FreeCADGui.Selection.addSelection(die)
FreeCADGui.runCommand("CAGD_Section")
panel = section_command.ACTIVE[0]
panel.preview()
FreeCADGui.Selection.clearSelection()
grab_window("gui-section-panel.png")
panel.accept()
settle()
view().saveImage(os.path.join(OUT, "gui-die-sections.png"), 1200, 800, "White")

doc2 = FreeCAD.newDocument("Offset")
patch = cagd.make_sample("bicubic", doc2)
section = cagd.make_section(patch, normal=(0, 0, 1), levels=[0.1], doc=doc2)
sketch = cagd.owned_sketches(section)[0]
offset = cagd.make_offset(sketch, 0.15, side="both", doc=doc2)
doc2.recompute()
patch.ViewObject.Transparency = 50
for sk in (sketch, cagd.owned_sketches(offset)[0]):
    sk.ViewObject.LineWidth = 3
view().viewTop()
view().fitAll()
FreeCADGui.Selection.addSelection(offset)
grab_window("gui-trimmed-offset.png")
os._exit(0)
'''


def main(argv):
    out = os.path.abspath(argv[0] if argv else os.path.join("docs", "images"))
    os.makedirs(out, exist_ok=True)
    for name in FILES:
        if os.path.exists(os.path.join(out, name)):
            os.remove(os.path.join(out, name))
    run_in_gui(_SCRIPT.format(out=out), out)
    missing = [n for n in FILES if not os.path.exists(os.path.join(out, n))]
    for name in FILES:
        if name not in missing:
            print("wrote %s" % os.path.join(out, name))
    if missing:
        print("could not render: %s" % ", ".join(missing), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
