"""VDA-FS files in FreeCAD: ``open``/``insert``/``export`` (FreeCAD's importer protocol,
registered in ``Init.py``) and the shapes behind them.

Import (``read_items``): one item per FACE -- a trimmed face
``Part.Face(surface, outer wire)`` with its holes cut, every edge made from its
CONS p-curve on the surface (``Geom2d`` curve ``toShape(surface, w1, w2)``, so
the edges carry p-curves and 3-D curves) -- one per SURF that no FACE uses (the
whole patch grid), one edge per CURVE or CIRCLE that no CONS uses, and the points
of POINT/PSET/MDI. Outer loops are made counter-clockwise and holes clockwise in
the parameter plane (signed area of the p-curves sampled at 9 points per piece),
as OCC expects. Each item keeps the SETs/GROUPs/TOPs that list it.

Export (``export_shapes``): every face through ``face.toNurbs()``; a face that is its
whole parameter rectangle becomes a SURF alone, any other a FACE: its NURBS
surface and the p-curves of its edges (``curveOnSurface``, which picks the right
p-curve of a seam edge from the edge's orientation) are written by
``core.vdafs.writer``. A rational surface or p-curve (VDA-FS holds polynomials
only) is first approximated by OCC (``toBSpline`` = GeomConvert_ApproxSurface,
``approximateBSpline``) within the bound ``tolerance`` (default 1e-7 of the model
size); its deviation is then measured on a 41 x 41 (surfaces) or 201-point
(curves) sample grid and, when it exceeds the bound, the face is refused with a
message. The report says what was approximated, with the sampled deviation.
"""
import os

import numpy as np

import FreeCAD
import Part

from freecad_cagd.core import InputError
from freecad_cagd.core.precision import model_tolerance
from freecad_cagd.core.vdafs import VdaWriter, read_file

from .convert import curve_from_part, curve_to_part, face_data, surface_from_part, surface_to_part

SUFFIXES = (".vda", ".vdafs")


class Item:
    """One imported object: ``name``, ``kind`` (``FACE``, ``SURF``, ``CURVE``, ``POINTS``),
    ``shape`` (a Part shape, or a ``(n, 3)`` array for points), ``memberships``."""

    def __init__(self, name, kind, shape, memberships):
        self.name, self.kind, self.shape, self.memberships = name, kind, shape, memberships

    def __repr__(self):
        return "Item(%s, %s)" % (self.name, self.kind)


def _signed_area(points):
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


class _FaceBuilder:
    """Part faces of a model's FACEs and SURFs, each surface and p-curve converted once."""

    def __init__(self, model):
        self.model = model
        self.surfaces = {}
        self.messages = model.messages

    def surface(self, name):
        if name not in self.surfaces:
            entity = self.model.entities[name]
            bspline, gap = entity.to_bspline()
            if gap > 1e-7 * max(1.0, float(np.ptp(bspline.poles.reshape(-1, 3), axis=0).max())):
                self.messages.append("line %d: SURF %s: adjacent patches are %.3g apart; joined at their mean"
                                     % (entity.line, name, gap))
            self.surfaces[name] = surface_to_part(bspline)
        return self.surfaces[name]

    def _wire(self, surface, pieces):
        edges, samples = [], []
        for cons, w1, w2 in pieces:
            edge = self._edge(surface, cons, min(w1, w2), max(w1, w2))
            edges.append(edge.reversed() if w1 > w2 else edge)
            samples.append(cons.pcurve.evaluate(np.linspace(w1, w2, 9))[:-1])
        wire = Part.Wire(edges)
        if not wire.isClosed():
            raise InputError("its trimming loop does not close")
        return wire, _signed_area(np.concatenate(samples))

    @staticmethod
    def _edge(surface, cons, lo, hi):
        """The edge of ``cons`` on ``surface`` over ``[lo, hi]``; a straight p-curve (one segment
        of order 2) becomes a ``Line2dSegment``, which OCC's area integration treats exactly."""
        pc = cons.pcurve
        if len(pc.coeffs) == 1 and pc.coeffs[0].shape[0] <= 2:
            a, b = pc.evaluate([lo, hi])
            if np.linalg.norm(b - a) > 0:
                line = Part.Geom2d.Line2dSegment(FreeCAD.Base.Vector2d(*a), FreeCAD.Base.Vector2d(*b))
                return line.toShape(surface, line.FirstParameter, line.LastParameter)
        pcurve, _ = pc.to_bspline()
        return curve_to_part(pcurve).toShape(surface, lo, hi)

    def face(self, face):
        surface = self.surface(face.surface)
        wires = [self._wire(surface, pieces) for pieces in self.model.trim_pieces(face)]
        outer, area = wires[0]
        if area < 0:
            outer.reverse()
        result = Part.Face(surface, outer)
        holes = []
        for wire, area in wires[1:]:
            if area > 0:
                wire.reverse()
            holes.append(wire)
        if holes:
            result.cutHoles(holes)
        if not result.isValid():
            result.fix(1e-7, 1e-7, 1e-7)
        if not result.isValid():
            raise InputError("the trimmed face is not valid")
        return result


