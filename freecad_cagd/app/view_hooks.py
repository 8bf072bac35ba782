"""View providers for the workbench's features, without the app layer importing the GUI.

The GUI registers a factory at start-up (``InitGui.py`` imports
``freecad_cagd.gui.view_providers``); ``make_*`` functions call
``attach_view(obj, icon_name)`` after creating a feature. Headless there is no
factory and no ViewObject, and nothing happens. ``style_sketch`` colours an owned
sketch from the preferences (``app.preferences``) when it has a ViewObject.
"""
_factory = None


def register_view_factory(factory):
    """``factory(view_object, icon_name)`` gives new features their view provider."""
    global _factory
    _factory = factory


def attach_view(obj, icon_name):
    """Attach the registered view provider (tree icon, owned sketches as children) to ``obj``."""
    vobj = getattr(obj, "ViewObject", None)
    if _factory is not None and vobj is not None:
        _factory(vobj, icon_name)



def style_sketch(sketch, line_color):
    """GUI only: colour a new owned sketch's curves with the preference ``line_color``
    (``SectionColor`` or ``OffsetColor``) and its points with ``PointColor``."""
    vobj = getattr(sketch, "ViewObject", None)
    if vobj is None:
        return
    from . import preferences
    for prop, name in (("LineColor", line_color), ("PointColor", "PointColor")):
        if hasattr(vobj, prop):
            setattr(vobj, prop, preferences.color(name))
