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

Its joints (``Piece.joints``) are the breaks where one carrier curve meets the next.

The piece's ``frames`` read the exact frames' Chebyshev interpolant (``frame_interpolant``:
the same parametrisation, within about 1e-12 of the chain's size), which costs a fraction
of them; ``frames(ts, exact=True)`` evaluates them (``Piece.exact``), for the points that
are reported or written. Pieces of chains on one carrier are evaluated together where asked
together (``Piece.exact_many``, ``offsets.pieces.exact_arrays``), and ``prebuild`` builds their
interpolants together: each call of the carrier costs about 0.3 ms however few its points.

Only chains whose every span lies on a carrier with ``curvature_frames`` qualify
(sections of Bezier patches); for the others ``piece_from_chain`` returns None.
"""
import numpy as np

from freecad_cagd.core.offsets.pieces import Piece

from . import bezier_spans
from .chain import by_carrier
from .frame_interpolant import FrameInterpolant, build_together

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
        return self.at(*self.chain.locate(u))

    def at(self, idx, w):
        """The frames at local parameters ``w`` of the spans ``idx`` (each span's own, its
        ends included: the chain is G1 only, so its speed may jump at a break)."""
        return _frames_together([self], [idx], [w])[0]


def _frames_together(frames, idx_list, w_list):
    """``frames[k].at(idx_list[k], w_list[k])`` for every ``k``, one ``curvature_frames`` call per
    carrier for all of them (``by_carrier``)."""
    raw = [(np.empty((len(w), 2)), np.empty((len(w), 2)), np.empty(len(w))) for w in w_list]
    for carrier, parts, ids, q in by_carrier([f.chain for f in frames], idx_list, w_list):
        P, T, k = carrier.curvature_frames(q, ids)
        start = 0
        for j, rows in parts:
            sl = slice(start, start + len(rows))
            raw[j][0][rows], raw[j][1][rows], raw[j][2][rows] = P[sl], T[sl], k[sl]
            start += len(rows)
    out = []
    for f, idx, w, (P, T, k) in zip(frames, idx_list, w_list, raw):
        g = np.einsum("kj,kjd->kd", bezier_spans.bernstein_rows(2, w), f.dcp[idx])
        sign = np.where(np.einsum("kd,kd->k", g, T) < 0, -1.0, 1.0)
        out.append((P, T * sign[:, None], k * sign, np.hypot(g[:, 0], g[:, 1])))
    return out


def _exact_arrays(frames, ts_list):
    """The exact ``(k, 3, 2)`` frames of several chains' pieces at their parameters (the
    ``Piece.exact_many`` evaluator of these pieces)."""
    located = [f.chain.locate(np.asarray(ts, float).reshape(-1)) for f, ts in zip(frames, ts_list)]
    return [_derivatives(*r) for r in _frames_together(frames, [i for i, _ in located], [w for _, w in located])]


def prebuild(pieces):
    """Build the frame interpolants of ``pieces`` (those not built yet) together: one exact
    evaluation per pass for all chains that share a carrier (``build_together``)."""
    build_together([p.interpolant for p in pieces if p.interpolant is not None],
                   lambda requests: [_derivatives(*r) for r in _frames_together(
                       [it.source for it, _, _ in requests], [s for _, s, _ in requests], [w for _, _, w in requests])])


def _derivatives(P, T, k, s):
    """The piece's ``(k, 3, 2)`` array ``P, P' = s T, P'' = k s^2 N`` (the module docstring)."""
    out = np.empty((len(P), 3, 2))
    out[:, 0], out[:, 1] = P, s[:, None] * T
    out[:, 2] = (k * s * s)[:, None] * np.column_stack([-T[:, 1], T[:, 0]])
    return out


def piece_from_chain(chain):
    """The exact-frame piece of ``chain`` (see the module docstring), or None."""
    if chain.qcp is None or not chain.carriers or np.isnan(chain.qcp).any() or \
            not all(hasattr(c, "curvature_frames") for c in chain.carriers):
        return None

    frames = _ExactFrames(chain)

    def exact(ts):
        return _derivatives(*frames(np.asarray(ts, dtype=float).reshape(-1)))

    fast = FrameInterpolant(lambda idx, w: _derivatives(*frames.at(idx, w)), chain.breaks, source=frames)
    piece = Piece(lambda t: fast([t])[0], (chain.breaks[0], chain.breaks[-1]), chain.breaks[1:-1], None, fast)
    piece.exact = exact
    piece.exact_many = (_exact_arrays, frames)
    piece.interpolant = fast
    piece.joints = tuple(chain.breaks[1:-1][chain.joint_breaks()])
    piece.min_samples = SAMPLES_PER_SPAN
    piece.know_ends(chain.cp[0, 0, :2], chain.cp[-1, -1, :2])  # its end nodes: true points
    return piece