def read_items(path):
    """``(items, model)`` of the VDA-FS file ``path``; problems are in ``model.messages``."""
    model = read_file(path)
    builder = _FaceBuilder(model)
    items = []

    def attempt(entity, kind, make):
        try:
            items.append(Item(entity.name, kind, make(), model.memberships(entity.name)))
        except (InputError, Part.OCCError, RuntimeError, ValueError) as exc:
            model.messages.append("line %d: %s %s: cannot build it: %s; skipped"
                                  % (entity.line, entity.kind, entity.name, str(exc).strip() or type(exc).__name__))

    used_curves = {c.curve for c in model.of_kind("CONS") if c.curve}
    unused_surfaces = {s.name for s in model.unused_surfaces()}
    for entity in model.entities.values():
        if entity.kind == "FACE":
            attempt(entity, "FACE", lambda e=entity: builder.face(e))
        elif entity.kind == "SURF" and entity.name in unused_surfaces:
            attempt(entity, "SURF", lambda e=entity: Part.Face(builder.surface(e.name)))
        elif entity.kind in ("CURVE", "CIRCLE") and entity.name not in used_curves:
            attempt(entity, "CURVE", lambda e=entity: curve_to_part(e.to_bspline()[0]).toShape())
        elif entity.kind in ("POINT", "PSET", "MDI"):
            items.append(Item(entity.name, "POINTS", entity.points, model.memberships(entity.name)))
    return items, model


def load_faces(path):
    """A ``Part.Compound`` of the faces of a VDA-FS file (for ``sources.load_shape``)."""
    items, model = read_items(path)
    faces = [item.shape for item in items if item.kind in ("FACE", "SURF")]
    for message in model.messages:
        FreeCAD.Console.PrintWarning("%s: %s\n" % (path, message))
    if not faces:
        raise InputError("%s: the file holds no faces%s" % (
            path, " (%s)" % model.messages[0] if model.messages else ""))
    return Part.makeCompound(faces) if len(faces) > 1 else faces[0]


# ------------------------------------------------------------------ FreeCAD importer protocol

def insert(filename, docname):
    """Import ``filename`` into the document ``docname`` (created if missing): one object per item."""
    try:
        doc = FreeCAD.getDocument(docname)
    except NameError:
        doc = FreeCAD.newDocument(docname)
    items, model = read_items(filename)
    objects = {}
    for item in items:
        if item.kind == "POINTS":
            import Points
            obj = doc.addObject("Points::Feature", item.name)
            cloud = Points.Points()
            cloud.addPoints([FreeCAD.Vector(*map(float, p)) for p in item.shape])
            obj.Points = cloud
        else:
            obj = doc.addObject("Part::Feature", item.name)
            obj.Shape = item.shape
        obj.Label = item.name
        if item.memberships:
            obj.addProperty("App::PropertyStringList", "VdaMemberships", "VDA-FS",
                            "The VDA-FS SETs, GROUPs and TOPs that list this entity")
            obj.VdaMemberships = item.memberships
        objects[item.name] = obj
    for name, members in model.sets.items():
        group = doc.addObject("App::DocumentObjectGroup", name)
        group.addObjects([objects[m] for m in members.members if m in objects])
    for message in model.messages:
        FreeCAD.Console.PrintWarning("%s: %s\n" % (os.path.basename(filename), message))
    doc.recompute()
    return doc


def open(filename):  # noqa: A001  (FreeCAD's importer protocol names it so)
    """Open ``filename`` in a new document named after it."""
    name = os.path.splitext(os.path.basename(filename))[0] or "VDAFS"
    return insert(filename, FreeCAD.newDocument(name).Name)


def export(objects, filename):
    """Write the faces, free edges and points of ``objects`` to ``filename`` (FreeCAD's exporter protocol)."""
    report = export_objects(objects, filename)
    for message in report["messages"]:
        FreeCAD.Console.PrintWarning("%s\n" % message)
    return report


# ------------------------------------------------------------------ export

def _sample_deviation(a, b, bounds, n=41):
    u0, u1, v0, v1 = bounds
    us, vs = np.linspace(u0, u1, n), np.linspace(v0, v1, n)
    return max((a.value(u, v) - b.value(u, v)).Length for u in us for v in vs)


def _polynomial_surface(surface, tol, what, report):
    if not (surface.isURational() or surface.isVRational()):
        return surface
    approx = surface.toBSpline(tol, "C0", "C0", 9, 9, 10000)
    deviation = _sample_deviation(surface, approx, surface.bounds())
    if approx.isURational() or approx.isVRational() or deviation > tol:
        raise InputError("%s: its rational surface has no polynomial approximation within %g "
                         "(best found: %g, sampled)" % (what, tol, deviation))
    report["approximated"].append({"what": what + " surface", "deviation": deviation, "bound": tol,
                                   "sampled": "41 x 41 grid"})
    return approx


