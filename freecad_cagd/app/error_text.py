"""FreeCAD's exceptions as text a person reads.

FreeCAD 0.20 raises C++ exceptions into Python as ``OSError``/``Base.FreeCADError``
whose only argument is a dict (``{'sclassname': 'N4Base13FileExceptionE', 'sErrMsg':
'Error in reading STEP', ...}``): ``freecad_message(exc)`` is the human part of it
(``sErrMsg``, else ``swhat``), or the plain text of any other exception.
"""

FORMATS = {".step": "STEP", ".stp": "STEP", ".iges": "IGES", ".igs": "IGES", ".brep": "BREP",
           ".brp": "BREP", ".fcstd": "FreeCAD document", ".vda": "VDA-FS", ".vdafs": "VDA-FS"}


def freecad_message(exc):
    """The message of ``exc`` without FreeCAD's exception dict around it."""
    args = getattr(exc, "args", ())
    if args and isinstance(args[0], dict):
        info = args[0]
        text = info.get("sErrMsg") or info.get("swhat") or ""
    else:
        text = str(exc)
    return " ".join(text.split()) or type(exc).__name__


def unreadable(path, suffix, exc):
    """One sentence: ``path`` could not be read as its format, and FreeCAD's reason."""
    reason = freecad_message(exc).rstrip(".")
    return "cannot read %s: it is not a valid %s file (%s)" % (path, FORMATS.get(suffix, suffix), reason)


def no_faces(path, suffix):
    """One sentence: ``path`` gave no faces."""
    return ("%s holds no faces: the %s file is empty, damaged or has no surfaces"
            % (path, FORMATS.get(suffix, suffix)))
