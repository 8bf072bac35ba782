"""The B-rep's topology for sections: shared edges and vertices, their tolerances, free
edges, and the points where a plane ``n . x = d`` crosses each edge, computed once.

``BRepIndex(faces)`` numbers the distinct edges and vertices of the faces (OCC's
``hashCode`` identifies a shared edge whatever its orientation) and records, per edge,
the faces that use it: an edge used once in all (a seam counts twice in its own face)
is a *free edge*, the only place where a section curve may honestly stay open.

``EdgeCrossings(index, normal, tol)`` holds, for one family of planes, each edge's
height ``h(tau) = n . C(tau)`` in a form whose roots ``h = d`` are computed, not
sampled:

* lines: ``h`` linear in ``tau``;
* circles and ellipses: ``h = n.C + a (n.X) cos tau + b (n.Y) sin tau``, closed form
  (``analytic.trig_roots``);
* B-spline and Bezier curves: per Bezier span the Bernstein coefficients of
  ``n . P w - d w`` (skipped when they have one strict sign: convex hull), roots of the
  power form in [0, 1];
* other curves: the sign changes of ``h - d`` at 65 samples refined by bisection and
  Newton on the curve (these crossings are bracketed, not certified).

A root at an edge's end, or an end vertex within ``max(tol, Vertex.Tolerance)`` of the
plane, becomes the *vertex's* crossing (key ``("v", i)``): every edge and face meeting
at that vertex then ends there. Other roots have key ``("e", edge, k)``. The point of
a crossing is computed once, on the 3-D edge (``C(tau)``, on the plane to rounding) or,
for a vertex, the vertex moved onto the plane (by at most its tolerance). Each
crossing's match radius is ``max(10 tol, 4 x the edge's or vertex's tolerance)``: the
model's own tolerance decides how far a face's section may end from it.

An edge on which ``|h - d| <= max(tol, Edge.Tolerance)`` everywhere lies in the plane:
it is a section curve itself (``in_plane_pieces``), drawn once for all the faces it
bounds.
"""
import math

import numpy as np

import Part

from freecad_cagd.core import budget
from freecad_cagd.core.sections.analytic import trig_roots
from freecad_cagd.core.poly.dense import batch_real_roots, bernstein_to_power_matrix
from freecad_cagd.core.sections.trim import Crossing

from .convert import curve_from_part

_SAMPLES = 65


def _vec(v):
    return np.array([v.x, v.y, v.z], float)


def box_heights(box, n):
    """(min, max) of ``n . x`` over a FreeCAD bounding box (its eight corners)."""
    corners = np.array([[x, y, z] for x in (box.XMin, box.XMax) for y in (box.YMin, box.YMax)
                        for z in (box.ZMin, box.ZMax)])
    h = corners @ n
    return float(h.min()), float(h.max())


class BRepIndex:
    """Distinct edges and vertices of ``faces``: ``edges`` [Part.Edge], ``edge_tol``,
    ``edge_faces`` (face indices per edge), ``edge_uses`` (occurrences in the faces'
    wires), ``edge_vertices`` (vertex indices, -1 for none), ``vertices`` (points),
    ``vertex_tol``, ``face_edges`` (edge indices per face)."""

    def __init__(self, faces):
        self.faces = list(faces)
        self.edges, self.edge_tol, self.edge_faces, self.edge_uses, self.edge_vertices = [], [], [], [], []
        self.edge_hash = []
        self.vertices, self.vertex_tol = [], []
        self.face_edges = []
        edge_ids, vertex_ids = {}, {}
        for fi, face in enumerate(self.faces):
            ids = []
            for wire in face.Wires:
                for e in wire.OrderedEdges:
                    if e.Degenerated:
                        continue
                    h = e.hashCode()
                    if h not in edge_ids:
                        edge_ids[h] = len(self.edges)
                        self.edges.append(e)
                        self.edge_hash.append(h)
                        self.edge_tol.append(e.Tolerance)
                        self.edge_faces.append([])
                        self.edge_uses.append(0)
                        self.edge_vertices.append(self._vertex_ids(e, vertex_ids))
                    k = edge_ids[h]
                    self.edge_uses[k] += 1
                    if fi not in self.edge_faces[k]:
                        self.edge_faces[k].append(fi)
                    if k not in ids:
                        ids.append(k)
            self.face_edges.append(ids)
        self.vertices = np.array(self.vertices, float).reshape(-1, 3)

    def _vertex_ids(self, edge, vertex_ids):
        out = []
        for v in edge.Vertexes[:2]:
            h = v.hashCode()
            if h not in vertex_ids:
                vertex_ids[h] = len(self.vertices)
                self.vertices.append((v.X, v.Y, v.Z))
                self.vertex_tol.append(v.Tolerance)
            out.append(vertex_ids[h])
        if len(out) == 1:           # a closed edge (full circle): one vertex at both ends
            out.append(out[0])
        return tuple(out) if out else (-1, -1)

    def edge_names(self, shape):
        """``EdgeN`` names of the edges as FreeCAD numbers them in ``shape`` (1-based
        ``shape.Edges`` position), or ``edge #k`` of this index where ``shape`` is None."""
        numbers = {e.hashCode(): i + 1 for i, e in enumerate(shape.Edges)} if shape is not None else {}
        return ["Edge%d" % numbers[h] if h in numbers else "edge #%d" % (k + 1) for k, h in enumerate(self.edge_hash)]

    def is_free(self, k):
        """An edge used by one face side only (not a seam, not shared)."""
        return self.edge_uses[k] == 1


