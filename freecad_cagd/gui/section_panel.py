"""Task panel of ``CAGD_Section``: plane mode, levels, tolerance, live preview, OK/Cancel.

Modes: normal + levels (a list, mm), start/step/count, or a selected datum plane /
planar face (levels are then distances from it). It opens on planes that cut the
selection: the selected plane's normal, else the axis of the selection's largest
extent, and the preference's number of levels spread over the extent along it
(``app.section_defaults.default_planes``), in start/step/count mode.

Start, step and tolerance are ``Gui::QuantitySpinBox`` fields (``fields``: "5 mm",
"0.2 in"); the tolerance starts at the preference's (0 = automatic), the mode is
remembered between uses (``app.preferences``). *Preview* computes the sections
(``app.section_compute.compute_sections``, Qt progress dialog with Cancel) of the
planes the feature would take (``app.section_planes.plane_family``), shows the
per-plane report and draws the curves in the 3D view (``preview_overlay``: a
temporary Coin node, not a document object); with the preference "Preview" on it
runs on opening and again shortly after each change. Cancel (or Esc) removes the
preview; *OK* (or Enter) records one ``freecad_cagd.app.make_section(...)`` call
with ``doCommand`` in one undo transaction (``transaction.run_commands``); the lines
run are kept in ``last_lines`` (what a recorded macro holds).
"""
import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from freecad_cagd.app import preferences

from . import fields
from .preview_overlay import PREVIEW_DELAY_MS, Overlay
from .transaction import run_commands, show_error


MODES = ("Normal and levels", "Start, step, count", "Selected plane or planar face")


def _numbers(text, what):
    """The numbers in ``text`` (spaces, commas or semicolons between them)."""
    items = [t for t in text.replace(",", " ").replace(";", " ").split() if t]
    if not items:
        raise ValueError("give at least one %s" % what)
    try:
        return [float(t) for t in items]
    except ValueError:
        raise ValueError("%s must be numbers, got %r" % (what, text))


def _lengths(text, what):
    """The lengths in ``text`` in mm: plain numbers are mm, ``2in`` or ``0.5cm`` carry their unit."""
    items = [t for t in text.replace(",", " ").replace(";", " ").split() if t]
    if not items:
        raise ValueError("give at least one %s" % what)
    out = []
    for t in items:
        try:
            q = FreeCAD.Units.Quantity(t)
        except Exception:
            raise ValueError("%s must be lengths such as 5 or 5mm, got %r" % (what, t))
        if str(q.Unit) not in (str(FreeCAD.Units.Unit()), str(FreeCAD.Units.Length)):
            raise ValueError("%s must be lengths, got %r" % (what, t))
        out.append(q.Value)
    return out


def _link_source(links):
    return "[%s]" % ", ".join("(App.ActiveDocument.getObject(%r), %r)" % (name, faces) for name, faces in links)


def command_lines(links, mode, normal, levels, start, step, count, plane, tol, certify=False):
    """The ``doCommand`` lines of one make_section call (pure string building)."""
    args = [_link_source(links)]
    if mode == 2:
        args.append("plane=(App.ActiveDocument.getObject(%r), %r)" % plane)
    else:
        args.append("normal=(%r, %r, %r)" % tuple(float(c) for c in normal))
    if mode == 1:
        args.append("start=%r, step=%r, count=%d" % (float(start), float(step), int(count)))
    else:
        args.append("levels=%r" % [float(d) for d in levels])
    args.append("tol=%r" % (tol,))
    if certify:
        args.append("certify=True")
    return ["import freecad_cagd.app",
            "_cagd_section = freecad_cagd.app.make_section(%s)" % ", ".join(args)]


