"""``CAGD_Offset`` and ``CAGD_OffsetSurfaceSection``: task panels, one recorded call each.

* ``CAGD_Offset``: select a sketch (e.g. a CAGD section sketch) or a planar wire;
  the panel shows the source's critical distances per side (where cusps and
  collisions begin, from ``app.offset_feature.preview_critical_distances``) before
  anything is made; OK records ``freecad_cagd.app.make_offset(...)``.
* ``CAGD_OffsetSurfaceSection``: select faces; normal, plane level, ball radius,
  side; the panel shows each face's smallest radius of curvature on that side; OK
  records ``freecad_cagd.app.make_offset_surface_section(...)``.

Distance, level and tolerance are unit-aware ``Gui::QuantitySpinBox`` fields
(``fields``); the tolerance starts at the preference's (0 = automatic), the distance,
side and join are remembered between uses (``app.preferences``); the offset-surface
panel opens on the plane through the middle of the selection across its longest axis
(``app.section_defaults``). OK (or Enter) runs the lines with
``transaction.run_commands`` (one undo transaction, a failure aborts it and shows the
message); ``last_lines`` keeps what a recorded macro holds. Cancel (or Esc) closes.
"""
import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from freecad_cagd.app import preferences

from . import fields
from .preview_overlay import PREVIEW_DELAY_MS, Overlay
from .selection import selection_links
from .transaction import run_commands, show_error

ACTIVE = []  # the open panel (tests and macros reach it here)


def _number(text, what):
    try:
        return float(text)
    except ValueError:
        raise ValueError("%s must be a number, got %r" % (what, text))


def offset_lines(source_name, distance, side, join, tol):
    """The ``doCommand`` lines of one make_offset call."""
    return ["import freecad_cagd.app",
            "_cagd_offset = freecad_cagd.app.make_offset(App.ActiveDocument.getObject(%r), %r, side=%r, "
            "join=%r, tol=%r)" % (source_name, float(distance), side, join, tol)]


def surface_lines(links, normal, level, distance, side, tol):
    """The ``doCommand`` lines of one make_offset_surface_section call."""
    source = "[%s]" % ", ".join("(App.ActiveDocument.getObject(%r), %r)" % (n, f) for n, f in links)
    return ["import freecad_cagd.app",
            "_cagd_ball = freecad_cagd.app.make_offset_surface_section(%s, (%r, %r, %r), level=%r, distance=%r, "
            "tol=%r, side=%r)" % ((source,) + tuple(float(c) for c in normal) + (float(level), float(distance),
                                                                                   tol, side))]


