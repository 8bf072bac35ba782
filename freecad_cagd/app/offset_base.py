"""What the two offset features share (``offset_feature``, ``offset_surface_section``).

* ``OffsetCancelled``: the user cancelled (``app.progress``); nothing is left in the
  document.
* :class:`OneSketchFeature`: a proxy owning one sketch (``ownership``: back-link
  ``OffsetFeature``, made on the first recompute, made again if deleted) that it
  places on a plane and fills with fitted curves (``sketch_writer.fill_sketch``,
  Block constraints); the feature's ``Shape`` is the same curves in 3D. It remembers
  a cancel raised while computing, for ``feature_proxy.finish``.
* ``check_tolerance``: a tolerance argument (None = automatic).
"""
import Part

from freecad_cagd.core.validate import tolerance

from . import sketch_writer
from .feature_proxy import FeatureProxy
from .labels import relabel
from .ownership import adopt_named_sketches, new_sketch, owned_sketches
from .view_hooks import style_sketch

BACK_LINK = "OffsetFeature"


class OffsetCancelled(Exception):
    """The user cancelled an offset computation (nothing is left in the document)."""


def check_tolerance(tol):
    """``tol`` as a finite float > 0, or None (automatic); ``InputError`` otherwise."""
    return None if tol is None else tolerance(tol)


def _shape_of(sketch, indices, placement):
    edges = []
    for i in indices:
        e = sketch.Geometry[i].toShape()
        e.Placement = placement
        edges.append(e)
    return Part.makeCompound(edges) if edges else Part.Compound([])


class OneSketchFeature(FeatureProxy):
    """Base of the offset proxies: one owned sketch, written by ``write``; cancel remembered."""

    SKETCH_NAME = "OffsetSketch"

    def migrate(self, obj):
        adopt_named_sketches(obj, BACK_LINK)  # saved when the sketch was tracked by name

    def computing(self, compute, *args):
        """``compute(*args)``, remembering a cancel (``finish`` re-raises it after removing
        the feature; a recompute marks the feature with it)."""
        self.cancelled = None
        try:
            return compute(*args)
        except OffsetCancelled as exc:
            self.cancelled = exc
            raise

    def sketch(self, obj):
        """The owned sketch (made now if there is none)."""
        owned = owned_sketches(obj)
        if owned:
            return owned[0]
        sketch = new_sketch(obj, self.SKETCH_NAME, BACK_LINK)
        style_sketch(sketch, "OffsetColor")
        return sketch

    def write(self, obj, placement, polylines, tol, label, geometries=()):
        """Fill the owned sketch on ``placement`` with ready ``geometries`` and ``polylines``
        (fitted within ``tol``); set ``Shape``; label the feature ``label`` and its sketch
        ``label`` with "sketch" after its first word."""
        sk = self.sketch(obj)
        sketch_writer.place_sketch(sk, placement)
        written = sketch_writer.fill_sketch(sk, polylines, tol=0.5 * tol,  # + sampling tol/4 < tol
                                            geometries=geometries)
        relabel(obj, label)
        first, _, rest = label.partition(" ")
        relabel(sk, "%s sketch %s" % (first, rest))
        obj.Shape = _shape_of(sk, written["curves"], placement)
        sk.recompute()
