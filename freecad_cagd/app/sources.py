"""What the features and commands take as input, turned into shapes, faces and planar pieces.

* ``load_shape(source)``: a SOURCE of the command line, a CAD file or a built-in
  ``sample:NAME``, as a ``Part.Shape``; ``faces_of`` picks faces by 1-based index.
  A file FreeCAD cannot read gives one sentence naming it (``error_text``).
* ``resolve_source(source)``: what ``make_section`` and the offset-surface section
  accept (an object with a Shape, ``(object, "FaceN")``, ``(object, [subnames])`` or
  a list of those, the form GUI selections give) as ``[(object, [subnames])]``;
  ``source_faces`` gives the Part faces those links name.
* Planar sources of an offset: ``object_source(obj, tol)`` gives ``(placement,
  pieces, tol)`` of a sketch or of any object with planar edges: the placement of
  its plane (the sketch's own, or ``sketch_writer.plane_placement`` of the plane
  ``Shape.findPlane`` finds) and the smooth pieces of ``core.offsets.pieces`` in that
  plane's 2D coordinates. Each edge is converted exactly to a core B-spline
  (``convert.curve_from_part``; lines, arcs and conics through ``Edge.toNurbs``), its
  poles moved into plane coordinates (a rigid motion of the poles moves a rational
  curve exactly) and cut at its C0 knots (``split_at_corners``), so corners of the
  input are corners of the pieces. ``section_pieces`` does the same for a computed
  plane section, reading each branch of its chains on the true curve where it can
  (``core.curves.exact_pieces``: exact points, normals and curvatures of the section)
  and its lines and arcs as such; ``sketch_source`` does so for a section's own sketch.
"""
import math
import os

import numpy as np

import FreeCAD
import Part

from freecad_cagd.core import BSplineCurve
from freecad_cagd.core.curves.exact_pieces import piece_from_chain
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.precision import CONFUSION, model_tolerance
from freecad_cagd.core.validate import tolerance
from freecad_cagd.core.offsets.pieces import piece_from_arc, piece_from_bspline, split_at_corners

from . import chain_sketch, samples, sketch_writer
from .convert import curve_from_part
from .error_text import no_faces, unreadable

SLIVER = 1e-3  # a curve's part between C0 knots no longer than this many tolerances is dropped
CAD_SUFFIXES = (".step", ".stp", ".iges", ".igs", ".brep", ".brp", ".fcstd", ".vda", ".vdafs")


# ---------------------------------------------------------------- files and samples
def _shape_from_fcstd(path):
    doc = FreeCAD.openDocument(path, True)  # hidden
    try:
        shapes = [o.Shape for o in doc.Objects
                  if hasattr(o, "Shape") and not o.Shape.isNull() and o.Shape.Faces
                  and not o.InList]  # top-level visible results only
        if not shapes:
            raise InputError("%s: the document holds no shape with faces" % path)
        return Part.makeCompound([s.copy() for s in shapes]) if len(shapes) > 1 else shapes[0].copy()
    finally:
        FreeCAD.closeDocument(doc.Name)


def load_shape(source):
    """The ``Part.Shape`` named by ``source`` (path or ``sample:NAME``); ``InputError`` if unusable."""
    if source.startswith("sample:"):
        return samples.sample_shape(source[len("sample:"):])
    suffix = os.path.splitext(source)[1].lower()
    if suffix not in CAD_SUFFIXES:
        raise InputError("%s: unsupported file type (use .step .stp .iges .igs .brep .FCStd .vda .vdafs or sample:NAME)"
                         % source)
    if not os.path.exists(source):
        raise InputError("%s: no such file" % source)
    if not os.path.isfile(source):
        raise InputError("%s is not a regular file" % source)
    try:
        if suffix == ".fcstd":
            shape = _shape_from_fcstd(source)
        elif suffix in (".vda", ".vdafs"):      # VDA-FS: read by the project (app/vdafs_io.py)
            from .vdafs_io import load_faces
            shape = load_faces(source)
        else:
            shape = Part.Shape()
            shape.read(source)
    except InputError:
        raise
    except Exception as exc:  # OCC reader errors come as generic exceptions
        raise InputError(unreadable(source, suffix, exc))
    if shape.isNull() or not shape.Faces:
        raise InputError(no_faces(source, suffix))
    return shape


def faces_of(shape, indices=None):
    """The faces of ``shape``, optionally only those with the given 1-based indices."""
    faces = shape.Faces
    if indices is None:
        return list(faces)
    out = []
    for i in indices:
        if not 1 <= i <= len(faces):
            raise InputError("face %d does not exist (the shape has %d faces)" % (i, len(faces)))
        out.append(faces[i - 1])
    return out


