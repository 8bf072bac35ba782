"""Output files written safely: checked target, temporary file in the target's folder, rename.

``writable_target(path, what)`` resolves symbolic links and refuses (``InputError``,
naming the problem) a target that is a directory, a device, a FIFO or socket, in a
missing or read-only folder, or an existing file that cannot be replaced.
``write_atomic(path, write)`` calls ``write(temporary_path)`` and then
``os.replace``-s the result onto the target, so a failure leaves the old file (or
nothing) and never a half-written one. ``save_document(doc, path)`` does the same
for a FreeCAD document: it is saved under a new temporary name (so FreeCAD makes no
``.FCStd1`` backup) and renamed.
"""
import os
import stat
import tempfile

from freecad_cagd.core.errors import InputError


def writable_target(path, what="output file"):
    """The real path to write ``path`` to (links followed); ``InputError`` when it cannot be."""
    if not isinstance(path, str) or not path.strip():
        raise InputError("%s: no file name given" % what)
    real = os.path.realpath(os.path.expanduser(path))
    try:
        mode = os.stat(real).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as exc:
        raise InputError("%s %s cannot be written: %s" % (what, path, exc.strerror or exc))
    if mode is not None:
        if stat.S_ISDIR(mode):
            raise InputError("%s %s is a directory" % (what, path))
        if not stat.S_ISREG(mode):
            raise InputError("%s %s is not a regular file" % (what, path))
    folder = os.path.dirname(real) or "."
    if not os.path.isdir(folder):
        raise InputError("%s %s cannot be written: folder %s does not exist" % (what, path, folder))
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError("%s %s cannot be written: folder %s is not writable" % (what, path, folder))
    if mode is not None and not os.access(real, os.W_OK):
        raise InputError("%s %s cannot be written: the file is read-only" % (what, path))
    return real


def write_atomic(path, write, what="output file"):
    """Write ``path`` through ``write(temporary_path)`` and a rename; returns the real path."""
    real = writable_target(path, what)
    folder, name = os.path.split(real)
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=".%s." % name, suffix=os.path.splitext(name)[1], dir=folder)
        os.close(fd)
        os.unlink(tmp)  # writers such as FreeCAD's saveAs want to create the file themselves
        write(tmp)
        if not os.path.isfile(tmp):
            raise InputError("%s %s cannot be written: nothing was produced" % (what, path))
        if os.path.exists(real):
            os.chmod(tmp, stat.S_IMODE(os.stat(real).st_mode))
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, real)
    except InputError:
        raise
    except Exception as exc:  # OSError, or FreeCAD's own exceptions from saveAs
        raise InputError("%s %s cannot be written: %s" % (what, path, _reason(exc)))
    finally:
        if tmp is not None and os.path.lexists(tmp):
            os.unlink(tmp)
    return real


def _reason(exc):
    """The human part of an exception: ``strerror`` of an OSError, FreeCAD's ``sErrMsg``."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    arg = exc.args[0] if exc.args else None
    if isinstance(arg, dict):
        return arg.get("sErrMsg") or arg.get("swhat") or type(exc).__name__
    return str(exc) or type(exc).__name__


def write_text(path, text, what="output file"):
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
    return write_atomic(path, write, what)


def save_document(doc, path):
    """Save the FreeCAD document ``doc`` to ``path`` atomically, with no backup file."""
    return write_atomic(path, doc.saveAs, "document")
