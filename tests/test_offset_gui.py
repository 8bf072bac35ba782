"""The offset commands in the real FreeCAD GUI under Xvfb: task panels with critical distances,
OK in one undo transaction, undo, replay of the recorded macro lines, and Cancel in the
progress dialog (the transaction aborts)."""
from gui_runner import run_gui


def test_offset_panels_undo_and_macro_replay():
    result = run_gui('''
        import FreeCAD, FreeCADGui
        import freecad_cagd.app
        FreeCADGui.activateWorkbench("CAGDWorkbench")
        known = set(FreeCADGui.listCommands())
        result["registered"] = [c for c in ("CAGD_Offset", "CAGD_OffsetSurfaceSection") if c in known]
        from freecad_cagd.gui import offset_command
        from freecad_cagd.gui.fields import set_length
        doc = FreeCAD.newDocument("OffsetGui")
        die = freecad_cagd.app.make_sample("die", doc)
        section = freecad_cagd.app.make_section(die, normal=(1, 0, 0), levels=[-100.0], doc=doc)
        doc.recompute()
        sketch = freecad_cagd.app.owned_sketches(section)[0]
        before = sorted(o.Name for o in doc.Objects)
        panel = offset_command.open_offset_panel(sketch.Name)
        result["critical"] = panel.critical.toPlainText()
        set_length(panel.distance, 5)
        panel.side.setCurrentIndex(panel.side.findText("left"))
        panel.join.setCurrentIndex(panel.join.findText("round"))
        result["accepted"] = panel.accept()
        result["lines"] = panel.last_lines
        made = [o for o in doc.Objects if o.Name not in before]
        result["made"] = sorted(o.TypeId for o in made)
        feat = [o for o in made if o.TypeId == "Part::FeaturePython"][0]
        result["report"] = list(feat.Report)
        result["geometry"] = len(freecad_cagd.app.owned_sketches(feat)[0].Geometry)
        doc.undo()
        result["after_undo"] = sorted(o.Name for o in doc.Objects)
        # replay the recorded macro lines as a macro would
        scope = {"App": FreeCAD, "FreeCAD": FreeCAD, "Gui": FreeCADGui}
        for line in panel.last_lines:
            exec(line, scope)
        doc.recompute()
        replayed = scope["_cagd_offset"]
        result["replayed_report"] = list(replayed.Report)
        result["replayed_geometry"] = len(freecad_cagd.app.owned_sketches(replayed)[0].Geometry)
        # a bad distance: the transaction is aborted, nothing is made
        bad = offset_command.open_offset_panel(sketch.Name)
        set_length(bad.distance, 0)  # the field refuses negative lengths
        count = len(doc.Objects)
        from PySide import QtCore, QtGui
        seen = []

        def close_dialog():  # the error dialog is modal: read and close it
            w = QtGui.QApplication.activeModalWidget()
            if w is None:
                QtCore.QTimer.singleShot(200, close_dialog)
                return
            seen.append(w.findChild(QtGui.QLabel, "qt_msgbox_label").text() if
                        w.findChild(QtGui.QLabel, "qt_msgbox_label") else w.windowTitle())
            w.close()
        QtCore.QTimer.singleShot(200, close_dialog)
        result["bad_accepted"] = bad.accept()
        result["bad_message"] = seen
        result["bad_count_same"] = len(doc.Objects) == count
        FreeCADGui.Control.closeDialog()
        # the offset-surface section panel
        surf = offset_command.open_surface_panel([(die.Name, [])])
        surf.normal[0].setText("1"); surf.normal[2].setText("0")
        set_length(surf.level, -100)
        set_length(surf.distance, "5 mm")
        result["focal"] = surf.critical.toPlainText()
        names = set(o.Name for o in doc.Objects)
        result["surf_accepted"] = surf.accept()
        new = [o for o in doc.Objects if o.Name not in names]
        result["surf_made"] = sorted(o.TypeId for o in new)
        result["surf_report"] = [o.Report for o in new if o.TypeId == "Part::FeaturePython"][0]
        doc.undo()
        result["surf_undone"] = set(o.Name for o in doc.Objects) == names
        # Cancel pressed in the offset's progress dialog: the transaction aborts, nothing is made
        from gui_helpers import cancel_new_progress_dialogs
        canceller, pressed = cancel_new_progress_dialogs()
        seen = []  # close_dialog now collects the cancel message here
        QtCore.QTimer.singleShot(200, close_dialog)
        names = set(o.Name for o in doc.Objects)
        cancel = offset_command.open_offset_panel(sketch.Name)
        set_length(cancel.distance, 5)
        result["cancel_accepted"] = cancel.accept()
        canceller.stop()
        FreeCADGui.Control.closeDialog()
        result["cancel_pressed"] = pressed
        result["cancel_message"] = seen
        result["cancel_nothing_made"] = set(o.Name for o in doc.Objects) == names
    ''')
    assert "error" not in result, result.get("error")
    assert result["registered"] == ["CAGD_Offset", "CAGD_OffsetSurfaceSection"]
    assert "left: cusps from d =" in result["critical"]
    assert result["accepted"] is True
    assert any("freecad_cagd.app.make_offset(" in line for line in result["lines"])
    assert result["made"] == ["Part::FeaturePython", "Sketcher::SketchObject"]
    assert "1 curves" in result["report"][0] and result["geometry"] >= 1
    assert "CAGDOffset" not in " ".join(result["after_undo"])
    assert result["replayed_report"] == result["report"]
    assert result["replayed_geometry"] == result["geometry"]
    assert result["bad_accepted"] is False and result["bad_count_same"]
    assert any("must be a finite number > 0" in m for m in result["bad_message"])
    assert "face 1: cusps from d =" in result["focal"]
    assert result["surf_accepted"] is True
    assert result["surf_made"] == ["Part::FeaturePython", "Sketcher::SketchObject"]
    assert "1 curves" in result["surf_report"][0]
    assert result["surf_undone"]
    assert result["cancel_pressed"] == ["CAGD offset"]
    assert result["cancel_accepted"] is False and result["cancel_nothing_made"]
    assert any("offset cancelled by the user" in m for m in result["cancel_message"]), result["cancel_message"]
