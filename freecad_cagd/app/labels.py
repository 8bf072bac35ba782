"""Labels of the features and their sketches: the quantity, its value with unit, the source.

FreeCAD keeps labels unique by rewriting a duplicate label's trailing digits
("Offset d=5" twice gives "Offset d=006"), so a label ending in its number ends up
naming the wrong value. Every label made here ends in a non-digit: the source's
label in parentheses, e.g. ``Section x = -100 mm (Sample die)``, ``Offset 5 mm both
(Section sketch z = 40 mm (Sample die))``. A duplicate then only gets ``001``
appended after the parenthesis, and the value it shows stays its own.

* ``length(v)``: a length in mm (``%.6g``, so 5 and 5.000001 stay apart);
* ``plane(normal, level)``: ``x = 5 mm`` for an axis normal, ``0.6x + 0.8y = 5 mm``
  otherwise (the plane ``n.x = level``);
* ``source_of(objects)``: the first source's label, ``+ N more`` for the others;
* ``relabel(obj, text)``: set ``obj.Label`` unless the user renamed it (a label is
  ours while it is the last automatic one, kept in ``AutoLabel``, maybe with the
  digits FreeCAD appends to a duplicate).
"""
from .translate import tip

AXES = "xyz"
AUTO = "AutoLabel"


def number(v):
    """``v`` with up to 6 significant digits (``-0`` printed as ``0``)."""
    return "%.6g" % (float(v) + 0.0)


def length(v):
    """A length: ``5 mm``, ``-100 mm``, ``0.25 mm``."""
    return "%s mm" % number(v)


def plane(normal, level):
    """The plane ``n.x = level`` as text: ``x = -100 mm`` or ``0.6x + 0.8y = 5 mm``."""
    n = [float(c) for c in normal]
    axis = [k for k, c in enumerate(n) if abs(c) > 1e-12]
    if len(axis) == 1:
        k = axis[0]
        return "%s = %s" % (AXES[k], length(level if n[k] > 0 else -level))
    terms = []
    for k in axis:
        c = n[k]
        sign = "-" if c < 0 else "+"
        terms.append("%s %s%s" % (sign, "%.4g" % abs(c), AXES[k]))
    text = " ".join(terms)
    text = text[2:] if text.startswith("+ ") else "-" + text[2:]
    return "%s = %s" % (text, length(level))


def levels(normal, values):
    """A family of planes: one plane, or ``x = -380 mm ... 0 mm (10 levels)``."""
    values = list(values)
    if len(values) == 1:
        return plane(normal, values[0])
    first, last = plane(normal, values[0]), length(values[-1])
    return "%s ... %s, %d levels" % (first, last, len(values))


def source_of(objects):
    """``Label`` of the first of ``objects`` (``+ N more`` when there are others)."""
    labels = list(dict.fromkeys(getattr(o, "Label", str(o)) for o in objects if o is not None))
    if not labels:
        return "no source"
    return labels[0] + (" + %d more" % (len(labels) - 1) if len(labels) > 1 else "")


def shortened(text, most=40):
    """``text`` cut to ``most`` characters (``...`` marks a cut)."""
    return text if len(text) <= most else text[:most - 3] + "..."


def with_source(text, objects):
    """``text (source)``: ends in a parenthesis, never in a digit."""
    return "%s (%s)" % (text, source_of(objects))


def is_automatic(label, last):
    """True when ``label`` is ``last`` or ``last`` with the digits FreeCAD appends to a duplicate."""
    return label == last or (label.startswith(last) and label[len(last):].isdigit())


def relabel(obj, text):
    """Give ``obj`` the automatic label ``text`` unless the user renamed it since the last one."""
    if AUTO not in obj.PropertiesList:
        obj.addProperty("App::PropertyString", AUTO, "Base", tip("The label this object last got automatically"))
        obj.setEditorMode(AUTO, 2)
    last = getattr(obj, AUTO)
    if last and not is_automatic(obj.Label, last):
        return  # renamed by the user: keep theirs
    if text != last or not is_automatic(obj.Label, text):
        obj.Label = text
        setattr(obj, AUTO, text)
