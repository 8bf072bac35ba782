"""The "CAGD" workbench: a menu and a toolbar holding the commands of ``commands``."""
import FreeCADGui

from .resources import icon


class CAGDWorkbench(FreeCADGui.Workbench):
    MenuText = "CAGD"
    ToolTip = "Algebraic plane sections and d-offsets of B-spline faces"
    Icon = icon("CAGD_Workbench")

    def Initialize(self):
        from . import commands
        names = commands.register_all()
        self.appendToolbar("CAGD", names)
        self.appendMenu("CAGD", names)

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def GetClassName(self):
        return "Gui::PythonWorkbench"
