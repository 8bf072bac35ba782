# CAGD Sections & Offsets: registers the "CAGD" workbench with FreeCAD's GUI.
import FreeCADGui

import freecad_cagd.gui.progress  # noqa: F401  (the Qt progress dialog with Cancel for long work)
import freecad_cagd.gui.view_providers  # noqa: F401  (view providers for features made by make_*)
from freecad_cagd.gui.preferences_page import register as register_preferences
from freecad_cagd.gui.workbench import CAGDWorkbench

FreeCADGui.addWorkbench(CAGDWorkbench())
register_preferences()
