"""Certified bounds of a section chain's distance to its true curve, span by span.

Span ``i`` of a chain on a :class:`.section_carrier.SectionCarrier` is the plane cubic
``c(w)`` (``cp[i]``) with the parameter image ``q(w) = (s(w), t(w))`` (the cubic ``qcp[i]``) on a
patch whose power forms are ``H = (X, Y, Z)``, ``W`` and ``N = n . H``, cut at level ``d``:
``F = N - d W`` (``P = H / W``). For every ``w`` in ``[0, 1]``:

1. **The image's own mismatch.** ``c(w) - p(q(w)) = g(w) / W(q(w))`` with
   ``g = W(q) c - (H(q) A - d W(q) n A)`` (``A`` the sketch axes, ``p`` the plane point): ``g``
   and ``W(q(w))`` are polynomials in ``w`` (the forms composed with the cubics), so the
   largest absolute Bernstein coefficients of ``g``'s two coordinates and the smallest of
   ``W(q)`` bound ``|c(w) - p(q(w))| <= A_i``.
2. **The image's distance to the curve.** ``|F(q(w))| <= F_i``, its largest absolute
   Bernstein coefficient. On the box ``B`` (the image's control box widened by ``rho |u|``,
   inside the patch's domain ``[0, 1]^2``) the derivative of ``F`` along a fixed unit
   direction ``u`` (across the image at its middle, or along the patch's side where the span
   ends on it: :func:`_directions`) keeps one sign with modulus at least ``g_i > 0`` (its
   tensor Bernstein coefficients on ``B``). Along ``q + tau u`` then ``F`` is monotone with slope at
   least ``g_i``, so it vanishes at some ``|tau| <= r_i = F_i / g_i`` - a point ``q*`` of the true
   curve, provided ``r_i <= rho`` (the segment stays in ``B``).
3. **From parameters to the plane.** On ``B``, ``|dP/du| = |(H_u - P W_u) / W| <= L_i`` from
   the Bernstein bounds of ``H``, ``H_u``, ``W_u`` (largest absolute) and ``W`` (smallest), so
   ``|p(q(w)) - p(q*)| <= L_i r_i`` (the plane projection shortens distances; ``p(q*)`` lies in
   the plane since ``F(q*) = 0``).

Hence every point of the span lies within ``A_i + L_i r_i`` of the true curve: a bound over
the whole span, not a sample. Polynomials are composed in the power basis and converted
to Bernstein form on ``[0, 1]`` (weights ``C(k, j) / C(n, j)``, all in ``[0, 1]``); rounding is
covered by ``ROUNDING`` times the same computation on absolute values. Where a condition
fails (the box leaves the patch, the directional derivative or ``W`` is not bounded away
from zero, ``r_i > rho``) the span gets no bound (``inf``): a refusal, not a guess.

Spans on the straight curves of closed-form carriers (the lines where planes meet planes)
are bounded by their control points' distance to the true segment (:func:`_segment_bounds`),
those on the curves of cones, cylinders, spheres and tori by the surface's implicit equation
restricted to the plane (:func:`_implicit_bounds`).

A bound is a distance to the true curve on the face's surface; where a span ends on a
trimming boundary, the nearest point it guarantees may lie beyond that boundary by at most
the bound's own monotonicity step ``r`` (a fraction of ``rho``, far below the tolerance).
"""
import functools

import numpy as np

from freecad_cagd.core.grouped import maximum_at

from . import bezier_spans
from .bernstein_bounds import ROUNDING, bernstein, compose, derivatives, mul, mul2, on_box

WIDEN = 0.05  # rho: this share of the image's control box, on every side
SPLITS = 2  # halvings of a span whose bound is above the tolerance asked for
IMAGE_DEGREE = 5  # degree of the parameter image the bound is computed on (``fitted_images``)
FOOT_ROUNDS = 2  # slides along the curve towards the span's points


