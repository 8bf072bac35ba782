"""Progress display and cancel for long computations, without the app layer importing Qt.

``progress_driver(title, total, cancelled, progress=None)`` returns ``(step, stop)``:
``step(done)`` reports ``done`` of ``total`` units and raises ``cancelled(message)``
when the user cancels; ``stop()`` closes the display. What displays it, first found:

1. ``progress(done, total)``, a caller's callback (returning ``False`` cancels);
2. ``PROGRESS_FACTORY(title, total) -> (step(done, total) -> bool, stop())``, installed
   by the GUI (``freecad_cagd.gui.progress``: a Qt dialog with Cancel; False = cancel);
3. FreeCAD's ``Base.ProgressIndicator`` (when present): ``next(True)`` checks for a
   cancel. Measured on FreeCAD 0.20.2: after Esc (and "Yes" in FreeCAD's "abort?"
   question) it raises ``RuntimeError("abort progress indicator")``; FreeCAD 1.x may
   raise ``Base.FreeCADAbort`` (a ``BaseException``): both are caught. It works only
   for the outermost indicator (inside ``doc.recompute()``, which runs its own, ours
   is ignored).

Displays (2 and 3) are shown only for ``total >= 2`` units.
"""
import FreeCAD

PROGRESS_FACTORY = None  # set by the GUI: (title, total) -> (step(done, total) -> bool, stop())


def _nothing(*_args):
    return None


def progress_driver(title, total, cancelled, progress=None, message=None):
    """``(step(done), stop())`` for ``total`` units (see the module docstring).

    ``cancelled``: the exception class raised on cancel, with ``message`` (default
    "<title> cancelled by the user")."""
    total = int(total)
    message = message or "%s cancelled by the user" % title

    def check(going_on):
        if going_on is False:
            raise cancelled(message)

    if progress is not None:
        return (lambda done: check(progress(done, total))), _nothing
    if total < 2:
        return _nothing, _nothing
    if PROGRESS_FACTORY is not None:
        shown, close = PROGRESS_FACTORY(title, total)
        return (lambda done: check(shown(done, total))), close
    base = getattr(FreeCAD, "Base", None)
    if base is None or not hasattr(base, "ProgressIndicator"):
        return _nothing, _nothing
    bar = base.ProgressIndicator()
    bar.start(title, total)
    aborts = (RuntimeError, getattr(base, "FreeCADAbort", RuntimeError))
    advanced = [0]

    def step(done):
        try:
            while advanced[0] < min(int(done), total):
                bar.next(True)
                advanced[0] += 1
        except aborts:
            raise cancelled(message)
    return step, bar.stop