class _Line:
    def __init__(self, edge):
        self.a, self.b = edge.FirstParameter, edge.LastParameter
        self.p0, self.p1 = _vec(edge.valueAt(self.a)), _vec(edge.valueAt(self.b))

    def roots(self, n, d, tol):
        h0, h1 = n @ self.p0, n @ self.p1
        if abs(h0 - d) <= tol and abs(h1 - d) <= tol:
            return None
        if (h0 - d) * (h1 - d) > 0 or h0 == h1:
            return []
        w = (d - h0) / (h1 - h0)
        return [self.p0 + w * (self.p1 - self.p0)]


class _Conic:
    """Circle or ellipse arc ``C + a cos tau X + b sin tau Y``, tau in [first, last]."""

    def __init__(self, edge):
        c = edge.Curve
        self.C, self.X, self.Y = _vec(c.Center), _vec(c.XAxis), _vec(c.YAxis)
        self.ra = c.MajorRadius if hasattr(c, "MajorRadius") else c.Radius
        self.rb = c.MinorRadius if hasattr(c, "MinorRadius") else c.Radius
        self.a, self.b = edge.FirstParameter, edge.LastParameter
        mid = 0.5 * (self.a + self.b)
        if np.linalg.norm(self.point(mid) - _vec(edge.valueAt(mid))) > 1e-9 * max(self.ra, 1.0):
            raise ValueError("conic parametrisation differs from OCC's")

    def point(self, t):
        return self.C + self.ra * math.cos(t) * self.X + self.rb * math.sin(t) * self.Y

    def roots(self, n, d, tol):
        p, q, s = self.ra * (n @ self.X), self.rb * (n @ self.Y), d - n @ self.C
        if math.hypot(p, q) <= tol and abs(s) <= tol:
            return None
        out = []
        for t, _ in trig_roots(p, q, s):
            t = self.a + (t - self.a) % (2 * math.pi)
            if t <= self.b + 1e-12:
                out.append(self.point(t))
        return out


class _Spline:
    """B-spline or Bezier curve: Bezier spans with homogeneous control points."""

    def __init__(self, edge):
        curve = curve_from_part(edge)
        self.spans = [seg.Pw for seg in curve.bezier_segments()]
        self.dim = curve.dimension

    def roots(self, n, d, tol):
        return self.roots_at(n, [d], tol)[0]

    def roots_at(self, n, levels, tol):
        """``roots(n, d, tol)`` for every ``d`` of ``levels``: per span the Bernstein rows
        ``n . P w - d w`` of all levels together, the rows with a sign change solved in one
        batch (``batch_real_roots``); roots in span order."""
        ds = np.asarray(levels, float)
        out = [[] for _ in ds]
        flat = np.ones(len(ds), bool)
        for Pw in self.spans:
            w = Pw[:, -1]
            hb = Pw[:, :3] @ n
            fb = hb[None, :] - ds[:, None] * w[None, :]
            flat &= ~np.any(np.abs(hb[None, :] / w[None, :] - ds[:, None]) > tol, axis=1)
            rows = np.nonzero(~(np.all(fb > 0, axis=1) | np.all(fb < 0, axis=1)))[0]
            if not len(rows):
                continue
            power = fb[rows] @ bernstein_to_power_matrix(len(hb) - 1).T
            for i, rts in zip(rows, batch_real_roots(power)):
                out[i].extend(_bezier_point(Pw, r) for r in (() if rts is None else rts))
        return [None if f else o for f, o in zip(flat, out)]


def _bezier_point(Pw, s):
    """Point of the rational Bezier curve ``Pw`` (homogeneous) at ``s`` (de Casteljau)."""
    q = np.array(Pw, float)
    while len(q) > 1:
        q = (1 - s) * q[:-1] + s * q[1:]
    return q[0, :3] / q[0, 3]


