"""CAGD_Section in the real FreeCAD GUI under Xvfb: task panel, sketches, undo, macro replay."""
from gui_runner import run_gui

BICUBIC_FACE_SELECTED = '''
        import FreeCADGui
        FreeCADGui.activateWorkbench("CAGDWorkbench")
        from freecad_cagd.gui.sample_command import load_sample
        load_sample("bicubic")
        doc = App.ActiveDocument
        src = doc.Objects[0]
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(src, "Face1")
'''  # the first lines of a GUI test body: the bicubic sample's face selected


def test_section_command_panel_undo_and_replay():
    result = run_gui(BICUBIC_FACE_SELECTED + '''
        from freecad_cagd.app.ownership import owned_sketches
        result["active"] = FreeCADGui.Command.get("CAGD_Section").isActive() if hasattr(FreeCADGui, "Command") else None
        FreeCADGui.runCommand("CAGD_Section")
        from freecad_cagd.gui import section_command
        panel = section_command.ACTIVE[0]
        panel.mode.setCurrentIndex(1)
        for w, c in zip(panel.normal, "001"):  # the panel opens on the longest axis: ask for z
            w.setText(c)
        from freecad_cagd.gui.fields import set_length
        set_length(panel.start, -0.3)
        set_length(panel.step, "0.2 mm")
        panel.count.setValue(4)
        set_length(panel.tol, 1e-6)
        result["preview"] = panel.preview()
        result["ok"] = panel.accept()
        result["lines"] = panel.last_lines
        result["objects"] = sorted(o.TypeId for o in doc.Objects)
        feature = [o for o in doc.Objects if o.TypeId == "Part::FeaturePython"][0]
        result["report"] = list(feature.Report)
        result["geometry"] = [sk.GeometryCount for sk in owned_sketches(feature)]
        result["dialog_closed"] = FreeCADGui.Control.activeDialog() is False
        doc.undo()
        result["after_undo"] = sorted(o.TypeId for o in doc.Objects)
        # replay the recorded lines (what a recorded macro holds)
        for line in panel.last_lines:
            FreeCADGui.doCommand(line)
        doc.recompute()
        replayed = [o for o in doc.Objects if o.TypeId == "Part::FeaturePython"][0]
        result["replay_report"] = list(replayed.Report)
        result["replay_geometry"] = [sk.GeometryCount for sk in owned_sketches(replayed)]
        # plane mode: a planar face picked from the selection, offsets relative to it
        import Part
        cutter = doc.addObject("Part::Feature", "Cutter")
        cutter.Shape = Part.makePlane(1, 1, App.Vector(0, 0, 0.1), App.Vector(0, 0, 1))
        doc.recompute()
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(src, "Face1")
        by_plane = section_command.open_panel()
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(cutter, "Face1")
        by_plane.pick_plane()
        by_plane.mode.setCurrentIndex(2)
        by_plane.levels.setText("0 0.1")
        result["plane_ok"] = by_plane.accept()
        result["plane_lines"] = by_plane.last_lines
        planed = doc.getObject([n for n in by_plane.created if n.startswith("CAGDSection")][0])
        result["plane_report"] = [r.split(":")[0] for r in planed.Report]
        # bad input in the panel: message, nothing created (error dialogs recorded, not shown)
        from PySide import QtGui
        messages = []
        QtGui.QMessageBox.critical = lambda parent, title, text, *a: messages.append(text)
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(src, "Face1")
        before = len(doc.Objects)
        bad = section_command.open_panel()
        bad.mode.setCurrentIndex(0)
        for w in bad.normal:
            w.setText("0")
        bad.levels.setText("0.1")
        result["bad_ok"] = bad.accept()
        result["bad_count"] = len(doc.Objects) - before
        result["messages"] = messages
        bad.reject()
        # Cancel in the progress dialog (pressed at once): preview says so, OK leaves nothing
        QtGui.QProgressDialog.wasCanceled = lambda self: True
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(src, "Face1")
        before = sorted(o.Name for o in doc.Objects)
        cancelled = section_command.open_panel()
        cancelled.mode.setCurrentIndex(1)
        for w, c in zip(cancelled.normal, "001"):
            w.setText(c)
        set_length(cancelled.start, -0.5)
        set_length(cancelled.step, 0.01)
        cancelled.count.setValue(100)
        result["cancel_preview"] = cancelled.preview()
        result["cancel_ok"] = cancelled.accept()
        result["cancel_same"] = sorted(o.Name for o in doc.Objects) == before
        result["cancel_messages"] = messages[1:]
        cancelled.reject()
    ''')
    assert "error" not in result, result.get("error")
    assert result["ok"] is True
    assert result["dialog_closed"]
    assert len(result["preview"].splitlines()) == 4 and "level = -0.3" in result["preview"]
    assert any("make_section(" in line and "count=4" in line for line in result["lines"])
    assert result["objects"].count("Sketcher::SketchObject") == 4
    assert all(g >= 1 for g in result["geometry"])
    assert result["after_undo"] == ["Part::Feature"]
    assert result["replay_report"] == result["report"]
    assert result["replay_geometry"] == result["geometry"]
    assert result["plane_ok"] is True
    assert any("plane=(App.ActiveDocument.getObject('Cutter'), 'Face1')" in l for l in result["plane_lines"])
    assert result["plane_report"] == ["level = 0.1", "level = 0.2"]
    assert result["bad_ok"] is False and result["bad_count"] == 0
    assert any("zero vector" in m for m in result["messages"])
    assert result["cancel_preview"] == "preview cancelled"
    assert result["cancel_ok"] is False and result["cancel_same"]
    assert any("cancelled" in m for m in result["cancel_messages"])


def test_section_panel_certify_checkbox_records_certify_and_the_report_counts_spans():
    result = run_gui(BICUBIC_FACE_SELECTED + '''
        from freecad_cagd.gui import section_command
        panel = section_command.open_panel()
        panel.mode.setCurrentIndex(0)
        for w, c in zip(panel.normal, "001"):
            w.setText(c)
        panel.levels.setText("0.1")
        panel.certify.setChecked(True)
        result["preview"] = panel.preview()
        result["ok"] = panel.accept()
        result["lines"] = panel.last_lines
        feature = [o for o in doc.Objects if o.TypeId == "Part::FeaturePython"][0]
        result["certify"] = feature.Certify
        result["report"] = list(feature.Report)
        doc.undo()
        result["after_undo"] = sorted(o.TypeId for o in doc.Objects)
    ''')
    assert "error" not in result, result.get("error")
    assert result["ok"] is True and result["certify"] is True
    assert "certified within the tolerance (a bound over each whole span" in result["preview"]
    assert any("make_section(" in line and "certify=True" in line for line in result["lines"])
    assert all("certified within the tolerance (a bound over each whole span" in r for r in result["report"])
    assert result["after_undo"] == ["Part::Feature"]
