"""The section curve of one Bézier patch: ``F = N - d W = 0`` on [0, 1]^2, and what its
two paths share.

``F(s, t) = n . (X, Y, Z)(s, t) - d W(s, t)`` is built exactly from the homogeneous
Bernstein coefficients of the patch (notes, section 4); its Bernstein coefficients
are ``W_ij (h_ij - d)`` with ``h_ij = n . P_ij``, so a patch whose control heights are
all strictly on one side of ``d`` is skipped (convex hull property).

Two paths are chosen per (patch, plane) with the critical values of the height
function (``sections.height``): the *regular* path (``sections.regular``) for levels
away from every critical value, the *exact* path (``sections.exact_path``) at and near
them; their pieces then become chains of spans on the true curve (``core.curves``).
Here: ``PatchGeometry`` (the power forms ``X, Y, Z, W`` and lifting to 3-D), ``powers``
(power rows and their derivatives), ``newton_correction`` (one Newton step onto
``F = 0``) and ``height_of``.
"""
import numpy as np

from freecad_cagd.core.poly.dense import eval2, power_rows
from freecad_cagd.core.sections.height import HeightFunction


class PatchGeometry:
    """Power-form coefficients of a patch, stacked [X, Y, Z, W] (4, p+1, q+1), from ``Pw``."""

    def __init__(self, Pw):
        from freecad_cagd.core.poly.dense import power_coefficients
        self.Pw = np.asarray(Pw, dtype=float)
        self.C = power_coefficients(np.moveaxis(self.Pw, -1, 0))
        self.degree = (self.Pw.shape[0] - 1, self.Pw.shape[1] - 1)

    def lift(self, uv):
        """3-D points of local parameters ``uv`` (k, 2)."""
        uv = np.asarray(uv, dtype=float).reshape(-1, 2)
        vals = np.stack([eval2(c, uv[:, 0], uv[:, 1]) for c in self.C], axis=-1)
        return vals[:, :3] / vals[:, 3:4]


def powers(x, n):
    """x^0..x^(n-1) and their derivatives, rows (k, n)."""
    p = power_rows(x, n)
    dp = np.zeros((x.size, n))
    dp[:, 1:] = p[:, :-1] * np.arange(1, n)
    return p, dp


def newton_correction(f, fs, ft):
    """The Newton step onto ``F = 0`` along ``grad F`` from values ``f`` and partials ``fs``,
    ``ft`` (rows): ``f grad F / |grad F|^2`` (zero where the gradient vanishes)."""
    g2 = fs * fs + ft * ft
    r = np.where(g2 > 1e-300, f / np.where(g2 > 1e-300, g2, 1.0), 0.0)
    out = np.empty(np.shape(r) + (2,))
    out[..., 0], out[..., 1] = r * fs, r * ft
    return out


def height_of(Pw, normal):
    """The :class:`HeightFunction` of a patch's ``Pw`` for ``normal`` (what :func:`exact_section` takes)."""
    return HeightFunction(Pw, normal)