class _Sampled:
    """Any other curve: sign changes at samples, refined on the curve (bracketed)."""

    def __init__(self, edge):
        self.edge = edge
        self.ts = np.linspace(edge.FirstParameter, edge.LastParameter, _SAMPLES)
        self.pts = np.array([_vec(edge.valueAt(t)) for t in self.ts])

    def roots(self, n, d, tol):
        g = self.pts @ n - d
        if np.all(np.abs(g) <= tol):
            return None
        out = []
        for i in np.nonzero(np.sign(g[:-1]) * np.sign(g[1:]) <= 0)[0]:
            a, b, ga = self.ts[i], self.ts[i + 1], g[i]
            for _ in range(60):
                m = 0.5 * (a + b)
                gm = _vec(self.edge.valueAt(m)) @ n - d
                if (gm <= 0) == (ga <= 0):
                    a, ga = m, gm
                else:
                    b = m
                if b - a <= 1e-15 * max(1.0, abs(b)):
                    break
            out.append(_vec(self.edge.valueAt(0.5 * (a + b))))
        return out


def _edge_height_form(edge):
    curve = edge.Curve
    try:
        if isinstance(curve, (Part.Line, Part.LineSegment)):
            return _Line(edge)
        if isinstance(curve, (Part.Circle, Part.Ellipse)):
            return _Conic(edge)
        if isinstance(curve, (Part.BSplineCurve, Part.BezierCurve)):
            return _Spline(edge)
    except (ValueError, Part.OCCError):
        pass
    return _Sampled(edge)


class EdgeCrossings:
    """Crossings of the planes ``n . x = d`` with the edges of a :class:`BRepIndex`
    (see the module docstring). ``at(k, d)`` -> ([Crossing], in_plane) for edge k."""

    def __init__(self, index, normal, tol):
        self.index, self.n, self.tol = index, np.asarray(normal, float), tol
        self._forms, self._cache, self._range, self._roots = {}, {}, {}, {}

    def height_range(self, k):
        """Bounds of ``n . x`` over edge k (its bounding box)."""
        if k not in self._range:
            self._range[k] = box_heights(self.index.edges[k].BoundBox, self.n)
        return self._range[k]

    def _form(self, k):
        if k not in self._forms:
            self._forms[k] = _edge_height_form(self.index.edges[k])
        return self._forms[k]

    def prefetch(self, levels):
        """Solve every B-spline edge for all of ``levels`` within its height range at once
        (``_Spline.roots_at``); ``at`` then takes those roots instead of solving each level."""
        for k in range(len(self.index.edges)):
            budget.check("crossing the edges with the planes")
            lo, hi = self.height_range(k)
            etol = max(self.tol, self.index.edge_tol[k])
            ds = [d for d in levels if lo - etol <= d <= hi + etol and (k, d) not in self._cache]
            form = self._form(k) if ds else None
            if hasattr(form, "roots_at"):
                self._roots.update(((k, d), r) for d, r in zip(ds, form.roots_at(self.n, ds, etol)))

    def at(self, k, d):
        key = (k, d)
        if key not in self._cache:
            self._cache[key] = self._compute(k, d)
        return self._cache[key]

    def _compute(self, k, d):
        idx = self.index
        etol = max(self.tol, idx.edge_tol[k])
        lo, hi = self.height_range(k)
        if d < lo - etol or d > hi + etol:
            return [], False
        out = []
        for vi in idx.edge_vertices[k]:
            if vi >= 0 and not any(c.key == ("v", vi) for c in out):
                V = idx.vertices[vi]
                g = V @ self.n - d
                vtol = max(self.tol, idx.vertex_tol[vi])
                if abs(g) <= vtol:
                    out.append(Crossing(("v", vi), V - g * self.n, max(10 * self.tol, 4 * vtol)))
        roots = self._roots.pop((k, d)) if (k, d) in self._roots else self._form(k).roots(self.n, d, etol)
        if roots is None:
            return out, True
        radius = max(10 * self.tol, 4 * idx.edge_tol[k])
        for j, p in enumerate(roots):
            if any(np.linalg.norm(p - c.point) <= c.radius for c in out):
                continue                     # the root is a vertex already counted
            out.append(Crossing(("e", k, j), p, radius))
        return out, False

    def in_plane_polyline(self, k):
        """Points of edge k (in the plane) within ``tol`` (OCC's deflection), with its
        vertices' indices: (points (m, 3), (v0, v1), closed). The points run along the edge's
        parameter; ``v0`` is the vertex at the first of them, whichever way the edge's
        ``Vertexes`` list them (they follow the order the file stores them in)."""
        e = self.index.edges[k]
        if isinstance(e.Curve, (Part.Line, Part.LineSegment)):
            pts = np.array([_vec(e.valueAt(e.FirstParameter)), _vec(e.valueAt(e.LastParameter))])
        else:
            pts = np.array([_vec(p) for p in e.discretize(Deflection=self.tol)])
        v0, v1 = self.index.edge_vertices[k]
        if v0 >= 0 and v1 != v0:
            V = self.index.vertices
            if np.linalg.norm(V[v0] - pts[0]) + np.linalg.norm(V[v1] - pts[-1]) > \
                    np.linalg.norm(V[v1] - pts[0]) + np.linalg.norm(V[v0] - pts[-1]):
                v0, v1 = v1, v0
        return pts, (v0, v1), e.isClosed()