def _polynomial_curve(curve, first, last, tol, what, report):
    """A polynomial B-spline (``Part`` or ``Geom2d``) equal to ``curve`` on ``[first, last]``, or within ``tol``."""
    if isinstance(curve, (Part.BSplineCurve, Part.Geom2d.BSplineCurve2d)):
        bsp = curve.copy()
        if (first, last) != (bsp.FirstParameter, bsp.LastParameter):
            bsp.segment(first, last)
    else:
        bsp = curve.toBSpline(first, last)
    if not bsp.isRational():
        return bsp
    approx = bsp.approximateBSpline(tol, 1000, 9)
    ts = np.linspace(first, last, 201)
    deviation = max(_distance(bsp.value(t), approx.value(t)) for t in ts)
    if approx.isRational() or deviation > tol:
        raise InputError("%s: its rational curve has no polynomial approximation within %g" % (what, tol))
    report["approximated"].append({"what": what, "deviation": deviation, "bound": tol, "sampled": "201 points"})
    return approx


def _distance(p, q):
    return float(np.linalg.norm(np.subtract(tuple(p)[:3], tuple(q)[:3])))


def _face_loops(nurbs, tol, tol2d, what, report):
    wires = [nurbs.OuterWire] + [w for w in nurbs.Wires if not w.isSame(nurbs.OuterWire)]
    loops = []
    for wire in wires:
        loop = []
        for k, edge in enumerate(wire.OrderedEdges):
            c2d, first, last = nurbs.curveOnSurface(edge)
            pcurve = curve_from_part(_polynomial_curve(c2d, first, last, tol2d, "%s p-curve %d" % (what, k + 1),
                                                       report))
            curve3d = None
            if not edge.Degenerated:
                edge_curve = _polynomial_curve(edge.Curve, first, last, tol, "%s edge %d" % (what, k + 1), report)
                curve3d = curve_from_part(edge_curve)
            w1, w2 = (last, first) if edge.Orientation == "Reversed" else (first, last)
            loop.append((pcurve, w1, w2, curve3d))
        loops.append(loop)
    return loops


def export_shapes(shapes, filename, tolerance=None, sequence=True, points=()):
    """Write the faces of ``shapes`` (and their free edges, and the ``(n, 3)`` arrays in
    ``points``) to the VDA-FS 2.0 file ``filename``; returns the report dict
    ``{"file", "faces", "curves", "points", "approximated": [...], "messages": [...]}``."""
    shapes = [s for s in shapes if s is not None and not s.isNull()]
    if tolerance is None:
        diag = max((s.BoundBox.DiagonalLength for s in shapes), default=1.0)
        tolerance = model_tolerance(diag)
    report = {"file": filename, "faces": 0, "curves": 0, "points": 0, "approximated": [], "messages": []}
    writer = VdaWriter(header_name="FREECAD", sequence=sequence)
    for index, shape in enumerate(shapes, start=1):
        for k, face in enumerate(shape.Faces, start=1):
            what = "shape %d face %d" % (index, k)
            try:
                nurbs = face.toNurbs().Faces[0]
                surface = _polynomial_surface(nurbs.Surface, tolerance, what, report)
                if face_data(nurbs).is_natural:        # the whole patch grid: a SURF alone
                    writer.add_surface(surface_from_part(surface))
                    report["faces"] += 1
                    continue
                u0, u1, v0, v1 = surface.bounds()
                size3d = max(nurbs.BoundBox.DiagonalLength, 1e-12)
                tol2d = tolerance * max(u1 - u0, v1 - v0) / size3d
                loops = _face_loops(nurbs, tolerance, tol2d, what, report)
                writer.add_face(surface_from_part(surface), loops)
                report["faces"] += 1
            except (InputError, Part.OCCError, RuntimeError) as exc:
                report["messages"].append("%s: not written: %s" % (what, exc))
        face_edges = [e for f in shape.Faces for e in f.Edges]
        for k, edge in enumerate(shape.Edges, start=1):
            if any(edge.isSame(e) for e in face_edges) or edge.Degenerated:
                continue
            what = "shape %d edge %d" % (index, k)
            try:
                curve = _polynomial_curve(edge.Curve, edge.FirstParameter, edge.LastParameter, tolerance, what,
                                          report)
                writer.add_curve(curve_from_part(curve))
                report["curves"] += 1
            except (InputError, Part.OCCError, RuntimeError) as exc:
                report["messages"].append("%s: not written: %s" % (what, exc))
    for cloud in points:
        writer.add_point_set(cloud)
        report["points"] += 1
    if not (report["faces"] or report["curves"] or report["points"]):
        raise InputError("nothing to write to %s%s" % (filename, ": " + report["messages"][0]
                                                        if report["messages"] else ""))
    writer.write(filename)
    return report


def export_objects(objects, filename, tolerance=None, sequence=True):
    """``export_shapes`` of the shapes and point clouds of document ``objects``."""
    shapes, clouds = [], []
    for obj in objects:
        if hasattr(obj, "Points") and hasattr(obj.Points, "Points"):
            clouds.append(np.array([tuple(p) for p in obj.Points.Points], dtype=float).reshape(-1, 3))
        elif hasattr(obj, "Shape"):
            shapes.append(obj.Shape)
    return export_shapes(shapes, filename, tolerance, sequence, clouds)