class _Panel:
    """Shared parts: the form, the critical-distance box, OK/Cancel."""

    TITLE = ""
    CANNOT = ""
    KEY = ""  # prefix of the values remembered in the preferences

    def _base(self, what, source_text):
        """The form, titled, with its first row naming the source (``what``: its label)."""
        self.last_lines = None
        self.form = QtGui.QWidget()
        self.form.setWindowTitle(self.TITLE)
        self.layout = QtGui.QFormLayout(self.form)
        self.layout.addRow(what, QtGui.QLabel(source_text))

    def _distance_and_side(self, distance_label, side_label, sides):
        self.distance = fields.length_field(preferences.remembered(self.KEY + "Distance", 1.0), minimum=0.0)
        self.layout.addRow(distance_label, self.distance)
        self.side = QtGui.QComboBox()
        self.side.addItems(sides)
        self.side.setToolTip("For closed curves left is the inside")
        self._remembered_choice(self.side, "Side")
        self.layout.addRow(side_label, self.side)

    def _remembered_choice(self, box, key):
        index = box.findText(preferences.remembered(self.KEY + key, ""))
        if index >= 0:
            box.setCurrentIndex(index)

    def remember(self):
        """Keep the distance and the choices for the next use of the panel."""
        preferences.remember(self.KEY + "Distance", fields.length(self.distance))
        preferences.remember(self.KEY + "Side", self.side.currentText())

    def tolerance(self):
        """The tolerance in mm, None = automatic."""
        return fields.length(self.tol) or None

    def _tolerance_and_critical(self):
        """The tolerance field and the critical-distance box, updated when the side changes."""
        self.tol = fields.length_field(preferences.tolerance() or 0.0, minimum=0.0,
                                       tooltip="Tolerance of the sketch curves (0 = automatic)")
        self.tol.setSpecialValueText("auto")
        self.layout.addRow("Tolerance:", self.tol)
        self.critical = QtGui.QPlainTextEdit()
        self.critical.setReadOnly(True)
        note = QtGui.QLabel("Critical distances (beyond them the offset stops being a faithful copy):")
        note.setWordWrap(True)
        self.layout.addRow(note)
        self.layout.addRow(self.critical)
        self.side.currentIndexChanged.connect(self.update_critical)
        self.update_critical()

    def update_critical(self, *_):
        """Show the critical distances (``critical_lines``) for the chosen side; returns the text."""
        from freecad_cagd.core.errors import InputError
        try:
            lines = self.critical_lines()
        except (InputError, ValueError) as exc:
            lines = ["%s: %s" % (self.CANNOT, exc)]
        self.critical.setPlainText("\n".join(lines))
        return self.critical.toPlainText()

    def accept(self):
        try:
            lines = self.lines()
        except ValueError as exc:
            show_error(self.TITLE, str(exc))
            return False
        self.last_lines = lines
        if run_commands(self.TITLE, lines):
            self.remember()
            if hasattr(self, "overlay"):
                self.overlay.clear()
            FreeCADGui.Control.closeDialog()
            return True
        return False

    def reject(self):
        self.overlay.clear()
        FreeCADGui.Control.closeDialog()
        return True

    # ---------------------------------------------------------------- live preview
    def _live_preview(self, signals):
        """Draw ``preview_curves`` in the 3D view once the user pauses after a change (when
        the preference "Preview" is on); the overlay goes with OK and Cancel."""
        self.overlay = Overlay()
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.setInterval(PREVIEW_DELAY_MS)
        self.timer.timeout.connect(self.preview)
        fields.on_change(self.distance, self.schedule_preview)
        for signal in signals:
            signal.connect(self.schedule_preview)
        self.schedule_preview()

    def schedule_preview(self, *_):
        if preferences.preview():
            self.timer.start()

    def preview(self):
        """Draw the offset the panel would make; returns the number of curves drawn."""
        from freecad_cagd.core.errors import InputError
        self.timer.stop()
        try:
            curves, points = self.preview_curves()
        except (InputError, ValueError):
            self.overlay.clear()
            return 0
        self.overlay.show(curves, points, preferences.color("OffsetColor"), preferences.color("PointColor"))
        return len(curves)


class OffsetPanel(_Panel):
    """Panel of ``CAGD_Offset`` for the object named ``source_name``."""

    TITLE = "CAGD Offset"
    CANNOT = "cannot offset this source"
    KEY = "Offset"

    def __init__(self, source_name):
        self.source_name = source_name
        self._base("Source:", source_name)
        self._distance_and_side("Distance:", "Side:", ["both", "left", "right"])
        self.join = QtGui.QComboBox()
        self.join.addItems(["sharp", "round"])
        self._remembered_choice(self.join, "Join")
        self.layout.addRow("Joins:", self.join)
        self._tolerance_and_critical()
        self._live_preview([self.side.currentIndexChanged, self.join.currentIndexChanged])

    def remember(self):
        super().remember()
        preferences.remember(self.KEY + "Join", self.join.currentText())

    def critical_lines(self):
        """The source's critical distances for the chosen side."""
        from freecad_cagd.app.offset_feature import preview_critical_distances
        return preview_critical_distances(FreeCAD.ActiveDocument.getObject(self.source_name),
                                          self.side.currentText(), self.tolerance())

    def lines(self):
        return offset_lines(self.source_name, fields.length(self.distance),
                            self.side.currentText(), self.join.currentText(), self.tolerance())

    def preview_curves(self):
        from freecad_cagd.app.offset_feature import preview_offset
        return preview_offset(FreeCAD.ActiveDocument.getObject(self.source_name), fields.length(self.distance),
                              self.side.currentText(), self.join.currentText(), self.tolerance())


