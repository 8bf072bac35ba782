"""What every FeaturePython proxy of the workbench shares: saved state, properties, cleanup.

* State: FreeCAD 0.20.2 saves a Python proxy with ``__getstate__`` and restores it
  with ``__setstate__`` (FreeCAD 1.x calls ``dumps``/``loads``); a proxy whose state
  is None FAILS to restore, so :class:`FeatureProxy` returns a small non-None dict
  ``{"type": KIND, "version": 1}``. The proxies keep their own class names and
  module paths (documents store ``module.Class``).
* ``FeatureProxy(obj)`` adds the subclass's ``PROPERTIES`` (via ``add_property``);
  ``add_property`` adds a property only if missing (so restoring or re-running the
  set-up is harmless).
* ``remove_feature`` removes a feature together with the sketches it owns
  (``SketchNames``/``SketchName``, see ``view_hooks.owned_objects``) and any extra
  objects: what ``make_*`` does when creation fails, so nothing is left half-made.
"""
from .view_hooks import owned_objects


class FeatureProxy:
    """Base of the feature proxies: a non-None saved state for FreeCAD 0.20 and 1.x, and
    the properties declared by the subclass, added when the proxy is made."""

    KIND = "CAGD"
    PROPERTIES = ()  # (type, name, group, tooltip)
    READ_ONLY = ()   # names shown read-only in the property editor
    HIDDEN = ()      # names hidden from the property editor

    def __init__(self, obj):
        obj.Proxy = self
        for spec in self.PROPERTIES:
            add_property(obj, *spec)
        for name in self.READ_ONLY:
            obj.setEditorMode(name, 1)
        for name in self.HIDDEN:
            obj.setEditorMode(name, 2)

    def __getstate__(self):
        return {"type": self.KIND, "version": 1}

    def __setstate__(self, state):
        return None

    def dumps(self):
        return self.__getstate__()

    def loads(self, state):
        return None


def add_property(obj, kind, name, group, doc):
    """``obj.addProperty(kind, name, group, doc)`` unless ``obj`` has ``name`` already."""
    if name not in obj.PropertiesList:
        obj.addProperty(kind, name, group, doc)


def remove_feature(obj, *extra):
    """Remove ``obj``, the sketches it owns and ``extra`` objects (those still in the document)."""
    doc = obj.Document
    names = [o.Name for o in owned_objects(obj)] + [o.Name for o in extra] + [obj.Name]
    for name in dict.fromkeys(names):
        if doc.getObject(name) is not None:
            doc.removeObject(name)