# ---------------------------------------------------------------- faces of document objects
def live_object(obj, doc, shape=True):
    """``obj`` if it is a live document object (of ``doc``, when given; with a Shape unless
    ``shape`` is False)."""
    if isinstance(obj, str):
        raise InputError("%r is text, not a document object: pass the object itself "
                         "(e.g. doc.getObject(%r))" % (obj, obj))
    try:
        name, owner = obj.Name, obj.Document
    except ReferenceError:
        raise InputError("the source object was deleted from its document")
    except AttributeError:
        raise InputError("%r is not a document object with a shape" % (obj,))
    if owner is None or getattr(owner, "getObject", lambda n: None)(name) is not obj:
        raise InputError("the source object %s is no longer in a document" % name)
    if doc is not None and owner is not doc:
        raise InputError("%s belongs to document %s, not to %s" % (obj.Label, owner.Name, doc.Name))
    if shape and not hasattr(obj, "Shape"):
        raise InputError("%s has no shape" % obj.Label)
    return obj


def resolve_source(source, doc=None):
    """``source`` as [(object, [subnames])]; ``InputError`` unless it names faces of live
    objects (of ``doc``, when given).

    Accepted: an object with a Shape, ``(object, "FaceN")``, ``(object, [subnames])``,
    or a list of those (GUI selections give that form)."""
    if source is None:
        raise InputError("no faces selected: select faces or a shape to section")
    items = source if isinstance(source, list) else [source]
    if isinstance(source, tuple) and len(source) == 2 and isinstance(source[1], (str, list, tuple)) \
            and not isinstance(source[0], (str, tuple)):
        items = [source]
    out = []
    for item in items:
        if isinstance(item, tuple):
            if len(item) != 2:
                raise InputError("%r: expected (object, \"FaceN\") or (object, [subnames])" % (item,))
            obj, subs = item
            subs = [subs] if isinstance(subs, str) else list(subs)
        else:
            obj, subs = item, []
        obj = live_object(obj, doc)
        shape = obj.Shape
        if shape.isNull() or not shape.Faces:
            raise InputError("%s has no faces to section" % obj.Label)
        for sub in subs:
            if not isinstance(sub, str) or not sub.startswith("Face"):
                raise InputError("%s.%s is not a face: select faces (or the whole object)" % (obj.Label, sub))
            try:
                shape.getElement(sub)
            except Exception:
                raise InputError("%s has no %s (it has %d faces)" % (obj.Label, sub, len(shape.Faces)))
        out.append((obj, subs))
    if not out:
        raise InputError("no faces selected: select faces or a shape to section")
    return out


def source_faces(links):
    """The Part faces named by [(object, [subnames])] (all faces when no subnames)."""
    faces = []
    for obj, subs in links:
        shape = obj.Shape
        if subs:
            faces.extend(shape.getElement(s) for s in subs)
        else:
            faces.extend(shape.Faces)
    if not faces:
        raise InputError("nothing to section: the source has no faces")
    return faces


def link_faces(link_sub_list):
    """The faces of a ``PropertyLinkSubList`` value (empty subnames dropped)."""
    return source_faces([(o, [sub for sub in subs if sub]) for o, subs in link_sub_list])


def link_value(links):
    """[(object, [subnames])] as a ``PropertyLinkSubList`` value (whole objects as themselves)."""
    return [(o, list(subs)) if subs else o for o, subs in links]


# ---------------------------------------------------------------- planar sources of offsets
def default_tolerance(shape):
    """The default tolerance of the shape's bounding-box diagonal (as for the sections)."""
    return model_tolerance(shape.BoundBox.DiagonalLength)


def _in_plane(placement, points, tol):
    """Sketch-plane coordinates of 3-D ``points`` lying in the plane of ``placement``;
    ``InputError`` when one leaves it by more than ``tol``."""
    flat = sketch_writer.to_sketch_coords(placement, points)
    gap = float(np.abs(sketch_writer.from_sketch_coords(placement, flat) - points).max())
    if gap > max(tol, 1e-9):
        raise InputError("the source is not planar: a curve leaves the plane by %.3g" % gap)
    return flat