def _directions(qcp, lo, hi):
    """Per span the unit direction ``u`` along which ``F``'s monotonicity is used, and ``rho``.

    Across the image at its middle where the widened box stays inside the patch's domain;
    where the image reaches a side ``s = 0`` or ``1`` (a span ending on the patch's boundary),
    along that side, ``u = (0, 1)``, so the segment ``q +- r u`` stays in the domain (the curve
    crosses the side transversally, so ``F_t`` keeps away from zero there); likewise
    ``u = (1, 0)`` at a side ``t = 0`` or ``1``. An image reaching both kinds of side keeps the
    transversal direction and fails the domain test: no bound."""
    rho = WIDEN * (hi - lo).max(axis=1) + 1e-15
    tangent = bezier_spans.evaluate(bezier_spans.derivative(qcp), np.full((len(qcp), 1), 0.5))[:, 0]
    u = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    u /= np.maximum(np.hypot(*u.T), 1e-300)[:, None]
    out_s = (lo[:, 0] - rho < 0.0) | (hi[:, 0] + rho > 1.0)
    out_t = (lo[:, 1] - rho < 0.0) | (hi[:, 1] + rho > 1.0)
    u[out_s & ~out_t] = (0.0, 1.0)
    u[out_t & ~out_s] = (1.0, 0.0)
    return u, rho


def span_bounds(chains, tol=None):
    """Per chain (a list of arrays, one value per span), an upper bound of the distance of the
    span's points to the true curve (see the module docstring), ``inf`` where there is none
    (no parameter images, a carrier without power forms, or a condition that fails); the spans
    of all chains on one carrier are bounded together. With ``tol``, a span whose bound is
    above it is halved (both the plane span and its image, by de Casteljau: the same points),
    up to ``SPLITS`` times, and gets the largest bound of its parts: the Bernstein bounds
    tighten as the pieces shrink, and a span from one side of its patch to an adjacent one
    becomes parts that each reach one side."""
    out = [np.full(chain.spans, np.inf) for chain in chains]
    groups = {}
    for k, chain in enumerate(chains):
        if chain.qcp is None or not np.isfinite(chain.qcp).all():
            continue
        for c, carrier in enumerate(chain.carriers):
            rows = np.nonzero(chain.span_carrier == c)[0]
            if rows.size and hasattr(carrier, "stacks"):
                groups.setdefault(id(carrier), (carrier, []))[1].append((k, rows))
            elif rows.size and (getattr(carrier, "segments", None) or getattr(carrier, "implicits", None)):
                out[k][rows] = _split_bounds(lambda spans, i: _closed_form_bounds(carrier, spans[0], i),
                                             [chain.cp[rows]], chain.curve_ids[rows], tol)
    for carrier, members in groups.values():
        cp = np.concatenate([chains[k].cp[rows] for k, rows in members])
        qcp = np.concatenate([chains[k].qcp[rows] for k, rows in members])
        ids = np.concatenate([chains[k].curve_ids[rows] for k, rows in members])
        best = _split_bounds(lambda spans, i: _bounds(carrier, spans[0], fitted_images(carrier, *spans, i), i),
                             [cp, qcp], ids, tol)
        at = 0
        for k, rows in members:
            out[k][rows] = best[at:at + rows.size]
            at += rows.size
    return out


def _lobatto(k):
    """``k + 1`` Chebyshev-Lobatto nodes on ``[0, 1]`` (both ends included)."""
    return 0.5 - 0.5 * np.cos(np.pi * np.arange(k + 1) / k)


@functools.lru_cache(maxsize=None)
def _interpolation(k):
    """The inverse of the degree-``k`` Bernstein collocation matrix at :func:`_lobatto` nodes."""
    M = np.linalg.inv(bezier_spans.bernstein_rows(k, _lobatto(k)))
    M.setflags(write=False)
    return M


def fitted_images(carrier, cp, qcp, ids):
    """Parameter images of degree ``IMAGE_DEGREE`` (m, IMAGE_DEGREE + 1, 2 Bezier points) that
    follow both the true curve and the spans ``cp`` point for point: at Chebyshev-Lobatto
    nodes ``w_k`` the foot ``q_k`` on the true curve of the span's point ``c(w_k)`` (from the
    Hermite image ``qcp``: projected onto ``F = 0``, then ``FOOT_ROUNDS`` times slid along the
    curve by ``((c(w_k) - p(q)) . T) dq/du`` and projected again, clipped to the patch's
    domain), interpolated. Any image serves the bound; this one keeps both ``|c(w) - p(q(w))|`` and ``|F(q(w))|`` near the
    span's own error, where the Hermite image (built from end tangents only) drifts."""
    w = _lobatto(IMAGE_DEGREE)
    rows = np.repeat(np.arange(len(ids)), len(w))
    X = np.einsum("kj,mjd->mkd", bezier_spans.bernstein_rows(cp.shape[1] - 1, w), cp).reshape(-1, 2)
    q = np.einsum("kj,mjd->mkd", bezier_spans.bernstein_rows(qcp.shape[1] - 1, w), qcp).reshape(-1, 2)
    curve = ids[rows]
    q = carrier.project(q, curve, iterations=2)
    for _ in range(FOOT_ROUNDS):
        p, T, dq = carrier.jet(q, curve)
        q = carrier.project(q + np.einsum("kd,kd->k", X - p, T)[:, None] * dq, curve, iterations=2)
    # the ends too (a halved span's middle is no node), kept in the patch: any image serves the bound
    q = np.clip(q, 0.0, 1.0).reshape(len(ids), len(w), 2)
    return np.einsum("ij,mjd->mid", _interpolation(IMAGE_DEGREE), q)


