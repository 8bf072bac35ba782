"""Running a command's recorded ``doCommand`` lines inside one undo transaction.

GUI commands hold no mathematics: they build Python source that calls a public
``make_*`` function of ``freecad_cagd.app`` and hand it to
``FreeCADGui.doCommand``, so the Python console and recorded macros show (and
replay) exactly that call. If any line fails, the transaction is aborted, so
nothing half-made stays in the document, and the message goes to a dialog and
the report view.
"""
import FreeCAD
import FreeCADGui


def show_error(title, message):
    """The message in the report view and, when a main window exists, in a dialog."""
    FreeCAD.Console.PrintError("%s: %s\n" % (title, message))
    try:
        from PySide import QtGui
        QtGui.QMessageBox.critical(FreeCADGui.getMainWindow(), title, message)
    except Exception:  # no Qt application (headless GUI tests still log the error)
        pass


def run_commands(title, lines, doc=None):
    """Execute ``lines`` with ``FreeCADGui.doCommand`` in one transaction named ``title``.

    Returns True on success; on failure aborts the transaction, reports, returns False.
    """
    doc = doc or FreeCAD.ActiveDocument
    if doc is None:
        FreeCADGui.doCommand("App.newDocument()")  # recorded too, so a macro replays it
        doc = FreeCAD.ActiveDocument
    doc.openTransaction(title)
    try:
        for line in lines:
            FreeCADGui.doCommand(line)
        FreeCADGui.doCommand("App.ActiveDocument.recompute()")
    except Exception as exc:
        doc.abortTransaction()
        show_error(title, str(exc))
        return False
    doc.commitTransaction()
    return True
