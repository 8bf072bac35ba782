"""What a user meets in the real FreeCAD GUI (under Xvfb): labels that keep their numbers,
section-panel defaults that cut the die at once, a preview removed by Cancel or Esc, Enter for
OK, lengths with units in the property editor, and the preferences page read back."""
import pytest

from gui_runner import run_gui

_KEYS = '''
        from PySide import QtCore, QtGui
        def press(widget, key):
            QtGui.QApplication.sendEvent(widget, QtGui.QKeyEvent(QtCore.QEvent.KeyPress, key, QtCore.Qt.NoModifier))
            FreeCADGui.updateGui()
'''


def test_panel_defaults_preview_cancel_escape_enter_and_labels():
    result = run_gui(_KEYS + '''
        import freecad_cagd.app as cagd
        from freecad_cagd.app import preferences
        from freecad_cagd.gui import section_command, offset_command
        from freecad_cagd.gui.fields import set_length
        from freecad_cagd.gui.preview_overlay import preview_nodes
        FreeCADGui.activateWorkbench("CAGDWorkbench")
        preferences.group().SetInt("Levels", 10)
        preferences.group().SetBool("Preview", True)
        doc = App.newDocument("Citizen")
        die = cagd.make_sample("die", doc)
        doc.recompute()
        view = FreeCADGui.ActiveDocument.ActiveView
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(die)
        FreeCADGui.runCommand("CAGD_Section")
        panel = section_command.ACTIVE[0]
        result["normal"] = [w.text() for w in panel.normal]
        result["mode"] = panel.mode.currentIndex()
        result["count"] = panel.count.value()
        result["report"] = panel.preview()  # Preview at once, nothing typed
        result["nodes_previewed"] = preview_nodes(view)
        press(panel.start, QtCore.Qt.Key_Escape)  # Esc = Cancel
        result["nodes_after_escape"] = preview_nodes(view)
        result["dialog_after_escape"] = bool(FreeCADGui.Control.activeDialog())
        # the live preview: a change is previewed after a pause, Cancel removes it
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(die)
        live = section_command.open_panel()
        live.count.setValue(3)
        deadline = QtCore.QTime.currentTime().addSecs(60)
        while preview_nodes(view) == 0 and QtCore.QTime.currentTime() < deadline:
            FreeCADGui.updateGui()
        result["live_nodes"] = preview_nodes(view)
        result["live_report_lines"] = len(live.report.toPlainText().splitlines())
        live.reject()
        result["nodes_after_cancel"] = preview_nodes(view)
        # Enter = OK: two sections at the same level
        made = []
        for _ in range(2):
            FreeCADGui.Selection.clearSelection()
            FreeCADGui.Selection.addSelection(die)
            p = section_command.open_panel()
            FreeCADGui.updateGui()  # shown, as when a user types
            p.mode.setCurrentIndex(0)
            p.levels.setText("-100")
            names = set(o.Name for o in doc.Objects)
            press(p.levels, QtCore.Qt.Key_Return)
            made.append([o for o in doc.Objects if o.Name not in names and o.TypeId == "Part::FeaturePython"][0])
        result["nodes_after_ok"] = preview_nodes(view)
        sketches = [cagd.owned_sketches(f)[0] for f in made]
        result["section_labels"] = [f.Label for f in made] + [s.Label for s in sketches]
        # two offsets at the same distance, through the offset panel
        offsets = []
        for sk in sketches:
            op = offset_command.open_offset_panel(sk.Name)
            set_length(op.distance, "5 mm")
            names = set(o.Name for o in doc.Objects)
            result.setdefault("offset_ok", []).append(op.accept())
            offsets += [o for o in doc.Objects if o.Name not in names]
        result["offset_labels"] = [o.Label for o in offsets]
        result["tree_children"] = [[c.Label for c in f.ViewObject.Proxy.claimChildren()] for f in made]
        result["remembered_distance"] = preferences.remembered("OffsetDistance", 0.0)
    ''')
    assert "error" not in result, result.get("error")
    # defaults on the die: the longest axis (x), 10 levels spread over it, curves on every plane
    assert [float(t) for t in result["normal"]] == [1.0, 0.0, 0.0]
    assert result["mode"] == 1 and result["count"] == 10
    lines = result["report"].splitlines()
    assert len(lines) == 10
    assert all(" 0 curves" not in line and "misses" not in line for line in lines), lines
    assert result["nodes_previewed"] == 1
    assert result["nodes_after_escape"] == 0 and result["dialog_after_escape"] is False
    assert result["live_nodes"] == 1 and result["live_report_lines"] == 3
    assert result["nodes_after_cancel"] == 0
    assert result["nodes_after_ok"] == 0
    labels = result["section_labels"]
    assert len(set(labels)) == 4
    assert all("x = -100 mm (Sample die)" in label for label in labels), labels
    assert result["offset_ok"] == [True, True]
    offsets = result["offset_labels"]
    assert len(offsets) == 4 and len(set(offsets)) == 4
    assert all(label.startswith(("Offset 5 mm both (", "Offset sketch 5 mm both (")) for label in offsets)
    assert all("x = -100 mm" in label for label in offsets), offsets
    assert all(len(children) == 1 and children[0].startswith("Section sketch x = -100 mm")
               for children in result["tree_children"])
    assert result["remembered_distance"] == 5.0


