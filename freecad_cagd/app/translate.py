"""``QT_TRANSLATE_NOOP`` for the document side, which never imports Qt (Draft's pattern).

Property tooltips are written ``QT_TRANSLATE_NOOP("App::Property", "...")``: the
function returns its text unchanged, and Qt's ``lupdate`` finds the marked strings
for the translation files; FreeCAD's property editor translates tooltips in the
``App::Property`` context when it shows them.
"""


def QT_TRANSLATE_NOOP(context, text):  # noqa: N802  (Qt's name, so lupdate recognises it)
    """``text`` unchanged: marks it for translation in ``context``."""
    return text


def tip(text):
    """A property tooltip marked for translation in the ``App::Property`` context."""
    return QT_TRANSLATE_NOOP("App::Property", text)