class SurfaceSectionPanel(_Panel):
    """Panel of ``CAGD_OffsetSurfaceSection`` for ``links`` = [(object name, [faces])]."""

    TITLE = "CAGD Offset-surface section"
    CANNOT = "cannot offset these faces"
    KEY = "Ball"

    def __init__(self, links):
        self.links = links
        self._base("Faces:", ", ".join("%s %s" % (n, " ".join(f)) for n, f in links))
        normal, level = self._middle_plane()
        self.normal = [QtGui.QLineEdit("%.12g" % c) for c in normal]
        row = QtGui.QHBoxLayout()
        for w in self.normal:
            row.addWidget(w)
        self.layout.addRow("Plane normal:", row)
        self.level = fields.length_field(level, tooltip="The plane n.x = level")
        self.layout.addRow("Plane level:", self.level)
        self._distance_and_side("Ball radius:", "Side of the faces:", ["front", "back"])
        self._tolerance_and_critical()
        self._live_preview([self.side.currentIndexChanged] + [w.textChanged for w in self.normal])
        fields.on_change(self.level, self.schedule_preview)

    def _middle_plane(self):
        """(normal, level) of the plane across the middle of the faces' longest extent."""
        from freecad_cagd.app.section_defaults import default_planes
        from freecad_cagd.core.errors import InputError
        doc = FreeCAD.ActiveDocument
        try:
            normal, level, _step = default_planes([(doc.getObject(n), f) for n, f in self.links], 1)
        except InputError:
            return (0.0, 0.0, 1.0), 0.0
        return normal, level

    def critical_lines(self):
        """Each face's smallest radius of curvature on the chosen side."""
        from freecad_cagd.app.offset_surface_section import preview_focal_distances
        doc = FreeCAD.ActiveDocument
        return preview_focal_distances([(doc.getObject(n), f) for n, f in self.links], self.side.currentText())

    def lines(self):
        normal = [_number(w.text(), "normal component") for w in self.normal]
        return surface_lines(self.links, normal, fields.length(self.level), fields.length(self.distance),
                             self.side.currentText(), self.tolerance())

    def preview_curves(self):
        from freecad_cagd.app.offset_surface_section import preview_surface_section
        doc = FreeCAD.ActiveDocument
        normal = [_number(w.text(), "normal component") for w in self.normal]
        return preview_surface_section([(doc.getObject(n), f) for n, f in self.links], normal,
                                       fields.length(self.level), fields.length(self.distance),
                                       self.side.currentText(), self.tolerance())


def open_offset_panel(source_name=None):
    """Open the offset panel for ``source_name`` or the selected object; returns it (or None)."""
    if source_name is None:
        sel = FreeCADGui.Selection.getSelection()
        if not sel:
            show_error("CAGD Offset", "select a sketch or a planar wire to offset first")
            return None
        source_name = sel[0].Name
    panel = OffsetPanel(source_name)
    ACTIVE[:] = [panel]
    FreeCADGui.Control.showDialog(panel)
    return panel


def open_surface_panel(links=None):
    """Open the offset-surface section panel for ``links`` or the selection; returns it (or None)."""
    links = links if links is not None else selection_links()
    if not links:
        show_error("CAGD Offset-surface section", "select faces (or shapes) first")
        return None
    panel = SurfaceSectionPanel(links)
    ACTIVE[:] = [panel]
    FreeCADGui.Control.showDialog(panel)
    return panel