def test_units_in_the_property_editor_and_preferences_read_back():
    result = run_gui('''
        import freecad_cagd.app as cagd
        from freecad_cagd.app import preferences
        from freecad_cagd.gui import section_command
        from freecad_cagd.gui.fields import set_length
        from freecad_cagd.gui.preferences_page import PreferencesPage
        from PySide import QtCore, QtGui
        FreeCADGui.activateWorkbench("CAGDWorkbench")
        # the preferences page: change every field, save, read back
        page = PreferencesPage()
        set_length(page.tolerance, "0.001 mm")
        page.preview.setChecked(False)
        page.levels.setValue(4)
        page.colours["SectionColor"].setProperty("color", QtGui.QColor(0, 128, 255))
        page.colours["OffsetColor"].setProperty("color", QtGui.QColor(255, 0, 0))
        page.colours["PointColor"].setProperty("color", QtGui.QColor(0, 255, 0))
        page.saveSettings()
        g = App.ParamGet("User parameter:BaseApp/Preferences/Mod/CAGD")
        result["stored"] = [g.GetFloat("Tolerance"), g.GetBool("Preview"), g.GetInt("Levels"),
                            g.GetUnsigned("SectionColor"), g.GetUnsigned("OffsetColor"), g.GetUnsigned("PointColor")]
        again = PreferencesPage()
        result["page_again"] = [again.tolerance.property("rawValue"), again.preview.isChecked(),
                                again.levels.value(), again.colours["SectionColor"].property("color").name()]
        # the features and panels read them
        doc = App.newDocument("Units")
        die = cagd.make_sample("die", doc)
        doc.recompute()
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(die)
        panel = section_command.open_panel()
        result["panel"] = [panel.count.value(), panel.tol.property("rawValue"), panel.timer.isActive()]
        panel.mode.setCurrentIndex(1)
        result["ok"] = panel.accept()
        section = [o for o in doc.Objects if o.TypeId == "Part::FeaturePython"][0]
        sketch = cagd.owned_sketches(section)[0]
        result["sketch_colour"] = list(sketch.ViewObject.LineColor)[:3]
        result["point_colour"] = list(sketch.ViewObject.PointColor)[:3]
        offset = cagd.make_offset(sketch, 2.5, doc=doc)
        result["offset_colour"] = list(cagd.owned_sketches(offset)[0].ViewObject.LineColor)[:3]
        # the property editor shows lengths with their unit
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(offset)
        until = QtCore.QTime.currentTime().addMSecs(1500)  # the property view updates on a timer
        while QtCore.QTime.currentTime() < until:
            FreeCADGui.updateGui()
        shown = {}
        for tree in FreeCADGui.getMainWindow().findChildren(QtGui.QTreeView):
            model = tree.model()
            if model is None:
                continue
            def rows(parent):
                for r in range(model.rowCount(parent)):
                    yield model.index(r, 0, parent)
            todo = [QtCore.QModelIndex()]
            while todo:
                parent = todo.pop()
                for idx in rows(parent):
                    name = idx.data()
                    value = model.index(idx.row(), 1, parent).data()
                    if name in ("Distance", "Tolerance"):
                        shown[name] = str(value)
                        shown[name + " tip"] = str(idx.data(QtCore.Qt.ToolTipRole))
                    todo.append(idx)
        result["shown"] = shown
        preferences.group().SetBool("Preview", True)
    ''')
    assert "error" not in result, result.get("error")
    tol, preview, levels, section, offset, point = result["stored"]
    assert abs(tol - 0.001) < 1e-12 and preview is False and levels == 4
    assert section == 0x0080FFFF and offset == 0xFF0000FF and point == 0x00FF00FF
    assert result["page_again"][:3] == [0.001, False, 4] and result["page_again"][3] == "#0080ff"
    assert result["panel"] == [4, 0.001, False]  # levels and tolerance from the page; no live preview
    assert result["ok"] is True
    assert all(abs(a - b) < 0.01 for a, b in zip(result["sketch_colour"], (0, 128 / 255, 1)))
    assert all(abs(a - b) < 0.01 for a, b in zip(result["point_colour"], (0, 1, 0)))
    assert all(abs(a - b) < 0.01 for a, b in zip(result["offset_colour"], (1, 0, 0)))
    assert result["shown"]["Distance"] == "2.50 mm", result["shown"]
    assert result["shown"]["Tolerance"].endswith("mm"), result["shown"]
    assert "Offset distance" in result["shown"]["Distance tip"]


