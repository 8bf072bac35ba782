"""The workbench's preferences: ``User parameter:BaseApp/Preferences/Mod/CAGD``.

Written by the preferences page (``gui.preferences_page``) and the task panels
(the values they remember between uses), read here. Nothing here imports Qt.

* ``Tolerance`` (float, mm; 0 = automatic, 1e-7 of the model size): the panels'
  default tolerance;
* ``Preview`` (bool): the panels recompute their 3D preview while values change;
* ``Levels`` (int): how many planes the section panel spreads over the selection;
* ``SectionColor``, ``OffsetColor``, ``PointColor`` (unsigned ``0xRRGGBBAA``, the
  format of FreeCAD's colour preferences): section sketches and the preview, offset
  sketches, isolated and singular points.

``remembered(key, default)``/``remember(key, value)``: a panel's last value of a field
(floats, ints, strings), kept under ``Last<key>``.
"""
import FreeCAD

PATH = "User parameter:BaseApp/Preferences/Mod/CAGD"

DEFAULTS = {
    "Tolerance": 0.0,
    "Preview": True,
    "Levels": 10,
    "SectionColor": 0x1A33CCFF,  # blue
    "OffsetColor": 0xD95900FF,   # orange
    "PointColor": 0xE0001AFF,    # red
}


def group():
    """The parameter group of the workbench."""
    return FreeCAD.ParamGet(PATH)


def tolerance():
    """Default tolerance in mm (None = automatic)."""
    value = group().GetFloat("Tolerance", DEFAULTS["Tolerance"])
    return value if value > 0 else None


def preview():
    """Whether the panels preview live in the 3D view."""
    return group().GetBool("Preview", DEFAULTS["Preview"])


def levels():
    """Default number of section planes (at least 1)."""
    return max(1, group().GetInt("Levels", DEFAULTS["Levels"]))


def packed_color(name):
    """Colour preference ``name`` as FreeCAD stores it, ``0xRRGGBBAA``."""
    return group().GetUnsigned(name, DEFAULTS[name])


def color(name):
    """Colour preference ``name`` as an (r, g, b) tuple of floats in [0, 1]."""
    packed = packed_color(name)
    return tuple(((packed >> shift) & 0xFF) / 255.0 for shift in (24, 16, 8))


def remembered(key, default):
    """The last value of a panel field ``key`` (the type of ``default``), or ``default``."""
    g = group()
    name = "Last" + key
    if isinstance(default, bool):
        return g.GetBool(name, default)
    if isinstance(default, int):
        return g.GetInt(name, default)
    if isinstance(default, float):
        return g.GetFloat(name, default)
    return g.GetString(name, default)


def remember(key, value):
    """Keep ``value`` as the last value of the panel field ``key``."""
    g = group()
    name = "Last" + key
    if isinstance(value, bool):
        g.SetBool(name, value)
    elif isinstance(value, int):
        g.SetInt(name, value)
    elif isinstance(value, float):
        g.SetFloat(name, value)
    else:
        g.SetString(name, str(value))