def _closed_form_bounds(carrier, cp, ids):
    """Spans on closed-form curves: straight ones by :func:`_segment_bounds`, those on a cone,
    cylinder, sphere or torus by :func:`_implicit_bounds`, the others ``inf``."""
    out = np.full(len(ids), np.inf)
    for i, (a, b) in carrier.segments.items():
        rows = np.nonzero(ids == i)[0]
        if rows.size:
            out[rows] = _segment_bounds(a, b, cp[rows])
    for i, surface in carrier.implicits.items():
        rows = np.nonzero(ids == i)[0]
        if rows.size:
            G, Ga = _in_plane(surface, carrier.level, carrier.normal, carrier.axes, cp[rows, 0])
            out[rows] = _implicit_bounds(G, Ga, cp[rows] - cp[rows, :1])
    return out


def _restricted_quadric(C, M, b, c0, level, normal, E, origin):
    """Power forms (m, 3, 3) in ``xi`` of ``g(xi) = q^T M q + b . q + c``, ``q = Q0 + E xi``, ``Q0 =
    level normal + E origin - C`` (each span's own origin), and the sizes of their terms."""
    Q0 = level * normal + origin @ E.T - C  # (m, 3)
    MQ = Q0 @ M.T
    G = np.zeros((len(origin), 3, 3))
    G[:, 0, 0] = np.einsum("mk,mk->m", Q0, MQ) + Q0 @ b + c0
    G[:, 1, 0] = 2.0 * MQ @ E[:, 0] + b @ E[:, 0]
    G[:, 0, 1] = 2.0 * MQ @ E[:, 1] + b @ E[:, 1]
    G[:, 2, 0], G[:, 1, 1], G[:, 0, 2] = E[:, 0] @ M @ E[:, 0], 2.0 * E[:, 0] @ M @ E[:, 1], E[:, 1] @ M @ E[:, 1]
    aQ = np.abs(level * normal) + np.abs(origin @ E.T) + np.abs(C)  # the sizes Q0 was summed from
    aM = np.abs(M)
    Ga = np.abs(G)
    Ga[:, 0, 0] = np.einsum("mk,mk->m", aQ, aQ @ aM.T) + aQ @ np.abs(b) + abs(float(c0))
    Ga[:, 1, 0] = 2.0 * (aQ @ aM.T) @ np.abs(E[:, 0]) + np.abs(b) @ np.abs(E[:, 0])
    Ga[:, 0, 1] = 2.0 * (aQ @ aM.T) @ np.abs(E[:, 1]) + np.abs(b) @ np.abs(E[:, 1])
    return G, Ga


def _in_plane(surface, level, normal, E, origin):
    """The implicit equation of ``surface`` (``("quadric", C, M, b, c)`` or ``("torus", C, A, R, r)``)
    on the plane, in each span's own coordinates: power forms (m, k, k) and their terms' sizes.
    The torus is ``S^2 - 4 R^2 T`` with the quadrics ``S = |q|^2 + R^2 - r^2``, ``T = |q|^2 - (q . A)^2``."""
    if surface[0] == "quadric":
        return _restricted_quadric(*surface[1:], level, normal, E, origin)
    _, C, A, R, r = surface
    S, Sa = _restricted_quadric(C, np.eye(3), np.zeros(3), R * R - r * r, level, normal, E, origin)
    T, Ta = _restricted_quadric(C, np.eye(3) - np.outer(A, A), np.zeros(3), 0.0, level, normal, E, origin)
    G, Ga = mul2(S, S), mul2(Sa, Sa)
    G[:, :3, :3] -= 4.0 * R * R * T
    Ga[:, :3, :3] += 4.0 * R * R * Ta
    return G, Ga


