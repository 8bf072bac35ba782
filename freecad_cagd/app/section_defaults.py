"""Where a new section family should go: planes spread across the source's extent.

``default_planes(links, count, reference=None)`` gives ``(normal, start, step)`` for
``count`` planes ``n.x = start + k step`` (k < count) that all cut the source:

* the normal: the reference's (a datum plane or planar face, ``section_planes.plane_of``)
  when one is given, else the coordinate axis along which the source's bounding box
  is longest;
* the extent ``[lo, hi]`` of ``n.x`` over the source: the support function of its
  tight bounding box (``Shape.optimalBoundingBox``) in the directions ``n`` and
  ``-n``, exact for an axis normal and an upper bound otherwise;
* the levels are the middles of ``count`` equal slabs of ``[lo, hi]``:
  ``start = lo + step/2``, ``step = (hi - lo)/count``, so no plane only touches the
  extreme points; with a reference they are distances from the reference plane
  ``n.x = b`` (``start - b``).
"""
import itertools

from freecad_cagd.core.errors import InputError

from .section_planes import plane_of
from .sources import resolve_source, source_faces

AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _box(faces):
    import Part
    box = Part.makeCompound(faces).optimalBoundingBox()
    return (box.XMin, box.YMin, box.ZMin), (box.XMax, box.YMax, box.ZMax)


def extent(box, normal):
    """``(min, max)`` of ``normal . x`` over the corners of ``box`` = (low corner, high corner)."""
    values = [sum(n * c for n, c in zip(normal, corner)) for corner in itertools.product(*zip(*box))]
    return min(values), max(values)


def longest_axis(box):
    """The coordinate axis along which ``box`` is longest."""
    sizes = [hi - lo for lo, hi in zip(*box)]
    return AXES[sizes.index(max(sizes))]


def default_planes(source, count, reference=None):
    """``(normal, start, step)`` of ``count`` planes spread over ``source`` (module docstring)."""
    count = int(count)
    if count < 1:
        raise InputError("the number of planes must be at least 1, got %d" % count)
    box = _box(source_faces(resolve_source(source)))
    if reference is not None:
        normal, base = plane_of(reference)
    else:
        normal, base = longest_axis(box), 0.0
    lo, hi = extent(box, normal)
    if hi - lo <= 0:
        raise InputError("the source is flat across the normal %s: no planes to spread" % (normal,))
    step = (hi - lo) / count
    return tuple(normal), lo + 0.5 * step - base, step
