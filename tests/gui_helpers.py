"""Helpers for the code that ``gui_runner.run_gui`` executes inside FreeCAD's GUI."""


def cancel_new_progress_dialogs():
    """Click Cancel in every ``QProgressDialog`` opened from now on, as a user would.

    Returns ``(timer, pressed)``: stop the timer when done; ``pressed`` collects the
    label of each dialog cancelled."""
    import FreeCADGui
    from PySide import QtCore, QtGui
    window = FreeCADGui.getMainWindow()
    old_dialogs = set(id(w) for w in window.findChildren(QtGui.QProgressDialog))
    pressed = []

    def press_cancel():
        for w in window.findChildren(QtGui.QProgressDialog):
            if id(w) not in old_dialogs and not w.wasCanceled():
                w.findChildren(QtGui.QPushButton)[0].click()
                pressed.append(w.labelText())

    timer = QtCore.QTimer()
    timer.timeout.connect(press_cancel)
    timer.start(0)
    return timer, pressed