def test_offset_panel_live_preview_is_the_offset_and_goes_with_cancel():
    """The offset panel draws the trimmed offset it would make: two curves for both sides of a
    box's square section (side 2.5), every drawn point at distance d = 0.5 from the section
    curve (OCC's distToShape, in the plane) except the sharp joins' miter corners at d sqrt(2),
    the closed-form lengths 4 (a - 2d) = 6 and 4 (a + 2d) = 14, the same as the feature OK
    makes; Cancel removes the drawing and leaves the document as it was."""
    result = run_gui('''
        import numpy as np
        import Part
        import freecad_cagd.app as cagd
        from freecad_cagd.gui import offset_command
        from freecad_cagd.gui.fields import set_length
        from freecad_cagd.gui.preview_overlay import preview_nodes
        FreeCADGui.activateWorkbench("CAGDWorkbench")
        doc = App.newDocument("OffsetPreview")
        box = doc.addObject("Part::Box", "Box")
        box.Length = box.Width = box.Height = 2.5
        doc.recompute()
        section = cagd.make_section(box, (0, 0, 1), levels=[1.0])
        sketch = cagd.owned_sketches(section)[0]
        view = FreeCADGui.ActiveDocument.ActiveView
        panel = offset_command.open_offset_panel(sketch.Name)
        set_length(panel.distance, "0.5 mm")
        panel.side.setCurrentIndex(panel.side.findText("both"))
        result["drawn"] = panel.preview()
        curves, points = panel.preview_curves()
        source = sketch.Shape
        result["distances"] = [source.distToShape(Part.Vertex(App.Vector(*p)))[0] for c in curves for p in c[::7]]
        result["z"] = sorted(set(round(float(z), 9) for c in curves for z in c[:, 2]))
        result["lengths"] = sorted(float(np.linalg.norm(np.diff(c, axis=0), axis=1).sum()) for c in curves)
        result["nodes"] = preview_nodes(view)
        result["made"] = len(doc.Objects)
        panel.reject()
        result["nodes_after_cancel"] = preview_nodes(view)
        result["after_cancel"] = len(doc.Objects)
        feature = cagd.make_offset(sketch, 0.5, side="both")
        result["feature_lengths"] = sorted(w.Length for w in cagd.owned_sketches(feature)[0].Shape.Wires)
    ''')
    assert "error" not in result, result.get("error")
    assert result["drawn"] == 2 and result["nodes"] == 1 and result["nodes_after_cancel"] == 0
    assert result["distances"] and all(min(abs(d - 0.5), abs(d - 0.5 * 2 ** 0.5)) < 1e-5
                                       for d in result["distances"])
    assert result["z"] == [1.0]
    assert result["lengths"] == pytest.approx([6.0, 14.0], rel=1e-9)
    assert all(abs(a - b) < 1e-6 * b for a, b in zip(result["lengths"], result["feature_lengths"]))
    assert result["after_cancel"] == result["made"]


def test_offset_surface_panel_previews_the_ball_centre_path():
    """The offset-surface panel draws the ball-centre curve: on a sphere of radius 2 with a
    ball of radius 0.5 outside, the plane z = 1 meets the offset sphere (radius 2.5) in a
    circle of radius sqrt(2.5^2 - 1) = 2.2913 (closed form); Cancel removes the drawing."""
    result = run_gui('''
        import math
        import numpy as np
        import Part
        from freecad_cagd.gui import offset_command
        from freecad_cagd.gui.fields import set_length
        from freecad_cagd.gui.preview_overlay import preview_nodes
        FreeCADGui.activateWorkbench("CAGDWorkbench")
        doc = App.newDocument("BallPreview")
        ball = doc.addObject("Part::Sphere", "Sphere")
        ball.Radius = 2
        doc.recompute()
        view = FreeCADGui.ActiveDocument.ActiveView
        panel = offset_command.open_surface_panel([(ball.Name, [])])
        for w, v in zip(panel.normal, ("0", "0", "1")):
            w.setText(v)
        set_length(panel.level, "1 mm")
        set_length(panel.distance, "0.5 mm")
        panel.side.setCurrentIndex(panel.side.findText("front"))
        result["drawn"] = panel.preview()
        curves, _ = panel.preview_curves()
        pts = np.vstack(curves)
        result["radius_error"] = float(np.max(np.abs(np.hypot(pts[:, 0], pts[:, 1]) - math.sqrt(2.5 ** 2 - 1))))
        result["z_error"] = float(np.max(np.abs(pts[:, 2] - 1)))
        result["nodes"] = preview_nodes(view)
        panel.reject()
        result["nodes_after_cancel"] = preview_nodes(view)
    ''')
    assert "error" not in result, result.get("error")
    assert result["drawn"] >= 1 and result["nodes"] == 1 and result["nodes_after_cancel"] == 0
    assert result["radius_error"] < 1e-5 and result["z_error"] < 1e-9
