"""The "CAGD" page of Edit > Preferences (``FreeCADGui.addPreferencePage``).

A Python page: FreeCAD makes it with ``PreferencesPage()``, shows ``form`` and calls
``loadSettings``/``saveSettings``. Its fields are the preferences of
``app.preferences``: default tolerance (a ``Gui::QuantitySpinBox``, 0 = automatic),
live preview on or off, default number of section levels, and the colours of section
sketches, offset sketches and isolated/singular points (``Gui::ColorButton``, stored
as FreeCAD stores colours, unsigned ``0xRRGGBBAA``).
"""
import FreeCADGui
from PySide import QtGui

from freecad_cagd.app import preferences

from . import fields

COLOURS = (("SectionColor", "Section sketches and preview"),
           ("OffsetColor", "Offset sketches"),
           ("PointColor", "Isolated and singular points"))


def _qcolor(packed):
    return QtGui.QColor((packed >> 24) & 0xFF, (packed >> 16) & 0xFF, (packed >> 8) & 0xFF, packed & 0xFF)


def _packed(qcolor):
    return (qcolor.red() << 24) | (qcolor.green() << 16) | (qcolor.blue() << 8) | qcolor.alpha()


class PreferencesPage:
    """The preferences page (``form`` is its widget)."""

    def __init__(self):
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("CAGD")
        layout = QtGui.QFormLayout(self.form)
        self.tolerance = fields.length_field(0.0, minimum=0.0,
                                             tooltip="Default tolerance of the panels (0 = automatic: "
                                                     "1e-7 of the model size)")
        self.tolerance.setSpecialValueText("auto")
        layout.addRow("Default tolerance:", self.tolerance)
        self.preview = QtGui.QCheckBox("Preview in the 3D view while values change")
        layout.addRow(self.preview)
        self.levels = QtGui.QSpinBox()
        self.levels.setRange(1, 1000)
        self.levels.setToolTip("How many planes the section panel spreads across the selection")
        layout.addRow("Default number of levels:", self.levels)
        self.colours = {}
        loader = FreeCADGui.UiLoader()
        for name, text in COLOURS:
            button = loader.createWidget("Gui::ColorButton")
            self.colours[name] = button
            layout.addRow(text + ":", button)
        self.loadSettings()

    def loadSettings(self):
        fields.set_length(self.tolerance, preferences.tolerance() or 0.0)
        self.preview.setChecked(preferences.preview())
        self.levels.setValue(preferences.levels())
        for name, button in self.colours.items():
            button.setProperty("color", _qcolor(preferences.packed_color(name)))

    def saveSettings(self):
        group = preferences.group()
        group.SetFloat("Tolerance", fields.length(self.tolerance))
        group.SetBool("Preview", self.preview.isChecked())
        group.SetInt("Levels", self.levels.value())
        for name, button in self.colours.items():
            group.SetUnsigned(name, _packed(button.property("color")))


def register():
    """Add the page under "CAGD" in the preferences dialog."""
    FreeCADGui.addPreferencePage(PreferencesPage, "CAGD")
