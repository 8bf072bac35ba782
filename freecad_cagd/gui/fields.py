"""Unit-aware input fields of the task panels: FreeCAD's ``Gui::QuantitySpinBox``.

Made through ``FreeCADGui.UiLoader`` (the widget is C++; Python sees a
``QAbstractSpinBox`` with the properties ``value``, ``rawValue``, ``unit``,
``minimum``), so the user types ``5 mm``, ``0.2 in`` or an expression and the
field shows the value in the user's unit schema. Values read back in mm.
"""
import FreeCAD
import FreeCADGui


def length_field(value, minimum=None, tooltip=None):
    """A length field (mm) holding ``value``; ``minimum`` None = any sign."""
    w = FreeCADGui.UiLoader().createWidget("Gui::QuantitySpinBox")
    w.setProperty("unit", "mm")
    w.setProperty("minimum", -1e12 if minimum is None else float(minimum))
    w.setProperty("maximum", 1e12)
    set_length(w, value)
    if tooltip:
        w.setToolTip(tooltip)
    return w


def set_length(field, value):
    """Put ``value`` (mm, a number or a text such as ``"0.2 in"``) into ``field``."""
    q = FreeCAD.Units.Quantity(value) if isinstance(value, str) else FreeCAD.Units.Quantity(float(value),
                                                                                           FreeCAD.Units.Length)
    field.setProperty("value", q)


def length(field):
    """The value of ``field`` in mm."""
    return float(field.property("rawValue"))


def on_change(field, slot):
    """Call ``slot()`` when the value of a length field changes."""
    field.valueChanged.connect(lambda *_: slot())
