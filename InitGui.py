# CAGD Sections & Offsets: registers the "CAGD" workbench with FreeCAD's GUI.
import FreeCADGui

from freecad_cagd.gui.workbench import CAGDWorkbench

FreeCADGui.addWorkbench(CAGDWorkbench())
