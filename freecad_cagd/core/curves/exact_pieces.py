"""Offset sources read from a chain's true curve, not from its spans.

``piece_from_chain(chain)`` is an ``offsets.pieces.Piece`` over the chain's global
parameter ``u`` whose samples lie ON the carrier's curve with its exact frame: at ``u`` the
span's parameter image (``chain.qcp``) is projected onto the true curve (two Newton steps
onto ``F = 0``, the second one's evaluation giving the frame too) and the carrier gives the
point, the unit tangent ``T`` and the signed curvature ``k`` there
(``SectionCarrier.curvature_frames``, chain rule to second order).
The piece reports ``P' = s T`` and ``P'' = k s^2 N`` (``s = |chain'(u)|``, ``N`` the left
normal), a parametrisation-free stand-in whose point, normal and curvature ``(P' x P'') /
|P'|^3 = k`` are the true curve's, so offsets ``P + s d N`` are points of the true offset
and the cusp distance ``1 / max k`` is found on the true curvature.

Only chains whose every span lies on a carrier with ``curvature_frames`` qualify
(sections of Bezier patches); for the others ``piece_from_chain`` returns None.
"""
import numpy as np

from freecad_cagd.core.offsets.pieces import Piece

from . import bezier_spans
from .chain import by_carrier

SAMPLES_PER_SPAN = 4  # equal steps per span the offset sampler starts from


class _ExactFrames:
    """(points, oriented unit tangents, curvatures, speeds) at chain parameters ``u``: each
    parameter image (``chain.locate``, ``by_carrier``) goes to its carrier's ``curvature_frames``;
    the chain's derivative ``chain'(u)`` (the degree-2 Bezier of ``3 (cp[k+1] - cp[k]) / h_i``,
    made once, not per request) orients the tangent and gives the speed."""

    def __init__(self, chain):
        self.chain = chain
        self.dcp = bezier_spans.derivative(chain.cp) / np.diff(chain.breaks)[:, None, None]

    def __call__(self, u):
        idx, w = self.chain.locate(u)
        P, T, k = np.empty((len(u), 2)), np.empty((len(u), 2)), np.empty(len(u))
        for carrier, parts, ids, q in by_carrier([self.chain], [idx], [w]):
            rows = np.concatenate([r for _, r in parts])
            P[rows], T[rows], k[rows] = carrier.curvature_frames(q, ids)
        g = np.einsum("kj,kjd->kd", bezier_spans.bernstein_rows(2, w), self.dcp[idx])
        sign = np.where(np.einsum("kd,kd->k", g, T) < 0, -1.0, 1.0)
        return P, T * sign[:, None], k * sign, np.hypot(g[:, 0], g[:, 1])


def piece_from_chain(chain):
    """The exact-frame piece of ``chain`` (see the module docstring), or None."""
    if chain.qcp is None or not chain.carriers or np.isnan(chain.qcp).any() or \
            not all(hasattr(c, "curvature_frames") for c in chain.carriers):
        return None

    frames = _ExactFrames(chain)

    def batch(ts):
        u = np.asarray(ts, dtype=float).reshape(-1)
        P, T, k, s = frames(u)
        N = np.column_stack([-T[:, 1], T[:, 0]])
        out = np.empty((len(u), 3, 2))
        out[:, 0], out[:, 1], out[:, 2] = P, s[:, None] * T, (k * s * s)[:, None] * N
        return out

    piece = Piece(lambda t: batch([t])[0], (chain.breaks[0], chain.breaks[-1]), chain.breaks[1:-1], None, batch)
    piece.min_samples = SAMPLES_PER_SPAN
    piece.know_ends(chain.cp[0, 0, :2], chain.cp[-1, -1, :2])  # its end nodes: true points
    return piece
