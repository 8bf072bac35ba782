"""Argument helpers shared by the commands: command-line text read as numbers, then the
checks of ``core.validate`` (finite floats, unit normals, positive values); plane levels
(``--level``, with its old name ``--offset`` as a hidden alias); the JSON points' chord
tolerance (``--points-tol``); output paths."""
import argparse

from freecad_cagd.core import validate
from freecad_cagd.core.errors import InputError


def _number(text, what):
    """A command-line argument (text) as a float; ``InputError`` naming the argument."""
    try:
        return float(text)
    except (TypeError, ValueError, OverflowError):
        raise InputError("%s must be a number, got %r" % (what, text))


def finite(text, what):
    """The argument as a finite float."""
    return validate.finite(_number(text, what), what)


def positive(text, what):
    """The argument as a finite float > 0."""
    return validate.positive(_number(text, what), what)


def unit_normal(components):
    """``--normal NX NY NZ`` normalised (a tuple); ``InputError`` for a zero or non-finite one."""
    return tuple(validate.unit_normal([_number(c, "--normal component") for c in components],
                                      "--normal").tolist())


POINTS_TOL = 1e-4  # default chord tolerance of the JSON/SVG points, relative to the model size


def add_points_tol_argument(parser, what="JSON"):
    parser.add_argument("--points-tol", help="chord tolerance of the %s points (default 1e-4 of the model "
                        "size; 0: points within --tol of the true curve)" % what)


def points_tolerance(text, shape):
    """``--points-tol``, or ``POINTS_TOL`` of the model's bounding-box diagonal."""
    if text is None:
        return POINTS_TOL * shape.BoundBox.DiagonalLength
    value = finite(text, "--points-tol")
    if value < 0:
        raise InputError("--points-tol must be >= 0, got %g" % value)
    return value


def add_level_argument(parser, several):
    """``--level D`` (``several``: ``D [D ...]``), the plane ``n.x = D``; ``--offset`` is its old
    name, kept as a hidden alias."""
    nargs = "+" if several else None
    parser.add_argument("--level", nargs=nargs, metavar="D",
                        help="plane level%s: the plane%s n.x = D (required)" % (("s", "s") if several else ("", "")))
    parser.add_argument("--offset", nargs=nargs, dest="offset_alias", help=argparse.SUPPRESS)


def levels(args):
    """The finite value(s) of ``--level`` (or of its old name ``--offset``, not both)."""
    if args.level is not None and args.offset_alias is not None:
        raise InputError("give --level only (--offset is its old name)")
    given = args.level if args.level is not None else args.offset_alias
    if given is None:
        raise InputError("the plane level is missing: give --level D")
    if isinstance(given, list):
        return [finite(d, "--level") for d in given]
    return finite(given, "--level")


def output_path(path, suffix, what):
    """The real path of an output file ``path`` that must end in ``suffix`` (any case) and be
    writable (``app.files.writable_target``); ``InputError`` otherwise."""
    if not path.lower().endswith(suffix):
        raise InputError("%s: the file name must end in %s" % (path, suffix))
    from freecad_cagd.app.files import writable_target
    return writable_target(path, what)


def write_document(path, name, source, shape, build):
    """The ``--out`` document: a new FreeCAD document holding ``shape`` as a "Source" Part feature
    (labelled after the ``source`` argument), the features ``build(doc, src)`` makes (it returns
    the dict of their names for the JSON), saved to ``path`` atomically and closed."""
    import os

    import FreeCAD
    from freecad_cagd.app.files import save_document
    doc = FreeCAD.newDocument(name)
    try:
        src = doc.addObject("Part::Feature", "Source")
        src.Label = "Source %s" % os.path.basename(source)
        src.Shape = shape
        names = build(doc, src)
        save_document(doc, path)
        return dict(file=path, **names)
    finally:
        FreeCAD.closeDocument(doc.Name)