def _pieces_of_curve(curve3d, placement, tol, label):
    """The pieces of a curve between its C0 knots (``split_at_corners``), without the parts whose
    control polygon is no longer than ``SLIVER`` tolerances (nor ``CONFUSION``): such a part is
    a point at the tolerance, its neighbours meet within its length, and its frames are rounding
    (a 1e-7 tail of a section curve at coordinates of 1e4 turned its normal by 4e-4 rad from one
    sample to the next: its offset by 10 zigzagged, and crossed itself 43 505 times)."""
    poles2d = _in_plane(placement, curve3d.poles, tol)
    c2 = BSplineCurve(curve3d.degree, curve3d.knots, poles2d,
                      curve3d.weights if curve3d.is_rational else None)
    sliver = max(SLIVER * tol, CONFUSION)
    parts = split_at_corners(c2)
    kept = [c for c in parts if np.hypot(*np.diff(np.asarray(c.poles)[:, :2], axis=0).T).sum() > sliver]
    return [piece_from_bspline(c, label) for c in kept]


def _arc_piece(edge, placement, tol, label):
    """The exact piece of a circle's edge (``pieces.piece_from_arc``), its frame mapped into the
    plane of ``placement``; ``InputError`` when the circle leaves that plane."""
    circle = edge.Curve
    centre = np.array(circle.Center)
    X = np.array(circle.XAxis)
    Y = np.cross(np.array(circle.Axis), X)
    flat = _in_plane(placement, centre[None] + circle.Radius * np.array([[0, 0, 0], X, Y, -X, -Y]), tol)
    c2 = flat[0]
    return piece_from_arc(c2, (flat[1] - c2) / circle.Radius, (flat[2] - c2) / circle.Radius, circle.Radius,
                          edge.ParameterRange, label)


def pieces_of_edges(edges, placement, tol):
    """Pieces (plane coordinates) of Part edges lying in the plane of ``placement``: a circle's
    edge as its exact arc, any other edge from its B-spline form."""
    pieces = []
    for k, edge in enumerate(edges):
        if edge.Length <= 0:
            continue
        if isinstance(edge.Curve, Part.Circle):
            pieces.append(_arc_piece(edge, placement, tol, k))
            continue
        pieces.extend(_pieces_of_curve(curve_from_part(edge), placement, tol, k))
    return pieces


def sketch_source(sketch, tol):
    """(placement, pieces) of a sketch's non-construction curves (sketch coordinates)."""
    placement = sketch.getGlobalPlacement() if hasattr(sketch, "getGlobalPlacement") else sketch.Placement
    curves = [geo for i, geo in enumerate(sketch.Geometry)
              if not (isinstance(geo, Part.Point) or sketch.getConstruction(i))]
    if not curves:
        raise InputError("%s is empty: no curves to offset" % sketch.Label)
    exact = _written_section_pieces(sketch, curves, tol)
    if exact is not None:
        return placement, exact
    # the geometry is in sketch coordinates already: identity placement for the conversion
    return placement, pieces_of_edges([geo.toShape() for geo in curves], FreeCAD.Placement(), tol)


def _written_section_pieces(sketch, curves, tol):
    """For a sketch a CAGD Section wrote and nobody edited since (the same geometries within
    rounding, ``_same_geometry``), the pieces of its section read on the true curve
    (``section_pieces``); else None."""
    from .section_feature import section_of_sketch
    found = section_of_sketch(sketch)
    if found is None:
        return None
    section, section_tol = found
    components = [c for c in section.components if c.kind != "point"]  # points are not offset
    per_component = [chain_sketch.component_geometries(c, section_tol) for c in components]
    if any(geos is None for geos in per_component):  # a component fitted from points: read the sketch
        return None
    written = [g for geos in per_component for g in geos]
    size = max(1.0, sketch.Shape.BoundBox.DiagonalLength)
    if len(written) != len(curves) or not all(_same_geometry(a, b, 1e-9 * size) for a, b in zip(written, curves)):
        return None
    return [p for comp, geos in zip(components, per_component) for p in _branch_pieces(comp, geos, tol)]


def _same_geometry(a, b, eps):
    """Whether two sketch geometries are the same curve within ``eps``: the same type; a
    B-spline's degree, multiplicities, weights (to 1e-12), knots (to 1e-12 of their range) and
    poles (within ``eps``), or the end points, centre and radius of the others."""
    if type(a) is not type(b):
        return False
    if isinstance(a, Part.BSplineCurve):
        ka, kb = a.getKnots(), b.getKnots()
        span = max(abs(ka[-1] - ka[0]), 1e-300)
        return a.Degree == b.Degree and a.getMultiplicities() == b.getMultiplicities() and len(ka) == len(kb) \
            and all(abs(x - y) <= 1e-12 * span for x, y in zip(ka, kb)) \
            and all(abs(x - y) <= 1e-12 for x, y in zip(a.getWeights(), b.getWeights())) \
            and all((p - q).Length <= eps for p, q in zip(a.getPoles(), b.getPoles()))
    points = [n for n in ("StartPoint", "EndPoint", "Center") if hasattr(a, n)]
    return all((getattr(a, n) - getattr(b, n)).Length <= eps for n in points) and \
        abs(getattr(a, "Radius", 0.0) - getattr(b, "Radius", 0.0)) <= eps


