"""The GUI's progress display: a ``QProgressDialog`` with Cancel for ``app.progress``.

Importing this module (``InitGui.py`` does, next to ``gui.view_providers``)
installs :func:`qt_progress` as ``freecad_cagd.app.progress.PROGRESS_FACTORY``, so
every long app computation run in the GUI shows it. ``CANCELLED`` is non-empty after
the user pressed Cancel in one (commands clear it before they run, so they can say why
a transaction was aborted).
"""
import FreeCADGui

from freecad_cagd.app import progress

CANCELLED = []


def qt_progress(title, total):
    """``(step(done, total) -> bool, stop())`` around a window-modal ``QProgressDialog``
    with Cancel (``step`` returns False once Cancel was pressed)."""
    from PySide import QtCore, QtGui
    dialog = QtGui.QProgressDialog(title, "Cancel", 0, int(total), FreeCADGui.getMainWindow())
    dialog.setWindowModality(QtCore.Qt.WindowModal)
    dialog.setMinimumDuration(300)

    def step(done, _total):
        dialog.setValue(int(done))
        QtGui.QApplication.processEvents()
        if dialog.wasCanceled():
            CANCELLED.append(title)
            return False
        return True

    return step, dialog.close


progress.PROGRESS_FACTORY = qt_progress
