"""Elementary faces (planes, cylinders, cones, spheres, tori) for the exact analytic route.

``elementary_face(face)`` reads the surface's frame from FreeCAD (centre, axis, radii;
``X`` and ``Y`` from the surface's own points, so OCC's parametrisation is kept exactly,
direct or indirect frame alike), checks it against ``Surface.value`` at a test point,
and returns an :class:`ElementaryFace` (or None: the face goes the B-spline way). The
face's trimming loops (``convert.FaceLoops``, in its own parameters) are built the
first time a plane hits it.
"""
import math

import numpy as np

import FreeCAD
import Part

from freecad_cagd.core.sections import analytic

from .convert import FaceLoops

_MARGIN = 1e-3   # carriers reach this fraction of the face's parameter range beyond it


def _vec(v):
    return np.array([v.x, v.y, v.z], float)


def _unit(w):
    return w / np.linalg.norm(w)


def _radial(surf, C, A, u, v):
    """Unit radial direction of the surface point ``(u, v)`` about the axis ``C, A``."""
    p = _vec(surf.value(u, v)) - C
    return _unit(p - (p @ A) * A)


class ElementaryFace:
    """An elementary face: ``kind``, its core surface, ``section(n, d, tol)``,
    ``contains_uv(uv)``, ``contains_point(p, tol)``."""

    def __init__(self, face, kind, model):
        self.face, self.kind, self.model = face, kind, model
        self._loops = None
        u0, u1, v0, v1 = face.ParameterRange
        self.v_range = (v0 - _MARGIN * (v1 - v0) - _MARGIN, v1 + _MARGIN * (v1 - v0) + _MARGIN)

    @property
    def loops(self):
        if self._loops is None:
            self._loops = FaceLoops(self.face)
        return self._loops

    def section(self, n, d, tol):
        if self.kind == "plane":
            u0, u1, v0, v1 = self.loops.box
            mu, mv = _MARGIN * (u1 - u0) + _MARGIN, _MARGIN * (v1 - v0) + _MARGIN
            return analytic.plane_section(self.model, n, d, (u0 - mu, u1 + mu, v0 - mv, v1 + mv), tol)
        if self.kind == "cone":
            return analytic.cone_section(self.model, n, d, self.v_range, tol)
        if self.kind == "sphere":
            frame, radius = self.model
            return analytic.sphere_section(frame, radius, n, d, tol)
        return analytic.torus_section(self.model, n, d, tol)

    def implicit(self):
        """The implicit equation of a cone, cylinder, sphere or torus (``core.sections.analytic``:
        for certifying its section's spans, ``core.curves.certify``), None for a plane."""
        if self.kind in ("cone", "torus"):
            return self.model.implicit()
        if self.kind == "sphere":
            return analytic.sphere_implicit(*self.model)
        return None

    def contains_uv(self, uv):
        return self.loops.contains_one(uv[0], uv[1])

    def contains_point(self, p, tol):
        """Whether an isolated section point lies on the face (OCC's classification, with
        the face's boundary counting as inside)."""
        return bool(self.face.isInside(FreeCAD.Vector(*map(float, p)), max(tol, self.face.Tolerance), True))


def _frame(surf, C, A, v_radial):
    A = _unit(A)
    X = _radial(surf, C, A, 0.0, v_radial)
    Y = _radial(surf, C, A, 0.5 * math.pi, v_radial)
    return analytic.Frame(C, A, X, Y)


def _model(surf):
    """(kind, core model) of an elementary Part surface, or None."""
    if isinstance(surf, Part.Plane):
        O = _vec(surf.value(0, 0))
        X, Y = _vec(surf.value(1, 0)) - O, _vec(surf.value(0, 1)) - O
        return "plane", analytic.Frame(O, np.cross(X, Y), X, Y)
    if isinstance(surf, Part.Cylinder):
        frame = _frame(surf, _vec(surf.Center), _vec(surf.Axis), 0.0)
        return "cone", analytic.ConeSurface(frame, surf.Radius, 0.0)
    if isinstance(surf, Part.Cone):
        v_radial = 0.0 if surf.Radius > 0 else 1.0
        frame = _frame(surf, _vec(surf.Center), _vec(surf.Axis), v_radial)
        return "cone", analytic.ConeSurface(frame, surf.Radius, surf.SemiAngle)
    if isinstance(surf, Part.Sphere):
        return "sphere", (_frame(surf, _vec(surf.Center), _vec(surf.Axis), 0.0), surf.Radius)
    if isinstance(surf, Part.Toroid):
        frame = _frame(surf, _vec(surf.Center), _vec(surf.Axis), 0.0)
        return "torus", analytic.TorusSurface(frame, surf.MajorRadius, surf.MinorRadius)
    return None


def _point_of(kind, model, u, v):
    if kind == "plane":
        return model.C + u * model.X + v * model.Y
    if kind == "sphere":
        frame, R = model
        return frame.C + R * math.cos(v) * frame.ring(np.array([u]))[0] + R * math.sin(v) * frame.A
    return model.point(np.array([u]), np.array([v]))[0]


def elementary_face(face):
    """The :class:`ElementaryFace` of ``face``, or None when its surface is not elementary
    (or its parametrisation is not the one :mod:`core.sections.analytic` writes)."""
    surf = face.Surface
    found = _model(surf)
    if found is None:
        return None
    kind, model = found
    u, v = 0.7, 0.3
    size = max(face.BoundBox.DiagonalLength, 1e-9)
    if np.linalg.norm(_point_of(kind, model, u, v) - _vec(surf.value(u, v))) > 1e-9 * size:
        return None
    return ElementaryFace(face, kind, model)