def shape_source(shape, tol, label="the source"):
    """(placement, pieces) of the edges of a planar shape (its plane from ``findPlane``)."""
    edges = [e for e in shape.Edges if e.Length > 0]
    if not edges:
        raise InputError("%s has no curves to offset" % label)
    plane = shape.findPlane(max(tol, 1e-7)) if hasattr(shape, "findPlane") else None
    if plane is None:
        raise InputError("%s is not planar (or a single straight line): no plane to offset in" % label)
    n = plane.Axis
    p = plane.Position
    placement = sketch_writer.plane_placement((n.x, n.y, n.z), n.x * p.x + n.y * p.y + n.z * p.z)
    return placement, pieces_of_edges(edges, placement, tol)


def object_source(obj, tol=None):
    """(placement, pieces, tol) of a document object: a sketch or anything with planar edges."""
    if obj is None or not hasattr(obj, "Shape"):
        raise InputError("the offset source must be a sketch or an object with planar curves")
    shape = obj.Shape
    if shape.isNull() or not shape.Edges:
        raise InputError("%s is empty: no curves to offset" % obj.Label)
    tol = tolerance(tol, size=shape.BoundBox.DiagonalLength) if tol else default_tolerance(shape)
    if obj.TypeId == "Sketcher::SketchObject":
        placement, pieces = sketch_source(obj, tol)
    else:
        placement, pieces = shape_source(shape, tol, obj.Label)
    if not pieces:
        raise InputError("%s has no curves to offset" % obj.Label)
    return placement, pieces, tol


def section_pieces(section, tol):
    """(placement, pieces) of one ``PlaneSection``'s curve components: the geometries of
    their chains' branches (``chain_sketch``: lines, arcs, the chains' own B-splines, no
    refit), or for a component without chains its points fitted within ``tol``."""
    placement = sketch_writer.plane_placement(section.normal, section.level)
    pieces = []
    for comp in section.components:
        geos = chain_sketch.component_geometries(comp, tol)
        if geos is None:
            if comp.kind == "point" or len(comp.points) < 2:
                continue
            pts = sketch_writer.to_sketch_coords(placement, comp.points)
            geos = sketch_writer.fit_polyline_2d(pts, tol, closed=comp.kind == "closed")
            pieces.extend(pieces_of_edges([g.toShape() for g in geos], FreeCAD.Placement(), tol))
            continue
        pieces.extend(_branch_pieces(comp, geos, tol))
    return placement, pieces


def _branch_pieces(comp, geometries, tol):
    """The pieces of a component's branches: read on the true curve where the branch is
    written as its chain's B-spline (``core.curves.exact_pieces``), else of its line or arc.
    A branch whose written geometry ends more than ``tol / 4`` from its true curve's ends (the
    sketch's geometries meet across the component's junctions, ``chain_sketch.meet_ends``; the
    true curves of two faces meet only within the model's tolerance) is read from its written
    geometry, with a note in the offset's messages (``Piece.note``): read on the true curve, its
    offset met the neighbour's only across the gap, and the join there was trimmed away (the
    hammer model's section at x = -8303.51, gaps of 0.018 at an offset tolerance of 2e-4:
    six open offsets instead of one closed one)."""
    pieces = []
    for branch, geo in zip(comp.branches, geometries):
        exact = piece_from_chain(branch) if isinstance(geo, Part.BSplineCurve) else None
        if exact is not None:
            moved = max(math.dist(exact.start(), (geo.StartPoint.x, geo.StartPoint.y)),
                        math.dist(exact.end(), (geo.EndPoint.x, geo.EndPoint.y)))
            if moved <= 0.25 * tol:
                pieces.append(exact)
                continue
        read = pieces_of_edges([geo.toShape()], FreeCAD.Placement(), tol)
        if exact is not None:
            for piece in read:
                piece.note = ("section curves whose ends the sketch moved by more than a quarter of the tolerance, to "
                              "meet across the model's gaps, are read from their sketch curves, not their true curves")
        pieces.extend(read)
    return pieces