class SectionPanel:
    """The task panel (``form`` is its widget); ``links`` = [(object name, [faces])]."""

    def __init__(self, links, plane=None):
        self.links = links
        self.plane = plane
        self.last_lines = None
        self.created = None
        self.overlay = Overlay()
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("CAGD plane sections")
        layout = QtGui.QFormLayout(self.form)
        names = ", ".join("%s%s" % (n, (" " + " ".join(f)) if f else "") for n, f in links)
        source = QtGui.QLabel(names or "(nothing selected)")
        source.setWordWrap(True)
        layout.addRow("Source:", source)
        self.mode = QtGui.QComboBox()
        self.mode.addItems(list(MODES))
        self.mode.setSizeAdjustPolicy(QtGui.QComboBox.AdjustToMinimumContentsLengthWithIcon)
        self.mode.setMinimumContentsLength(12)  # long mode names must not widen the task pane
        layout.addRow("Planes:", self.mode)
        self.normal = [QtGui.QLineEdit(v) for v in ("0", "0", "1")]
        row = QtGui.QHBoxLayout()
        for w in self.normal:  # three fields sharing the narrow task pane
            w.setMinimumWidth(40)
            w.setSizePolicy(QtGui.QSizePolicy.Ignored, QtGui.QSizePolicy.Fixed)
            row.addWidget(w)
        layout.addRow("Normal:", row)
        self.levels = QtGui.QLineEdit("0")
        self.levels.setToolTip("Levels d of the planes n.x = d in mm, or with units (5mm, 0.2in); "
                               "distances from the plane in plane mode")
        layout.addRow("Levels:", self.levels)
        self.start = fields.length_field(0.0, tooltip="First level")
        self.step = fields.length_field(1.0, tooltip="Distance between consecutive planes")
        self.count = QtGui.QSpinBox()
        self.count.setRange(1, 100000)
        self.count.setValue(preferences.levels())
        layout.addRow("Start:", self.start)
        layout.addRow("Step:", self.step)
        layout.addRow("Count:", self.count)
        self.plane_label = QtGui.QLabel(self._plane_text())
        self.pick = QtGui.QPushButton("Use selection")
        self.pick.setToolTip("Take the plane from the selected datum plane or planar face")
        self.pick.clicked.connect(self.pick_plane)
        layout.addRow(self.plane_label, self.pick)
        self.tol = fields.length_field(preferences.tolerance() or 0.0, minimum=0.0,
                                       tooltip="Tolerance of the sketch curves (0 = automatic)")
        self.tol.setSpecialValueText("auto")
        layout.addRow("Tolerance:", self.tol)
        self.certify = QtGui.QCheckBox("Certify the curves")
        self.certify.setToolTip("Bound every span's distance to the true curve (Bernstein bounds; slower): "
                                "the report counts the spans certified within the tolerance")
        layout.addRow(self.certify)
        self.preview_button = QtGui.QPushButton("Preview")
        self.preview_button.clicked.connect(self.preview)
        layout.addRow(self.preview_button)
        self.report = QtGui.QPlainTextEdit()
        self.report.setReadOnly(True)
        layout.addRow(self.report)
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.setInterval(PREVIEW_DELAY_MS)
        self.timer.timeout.connect(self.preview)
        self.apply_defaults()
        self.mode.currentIndexChanged.connect(self._update_enabled)
        self._update_enabled()
        for w in self.normal + [self.levels]:
            w.textChanged.connect(self.schedule_preview)
        for w in (self.start, self.step, self.tol):
            fields.on_change(w, self.schedule_preview)
        self.count.valueChanged.connect(self.schedule_preview)
        self.certify.stateChanged.connect(self.schedule_preview)
        self.mode.currentIndexChanged.connect(self.schedule_preview)
        self.schedule_preview()

    # ---------------------------------------------------------------- fields
    def apply_defaults(self):
        """Planes across the selection (``app.section_defaults``): normal, start, step, count."""
        from freecad_cagd.app.section_defaults import default_planes
        from freecad_cagd.core.errors import InputError
        doc = FreeCAD.ActiveDocument
        reference = (doc.getObject(self.plane[0]), self.plane[1]) if self.plane else None
        remembered = preferences.remembered("SectionMode", 1)
        self.mode.setCurrentIndex(2 if self.plane else remembered if remembered in (0, 1) else 1)
        try:
            normal, start, step = default_planes([(doc.getObject(n), f) for n, f in self.links],
                                                 self.count.value(), reference)
        except InputError:
            return
        for w, c in zip(self.normal, normal):
            w.setText("%.12g" % c)
        fields.set_length(self.start, start)
        fields.set_length(self.step, step)
        self.levels.setText(" ".join("%.6g" % (start + k * step) for k in range(self.count.value())))

    def _plane_text(self):
        return "Plane: %s" % ("%s %s" % self.plane if self.plane else "(none)")

    def _update_enabled(self, *_):
        m = self.mode.currentIndex()
        for w in self.normal:
            w.setEnabled(m != 2)
        self.levels.setEnabled(m != 1)
        for w in (self.start, self.step, self.count):
            w.setEnabled(m == 1)
        self.pick.setEnabled(m == 2)

    def pick_plane(self):
        """Take the plane from the current selection (a datum plane or a planar face)."""
        for sel in FreeCADGui.Selection.getSelectionEx():
            faces = [n for n in sel.SubElementNames if n.startswith("Face")]
            self.plane = (sel.Object.Name, faces[0] if faces else "")
        self.plane_label.setText(self._plane_text())
        self.schedule_preview()

    def values(self):
        """The panel's values (mode, normal, levels, start, step, count, plane, tol); ValueError if bad."""
        mode = self.mode.currentIndex()
        normal = _numbers(" ".join(w.text() for w in self.normal), "normal components")
        if len(normal) != 3:
            raise ValueError("the normal needs three numbers")
        levels = _lengths(self.levels.text(), "levels") if mode != 1 else None
        start = step = None
        if mode == 1:
            start, step = fields.length(self.start), fields.length(self.step)
        if mode == 2 and not self.plane:
            raise ValueError("select a datum plane or a planar face and press 'Use selection'")
        tol = fields.length(self.tol) or None
        return mode, normal, levels, start, step, self.count.value(), self.plane, tol

    # ---------------------------------------------------------------- preview
    def schedule_preview(self, *_):
        """Preview again once the user pauses (when the preference "Preview" is on)."""
        if preferences.preview():
            self.timer.start()

    def preview(self):
        """Compute the sections, show the report and draw them in the 3D view; returns the report text.

        The planes come from ``section_planes.plane_family``, the rule the feature uses."""
        from freecad_cagd.app.section_compute import SectionCancelled, compute_sections
        from freecad_cagd.app.section_feature import report_line
        from freecad_cagd.app.section_planes import plane_family
        from freecad_cagd.app.sources import resolve_source, source_faces
        from freecad_cagd.core.errors import InputError
        from .progress import qt_progress
        self.timer.stop()
        try:
            mode, normal, levels, start, step, count, plane, tol = self.values()
            doc = FreeCAD.ActiveDocument
            links = resolve_source([(doc.getObject(n), f) for n, f in self.links])
            reference = (doc.getObject(plane[0]), plane[1]) if mode == 2 else None
            normal, levels = plane_family(normal, levels, start, step, count, reference)
            bar, stop = qt_progress("CAGD section preview", len(levels) + 1)
            try:
                sections = compute_sections(source_faces(links), normal, levels, tol=tol, progress=bar,
                                            certify=self.certify.isChecked())
            finally:
                stop()
        except SectionCancelled:
            self.report.setPlainText("preview cancelled")
            return self.report.toPlainText()
        except (ValueError, InputError) as exc:
            self.overlay.clear()
            self.report.setPlainText("cannot preview: %s" % exc)
            return None
        self.report.setPlainText("\n".join(report_line(s) for s in sections))
        curves = [c.points for s in sections for c in s.components if c.kind != "point"]
        points = [c.points[0] for s in sections for c in s.components if c.kind == "point"]
        points += [p for s in sections for p in s.singular_points]
        self.overlay.show(curves, points, preferences.color("SectionColor"), preferences.color("PointColor"))
        return self.report.toPlainText()

    # ---------------------------------------------------------------- OK / Cancel
    def accept(self):
        """Create the feature through recorded doCommand lines; True when done."""
        self.timer.stop()
        try:
            mode, normal, levels, start, step, count, plane, tol = self.values()
        except ValueError as exc:
            show_error("CAGD Section", str(exc))
            return False
        doc = FreeCAD.ActiveDocument
        before = set(o.Name for o in doc.Objects)
        self.last_lines = command_lines(self.links, mode, normal, levels, start, step, count, plane, tol,
                                        self.certify.isChecked())
        if not run_commands("CAGD Section", self.last_lines, doc=doc):
            return False
        if mode != 2:
            preferences.remember("SectionMode", mode)
        self.created = [o.Name for o in doc.Objects if o.Name not in before]
        self.overlay.clear()
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        self.timer.stop()
        self.overlay.clear()
        FreeCADGui.Control.closeDialog()
        return True

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)
