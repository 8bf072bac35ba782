"""CAGD_CurveTopology in the real FreeCAD GUI under Xvfb: the task panel's accept() creates
the sketch through recorded doCommand lines in one transaction; undo removes it; bad
input creates nothing."""
from gui_runner import run_gui


def test_curve_topology_panel():
    result = run_gui('''
        import json
        import FreeCADGui
        FreeCADGui.activateWorkbench("CAGDWorkbench")
        result["registered"] = "CAGD_CurveTopology" in FreeCADGui.listCommands()
        doc = FreeCAD.newDocument("TopologyGui")
        from freecad_cagd.gui.topology_command import TopologyTaskPanel
        FreeCADGui.runCommand("CAGD_CurveTopology")
        result["dialog"] = FreeCADGui.Control.activeDialog()
        FreeCADGui.Control.closeDialog()
        panel = TopologyTaskPanel()
        panel.poly.setText("(y^2 - x^2*(x+1))*((x-3)^2 + y^2)")
        panel.use_box.setChecked(True)
        for field, value in zip(panel.box, ("-2", "4", "-2", "2")):
            field.setText(value)
        panel.tol.setText("1e-6")
        result["accepted"] = panel.accept()
        sk = doc.getObject(panel.sketch_name)
        kinds = [type(g).__name__ for g in sk.Geometry]
        result["points"] = kinds.count("Point")
        result["curves"] = len(kinds) - kinds.count("Point")
        result["edges"] = len(sk.Shape.Edges)
        result["report"] = json.loads(sk.TopologyReport)["components"]
        result["label"] = panel.report.text()
        result["objects"] = [o.Name for o in doc.Objects]
        doc.undo()
        result["after_undo"] = [o.Name for o in doc.Objects]
        doc.redo()
        result["after_redo"] = [o.Name for o in doc.Objects]
        # bad input: unknown variable, empty box, bad number -> a dialog, nothing created
        from PySide import QtCore, QtGui
        dialogs = []

        def close_message_boxes():
            for w in QtGui.QApplication.topLevelWidgets():
                if isinstance(w, QtGui.QMessageBox) and w.isVisible():
                    dialogs.append(w.text())
                    w.done(0)

        timer = QtCore.QTimer()
        timer.timeout.connect(close_message_boxes)
        timer.start(50)
        bad = TopologyTaskPanel()
        outcomes = []
        for poly, box in (("x + t", None), ("x^2 + y^2 - 1", ("1", "0", "0", "1")),
                          ("x^2 + y^2 - 1", ("a", "1", "0", "1")), ("7", None)):
            bad.poly.setText(poly)
            bad.use_box.setChecked(box is not None)
            if box:
                for field, value in zip(bad.box, box):
                    field.setText(value)
            outcomes.append(bad.accept())
        result["bad"] = outcomes
        timer.stop()
        result["dialogs"] = dialogs
        result["after_bad"] = [o.Name for o in doc.Objects]
        # the "whole plane" (no box) case: the hyperbola's four ends at infinity
        plane = TopologyTaskPanel()
        plane.poly.setText("x*y - 1")
        plane.use_box.setChecked(False)
        result["plane"] = plane.accept()
        result["plane_edges"] = len(doc.getObject(plane.sketch_name).Shape.Edges)
    ''')
    assert "error" not in result, result.get("error")
    assert result["registered"]
    assert result["dialog"]
    assert result["accepted"] is True
    assert result["points"] == 2 and result["curves"] == 4 and result["edges"] == 4
    assert result["report"] == 2
    assert "2 components" in result["label"]
    assert len(result["objects"]) == 1
    assert result["after_undo"] == []
    assert result["after_redo"] == result["objects"]
    assert result["bad"] == [False, False, False, False]
    assert len(result["dialogs"]) == 4
    assert "unknown variable" in result["dialogs"][0] and "empty box" in result["dialogs"][1]
    assert result["after_bad"] == result["objects"]
    assert result["plane"] is True and result["plane_edges"] == 2
