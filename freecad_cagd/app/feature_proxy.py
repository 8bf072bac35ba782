"""What every FeaturePython proxy of the workbench shares: saved state, properties, restore, cleanup.

* State: FreeCAD 0.20.2 saves a Python proxy with ``__getstate__`` and restores it
  with ``__setstate__`` (FreeCAD 1.x calls ``dumps``/``loads``); a proxy whose state
  is None FAILS to restore, so :class:`FeatureProxy` returns a small non-None dict
  ``{"type": KIND, "version": 1}``. Documents store a proxy as ``module.Class``: a
  class that moves keeps an importable alias at its old path.
* ``FeatureProxy(obj)`` adds the subclass's ``PROPERTIES`` (via ``add_property``; an
  enumeration gets its values from ``ENUMS``); ``add_property`` adds a property only
  if missing, so restoring or re-running the set-up is harmless.
* Restoring (``onDocumentRestored``): properties a document saved by an older version
  lacks are added the same way, a property saved with another type (a bare
  ``App::PropertyFloat`` now ``App::PropertyDistance``/``PropertyLength``) is replaced
  by the declared one holding the same value (``retype_property``), then the
  subclass's ``migrate(obj)`` carries old properties over (renamed ones, stored
  sketch names).
* ``remove_feature`` removes a feature together with the sketches it owns
  (``ownership.owned_sketches``) and any extra objects: what ``make_*`` does when
  creation fails, so nothing is left half-made; ``finish`` is the last step of every
  ``make_*`` (recompute, and on failure remove and raise).
"""
from freecad_cagd.core.errors import InputError

from .ownership import owned_sketches


class FeatureProxy:
    """Base of the feature proxies: a non-None saved state for FreeCAD 0.20 and 1.x, and
    the properties declared by the subclass, added when the proxy is made or restored."""

    KIND = "CAGD"
    PROPERTIES = ()  # (type, name, group, tooltip)
    ENUMS = {}       # enumeration property name -> its values
    READ_ONLY = ()   # names shown read-only in the property editor
    HIDDEN = ()      # names hidden from the property editor

    def __init__(self, obj):
        obj.Proxy = self
        self.add_properties(obj)

    def add_properties(self, obj):
        """Add the declared properties ``obj`` lacks (enumeration values and editor modes too)."""
        for spec in self.PROPERTIES:
            if add_property(obj, *spec) and spec[1] in self.ENUMS:
                setattr(obj, spec[1], list(self.ENUMS[spec[1]]))
        for name in self.READ_ONLY:
            obj.setEditorMode(name, 1)
        for name in self.HIDDEN:
            obj.setEditorMode(name, 2)

    def onDocumentRestored(self, obj):
        for spec in self.PROPERTIES:  # documents saved when these were bare floats
            retype_property(obj, *spec)
        self.add_properties(obj)  # documents saved by older versions
        self.migrate(obj)

    def migrate(self, obj):
        """Carry over what older versions saved differently (nothing here)."""

    def __getstate__(self):
        return {"type": self.KIND, "version": 1}

    def __setstate__(self, state):
        return None

    def dumps(self):
        return self.__getstate__()

    def loads(self, state):
        return None


def add_property(obj, kind, name, group, doc):
    """``obj.addProperty(kind, name, group, doc)`` unless ``obj`` has ``name`` already; True if added."""
    if name in obj.PropertiesList:
        return False
    obj.addProperty(kind, name, group, doc)
    return True


def retype_property(obj, kind, name, group, doc):
    """Old documents: a property ``name`` saved as a plain float becomes ``kind`` with its value."""
    if name not in obj.PropertiesList or obj.getTypeIdOfProperty(name) == kind:
        return
    if obj.getTypeIdOfProperty(name) != "App::PropertyFloat":
        return
    value = getattr(obj, name)
    obj.removeProperty(name)
    obj.addProperty(kind, name, group, doc)
    setattr(obj, name, value)


def rename_property(obj, old, new):
    """Old documents: the value of property ``old`` moves to ``new`` (already added), ``old`` is removed."""
    if old in obj.PropertiesList:
        setattr(obj, new, getattr(obj, old))
        obj.removeProperty(old)


def remove_feature(obj, *extra):
    """Remove ``obj``, the sketches it owns and ``extra`` objects (those still in the document)."""
    doc = obj.Document
    names = [o.Name for o in owned_sketches(obj)] + [o.Name for o in extra] + [obj.Name]
    for name in dict.fromkeys(names):
        if doc.getObject(name) is not None:
            doc.removeObject(name)


def finish(obj, what):
    """The last step of a ``make_*``: recompute the document; on any failure remove ``obj``
    (and what it owns) and raise the feature's cancellation (``obj.Proxy.cancelled``) or an
    ``InputError`` saying that ``what`` failed and why."""
    try:
        obj.Document.recompute()
        cancelled = getattr(obj.Proxy, "cancelled", None)
        if cancelled is not None:
            raise cancelled
        if not obj.isValid():
            raise InputError("%s failed: %s" % (what, " ".join(obj.getStatusString().split())))
    except Exception:
        remove_feature(obj)
        raise
    return obj