def _implicit_bounds(G, Ga, local):
    """Spans ``local`` (m, n+1, 2, each in its own coordinates: first point at 0) on ``g = 0``,
    ``g`` the power forms ``G`` (m, k, k) with term sizes ``Ga``: the value along the span
    ``g(c(w))`` is bounded by its Bernstein coefficients; on the span's control box widened by
    ``rho |u|`` the derivative ``D_u g`` along the span's normal ``u`` at its middle keeps one sign
    with modulus at least ``s > 0`` (its tensor Bernstein coefficients on the box), so every
    ``c(w)`` has a zero of ``g`` - a point of the true curve - within ``max |g(c)| / s`` along ``u``,
    provided that is at most ``rho``."""
    pc = bezier_spans.power_coefficients(local)
    along = compose(G[:, None], pc[:, :, 0], pc[:, :, 1])[:, 0]
    along_abs = compose(Ga[:, None], np.abs(pc[:, :, 0]), np.abs(pc[:, :, 1]))[:, 0]
    bG, mG = bernstein(along, along_abs)
    g_max = np.abs(bG).max(axis=1) + mG
    lo, hi = local.min(axis=1), local.max(axis=1)
    rho = WIDEN * (hi - lo).max(axis=1) + 1e-300
    tangent = bezier_spans.evaluate(bezier_spans.derivative(local), np.full((len(local), 1), 0.5))[:, 0]
    u = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    u /= np.maximum(np.hypot(*u.T), 1e-300)[:, None]
    lo, hi = lo - rho[:, None] * np.abs(u), hi + rho[:, None] * np.abs(u)
    Gs, Gt = derivatives(G)
    Gu = u[:, 0, None, None] * Gs + u[:, 1, None, None] * Gt
    box, mbox = on_box(Gu[:, None], lo, hi)
    flat = box[:, 0].reshape(len(local), -1)
    slope = np.maximum(flat.min(axis=1), -flat.max(axis=1)) - mbox[:, 0] - \
        ROUNDING * G.shape[1] ** 2 * np.abs(Ga).max(axis=(1, 2))
    r = g_max / np.where(slope > 0, slope, 1.0)
    return np.where((slope > 0) & (r <= rho), r, np.inf)


def _segment_bounds(a, b, cp):
    """Spans ``cp`` on the straight closed-form curve from ``a`` to ``b``: a span lies in the convex
    hull of its control points and the distance to the segment ``[a, b]`` is convex, so its largest
    value at the control points bounds the whole span (plus rounding)."""
    ab = b - a
    x = cp - a
    u = np.clip(np.einsum("mkd,d->mk", x, ab) / max(float(ab @ ab), 1e-300), 0.0, 1.0)
    gap = np.linalg.norm(x - u[..., None] * ab, axis=2).max(axis=1)
    return gap + ROUNDING * (np.abs(cp).max(axis=(1, 2)) + np.abs(a).max() + np.abs(b).max())


def _split_bounds(bound_of, spans, ids, tol):
    """``bound_of(spans, ids)`` with the halving of :func:`span_bounds` where a bound is above
    ``tol``: ``spans`` are Bezier arrays (m, k, d) halved together by de Casteljau (the plane
    spans and their parameter images: the same points), ``ids`` repeated."""
    owner = np.arange(len(ids))
    best = np.full(len(ids), -np.inf)
    for level in range(SPLITS + 1):
        bound = bound_of(spans, ids)
        again = np.zeros(len(bound), bool) if tol is None or level == SPLITS else bound > tol
        maximum_at(best, owner[~again], bound[~again])
        if not again.any():
            break
        half = np.repeat(np.nonzero(again)[0], 2)
        wa, wb = np.tile([0.0, 0.5], again.sum()), np.tile([0.5, 1.0], again.sum())
        spans = [bezier_spans.segments(a[half], wa, wb) for a in spans]
        ids, owner = ids[half], owner[half]
    return best


