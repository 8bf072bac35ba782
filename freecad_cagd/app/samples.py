"""Built-in samples (``sample:NAME``) as FreeCAD faces; the data is in ``core.samples``."""
import FreeCAD
import Part

from freecad_cagd.core import samples as sample_data
from freecad_cagd.core.errors import InputError


def _flat_to_knots(flat):
    """Flat knot vector -> (distinct knots, multiplicities) as OpenCASCADE wants them."""
    knots, mults = [], []
    for k in flat:
        if knots and abs(k - knots[-1]) <= 1e-15:
            mults[-1] += 1
        else:
            knots.append(k)
            mults.append(1)
    return knots, mults


def bspline_surface_from_data(data):
    """A ``Part.BSplineSurface`` from the dict of ``core.samples`` (degrees, flat knots, poles)."""
    ku, mu = _flat_to_knots(data["knots_u"])
    kv, mv = _flat_to_knots(data["knots_v"])
    poles = [[FreeCAD.Vector(*p) for p in row] for row in data["poles"]]
    surf = Part.BSplineSurface()
    if data.get("weights"):
        surf.buildFromPolesMultsKnots(poles, mu, mv, ku, kv, False, False,
                                      data["degree_u"], data["degree_v"], data["weights"])
    else:
        surf.buildFromPolesMultsKnots(poles, mu, mv, ku, kv, False, False,
                                      data["degree_u"], data["degree_v"])
    return surf


def _revolution_face():
    data = sample_data.revolution_profile_data()
    knots, mults = _flat_to_knots(data["knots"])
    curve = Part.BSplineCurve()
    curve.buildFromPolesMultsKnots([FreeCAD.Vector(*p) for p in data["poles"]], mults, knots,
                                   False, data["degree"], data["weights"])
    origin, axis = data["axis"]
    revolved = Part.SurfaceOfRevolution(curve, FreeCAD.Vector(*origin), FreeCAD.Vector(*axis))
    return Part.Face(revolved).toNurbs().Faces[0]


def sample_face(name):
    """The face of sample ``name`` (``die``, ``bicubic`` or ``revolution``), a B-spline face."""
    if name == "die":
        return Part.Face(bspline_surface_from_data(sample_data.die_surface_data()))
    if name == "bicubic":
        return Part.Face(bspline_surface_from_data(sample_data.bicubic_surface_data()))
    if name == "revolution":
        return _revolution_face()
    raise InputError("unknown sample %r (known: %s)" % (name, ", ".join(sample_data.SAMPLE_NAMES)))


def sample_shape(name):
    """The sample as a ``Part.Shape`` (a shell of its single face)."""
    return sample_face(name)


def make_sample(name, doc=None):
    """Add sample ``name`` to ``doc`` (default: the active one) as a ``Part::Feature``; return it."""
    face = sample_face(name)
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    obj = doc.addObject("Part::Feature", "Sample_" + name)
    obj.Shape = face
    obj.Label = "Sample " + name
    return obj
