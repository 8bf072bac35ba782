"""CAGD_CurveTopology in the real FreeCAD GUI under Xvfb: the task panel's accept() creates
the feature and its sketch through recorded doCommand lines in one transaction; undo
removes them; bad input and uncertifiable curves give a dialog and create nothing;
pressing Cancel in the progress dialog leaves the document unchanged and says so."""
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
        feature = sk.TopologyFeature
        kinds = [type(g).__name__ for g in sk.Geometry]
        result["points"] = kinds.count("Point")
        result["curves"] = len(kinds) - kinds.count("Point")
        result["edges"] = len(sk.Shape.Edges)
        result["report"] = json.loads(feature.TopologyReport)["components"]

        result["label"] = panel.report.text()
        result["objects"] = [o.Name for o in doc.Objects]
        doc.undo()
        result["after_undo"] = [o.Name for o in doc.Objects]
        doc.redo()
        result["after_redo"] = [o.Name for o in doc.Objects]
        # parametric: a new polynomial typed into the feature recomputes the sketch
        feature = doc.getObject(panel.sketch_name).TopologyFeature
        feature.Polynomial = "x^2 + y^2 - 1"
        doc.recompute()
        result["edited"] = [type(g).__name__ for g in doc.getObject(panel.sketch_name).Geometry]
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
                          ("x^2 + y^2 - 1", ("a", "1", "0", "1")), ("7", None),
                          ("(x-1/3)^2 + (y-1/7)^2 - 2^(-300)", ("0", "1", "0", "1"))):
            bad.poly.setText(poly)
            bad.use_box.setChecked(box is not None)
            if box:
                for field, value in zip(bad.box, box):
                    field.setText(value)
            outcomes.append(bad.accept())
        result["bad"] = outcomes
        result["after_bad"] = [o.Name for o in doc.Objects]
        # Cancel pressed in the progress dialog as soon as it exists
        from gui_helpers import cancel_new_progress_dialogs
        canceller, pressed = cancel_new_progress_dialogs()
        messages = []
        FreeCAD.Console.PrintMessage = lambda text, _keep=FreeCAD.Console.PrintMessage: (
            messages.append(text), _keep(text))
        cancel = TopologyTaskPanel()
        cancel.poly.setText("(x^2+y^2-1)*(x^2+y^2-4)*(x-y)")
        cancel.use_box.setChecked(False)
        result["cancel_ok"] = cancel.accept()
        canceller.stop()
        timer.stop()
        result["pressed"] = pressed
        result["cancel_label"] = cancel.report.text()
        result["cancel_messages"] = messages
        result["after_cancel"] = [o.Name for o in doc.Objects]
        result["dialogs"] = dialogs
        # without the Qt dialog (a macro run in the GUI): FreeCAD's progress indicator, Esc
        # pressed and FreeCAD's "abort?" question answered Yes cancels; nothing is created
        import freecad_cagd.app.topology_sketch as ts
        import freecad_cagd.app.progress as app_progress
        qt_factory, app_progress.PROGRESS_FACTORY = app_progress.PROGRESS_FACTORY, None
        asked = []

        def press_escape():
            for w in QtGui.QApplication.topLevelWidgets():
                if isinstance(w, QtGui.QMessageBox) and w.isVisible():
                    asked.append(w.text())
                    w.button(QtGui.QMessageBox.Yes).click()
                    return
            target = QtGui.QApplication.focusWidget() or FreeCADGui.getMainWindow()
            QtGui.QApplication.sendEvent(target, QtGui.QKeyEvent(
                QtCore.QEvent.KeyPress, QtCore.Qt.Key_Escape, QtCore.Qt.NoModifier))

        escaper = QtCore.QTimer()
        escaper.timeout.connect(press_escape)
        escaper.start(100)
        try:
            ts.make_topology_sketch("*".join("((x-%d)^2+(y-%d/3)^2-1/5)" % (k, k % 3) for k in range(6)),
                                    tol=1e-5, doc=doc)
            result["escape"] = "finished"
        except ts.TopologyCancelled as exc:
            result["escape"] = str(exc)
        escaper.stop()
        app_progress.PROGRESS_FACTORY = qt_factory
        result["asked"] = asked
        result["after_escape"] = [o.Name for o in doc.Objects]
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
    assert sorted(result["objects"]) == ["CurveTopology", "CurveTopologyFeature"]
    assert result["after_undo"] == []
    assert result["after_redo"] == result["objects"]
    assert result["edited"] == ["ArcOfCircle", "ArcOfCircle"]
    assert result["bad"] == [False] * 5
    assert "unknown variable" in result["dialogs"][0] and "empty box" in result["dialogs"][1]
    assert "could not certify" in result["dialogs"][4] and "Traceback" not in result["dialogs"][4]
    assert result["after_bad"] == result["objects"]
    assert result["cancel_ok"] is False and len(result["pressed"]) == 1
    assert result["after_cancel"] == result["objects"]
    assert "cancelled" in result["cancel_label"]
    assert any("cancelled, nothing was created" in m for m in result["cancel_messages"])
    assert len(result["dialogs"]) == 6 and "cancelled" in result["dialogs"][5]
    assert "cancelled" in result["escape"] and len(result["asked"]) == 1
    assert result["after_escape"] == result["objects"]
    assert result["plane"] is True and result["plane_edges"] == 2