def _bounds(carrier, cp, qcp, ids):
    C = carrier.stacks[carrier.patch_of[ids]]  # (m, 5, P, Q): X, Y, Z, W, N
    d = carrier.levels[ids]
    na = carrier.normal @ carrier.axes  # (2,)
    q = bezier_spans.power_coefficients(qcp)  # (m, 4, 2)
    c = bezier_spans.power_coefficients(cp)  # (m, n + 1, 2)
    along = compose(C, q[:, :, 0], q[:, :, 1])
    along_abs = compose(np.abs(C), np.abs(q[:, :, 0]), np.abs(q[:, :, 1]))
    H, W = along[:, :3], along[:, 3]
    Ha, Wa = along_abs[:, :3], along_abs[:, 3]
    F, Fa = along[:, 4] - d[:, None] * W, along_abs[:, 4] + np.abs(d)[:, None] * Wa
    # 1. g = W(q) c - H(q) A + d W(q) n A, two coordinates
    g = mul(W[:, None, :], np.moveaxis(c, 1, 2))
    g[..., :W.shape[1]] += (d[:, None, None] * na[None, :, None]) * W[:, None, :] \
        - np.einsum("mkj,kd->mdj", H, carrier.axes)
    ga = mul(Wa[:, None, :], np.abs(np.moveaxis(c, 1, 2)))
    ga[..., :W.shape[1]] += (np.abs(d)[:, None, None] * np.abs(na)[None, :, None]) * Wa[:, None, :] \
        + np.einsum("mkj,kd->mdj", Ha, np.abs(carrier.axes))
    bg, mg = bernstein(g, ga)
    bW, mW = bernstein(W, Wa)
    bF, mF = bernstein(F, Fa)
    w_min = bW.min(axis=1) - mW
    mismatch = np.hypot(*(np.abs(bg).max(axis=2) + mg).T) / np.where(w_min > 0, w_min, np.nan)
    f_max = np.abs(bF).max(axis=1) + mF
    # 2. the direction u, the box and F's least slope along u on it
    lo, hi = qcp.min(axis=1), qcp.max(axis=1)
    u, rho = _directions(qcp, lo, hi)
    lo, hi = lo - rho[:, None] * np.abs(u), hi + rho[:, None] * np.abs(u)
    inside = (lo >= 0.0).all(axis=1) & (hi <= 1.0).all(axis=1)
    Cs, Ct = derivatives(C)
    Cu = u[:, 0, None, None, None] * Cs + u[:, 1, None, None, None] * Ct  # d/du of the five forms
    Fu = (Cu[:, 4] - d[:, None, None] * Cu[:, 3])[:, None]
    box, mbox = on_box(np.concatenate([C[:, :4], Cu[:, :4], Fu], axis=1), lo, hi)
    flat = box.reshape(box.shape[:2] + (-1,))
    slope = np.maximum(flat[:, 8].min(axis=1), -flat[:, 8].max(axis=1)) - mbox[:, 8]  # |D_u F| >= slope
    w_box = flat[:, 3].min(axis=1) - mbox[:, 3]
    h_max = np.abs(flat[:, :3]).max(axis=2) + mbox[:, :3]
    hu_max = np.abs(flat[:, 4:7]).max(axis=2) + mbox[:, 4:7]
    wu_max = np.abs(flat[:, 7]).max(axis=1) + mbox[:, 7]
    ok = inside & (slope > 0) & (w_box > 0) & (w_min > 0)
    safe_w = np.where(w_box > 0, w_box, 1.0)
    r = f_max / np.where(slope > 0, slope, 1.0)
    lipschitz = np.sqrt(((hu_max + h_max / safe_w[:, None] * wu_max[:, None]) ** 2).sum(axis=1)) / safe_w
    ok &= r <= rho
    return np.where(ok, mismatch + lipschitz * r, np.inf)


def certify_chains(chains):
    """Bound every span of ``chains`` (:func:`span_bounds`, halving spans above each chain's
    ``check["tol"]``) and record it in the chain's ``check``: ``certified_spans`` (spans whose
    bound is within that tolerance), ``spans``, ``bound`` (the largest bound, None where a span
    has none) and ``certified`` (every span within it). A chain so recorded is written into
    sketches as itself (``compact.written_forms``), so the sketch holds the bounded curve."""
    tol = max((c.check.get("tol", 0.0) for c in chains), default=0.0) or None
    for chain, bound in zip(chains, span_bounds(chains, tol)):
        within = int(np.count_nonzero(bound <= chain.check.get("tol", -1.0)))
        worst = float(bound.max()) if bound.size else 0.0
        chain.check.update(certified_spans=within, spans=int(chain.spans), certified=within == chain.spans,
                           bound=worst if np.isfinite(worst) else None)


def certify_components(components):
    """:func:`certify_chains` on the branches of section ``components`` (what their sketches
    write), and each component chain's ``check`` the sum of its branches' (its spans are
    theirs, in order: ``assemble.concatenate``)."""
    with_chains = [c for c in components if c.chain is not None and c.branches]
    certify_chains([b for c in with_chains for b in c.branches])
    for comp in with_chains:
        checks = [b.check for b in comp.branches]
        bounds = [k["bound"] for k in checks]
        done, total = sum(k["certified_spans"] for k in checks), sum(k["spans"] for k in checks)
        comp.chain.check.update(certified_spans=done, spans=total, certified=done == total,
                                bound=None if None in bounds else max(bounds))
