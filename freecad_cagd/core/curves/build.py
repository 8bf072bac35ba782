"""Adaptive construction of cubic Hermite chains on a carrier, checked against the true curve.

Input: a *carrier* (the true curve, known implicitly: e.g. ``F(s, t) = 0`` on a patch)
and for each curve an ordered list of carrier parameters ``q`` of true points (the
tracer's nodes). The carrier answers, for rows of parameters ``q`` with the curve id
of each row (all curves are processed together, vectorised):

* ``jet(q, ids) -> (points, unit_tangents, dq_du)``: sketch-plane points, unit
  tangents (any sign) and the parameter velocity per unit arc length;
* ``project(q, ids, iterations) -> q``: the foot of ``q`` on the true curve (Newton; two
  steps from the check's guesses: further steps move the points by less than 1e-5 tol on
  the benchmark faces), and ``project_points(q, ids, iterations) -> (q, points)``;
* ``points(q, ids) -> points``;
* optionally ``monotone = True``: the parameter runs monotonically along each curve, so
  a span whose parameter guesses do not run from its start parameter to its end one in
  steps of ``SPREAD`` times the equal step at least and at most ``1 / SPREAD`` times it takes
  equal parameter steps instead (the Hermite guess overshoots or crowds where ``dq/du``
  changes fast along the span: on an offset, ``dt/du = 1 / (|P'| (1 - s d k))`` at a node on a
  tight bend of radius ``1/k`` just above ``d`` is ten times its value a span later; checks
  crowded at one end miss the error elsewhere, and the split at the middle check then cuts
  off one sample a level);
* optionally ``check_points(q_a, q_b, guess, ids) -> (q, points)``: true check points of
  the spans from ``q_a`` to ``q_b`` near the guesses (m, CHECKS, 2), in place of their
  projections (a carrier that holds true points already, such as sampled offsets).

Each span between consecutive nodes ``p_i, p_{i+1}`` is the cubic Hermite span with
end derivatives ``h_i T_i``, ``h_i T_{i+1}`` (``h_i = |p_{i+1} - p_i|``, ``T`` the
oriented unit tangents), so the chain is C1 in the global parameter ``sum h``; its
geometric error falls as ``h^4``. The error of a span is measured against the TRUE
curve: at ``CHECKS`` interior parameters ``w_j = j / (CHECKS + 1)`` the parameter-space
Hermite guess (same construction with ``dq/du``) is projected onto the true curve and
the distance of that true point to the span is found by Newton foot points
(``bezier_spans.foot_points``); points the span absorbed when it was merged count too.

1. *Refine*: spans with error above ``tol`` and a chord longer than ``tol`` are split at
   the projected middle point, until every span is within ``tol`` (at most ``MAX_LEVELS`` rounds; what is still
   above is reported in ``check["max_error"]``).
2. *Coarsen*: in passes over alternating node parities, a node is removed when the
   span that replaces its two spans is still within ``tol`` at its check points and
   at every true point absorbed so far (greedy; stops when two passes remove nothing).
   A span's error grows as ``h^4``, so the two spans' errors ``e_l``, ``e_r`` predict the
   merged one as ``(e_l^(1/4) + e_r^(1/4))^4``; only the nodes where that is at most
   ``PREDICT_SLACK tol`` are checked (the others would almost never pass).

Every check is kept by the labels of the span's two nodes (``_Checked``): the final
spans take their errors and true check points from their latest check, not from a
check of their own.

The result is "checked at CHECKS points per span" (``check["certified"] = False``): no
bound covers the whole span.
"""
import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.grouped import maximum_at

from . import bezier_spans
from .chain import SpanChain

CHAIN_SHARE = 0.75  # share of a sketch's tolerance a section chain may use (the rest: its written form)
CHECKS = 5  # interior check points per span (odd: the middle one is the split point)
MAX_LEVELS = 40
MAX_GROWTH = 64  # refinement stops once the nodes of a build have grown this many times
MAX_PASSES = 24
SPREAD = 0.25  # a monotone carrier's guesses keep steps within this factor of equal ones (see above)
PREDICT_SLACK = 2.0  # a removal is tried where (e_left^(1/4) + e_right^(1/4))^4 <= PREDICT_SLACK tol


def _param_hermite(q0, g0, q1, g1, w):
    """Cubic Hermite in parameter space at local ``w`` (k,): rows (m, k, 2)."""
    w = w[None, :, None]
    h00 = (1 + 2 * w) * (1 - w) ** 2
    h10 = w * (1 - w) ** 2
    h01 = w * w * (3 - 2 * w)
    h11 = w * w * (w - 1)
    return h00 * q0[:, None] + h10 * g0[:, None] + h01 * q1[:, None] + h11 * g1[:, None]


class _Nodes:
    """Flat node arrays of all curves (sorted by curve, then along the curve)."""

    def __init__(self, carrier, q, ids, gap):
        self.carrier = carrier
        self.q, self.ids = q, ids
        self.P, self.T, self.D = carrier.jet(q, ids)
        self.label = np.arange(len(ids))
        # a node repeating its predecessor (a tracer's closing point) has no chord to orient it by
        same = np.concatenate([[False], (ids[1:] == ids[:-1]) & (np.linalg.norm(np.diff(self.P, axis=0), axis=1)
                                                                  <= gap)])
        if same.any():
            self.delete(np.nonzero(same)[0])
        self._orient(np.ones(len(self.ids), bool))

    def _orient(self, which):
        """Tangents of the nodes ``which`` point along the curve (central chord direction)."""
        n = len(self.ids)
        nxt = np.minimum(np.arange(n) + 1, n - 1)
        prv = np.maximum(np.arange(n) - 1, 0)
        nxt = np.where(self.ids[nxt] == self.ids, nxt, np.arange(n))
        prv = np.where(self.ids[prv] == self.ids, prv, np.arange(n))
        chord = self.P[nxt] - self.P[prv]
        flip = which & (np.einsum("kd,kd->k", chord, self.T) < 0)
        self.T[flip] *= -1
        self.D[flip] *= -1

    def span_starts(self):
        return np.nonzero(self.ids[:-1] == self.ids[1:])[0]

    def spans(self, a, b):
        """Hermite spans from nodes ``a`` to nodes ``b``: (cp, h, param start/end derivatives)."""
        h = np.linalg.norm(self.P[b] - self.P[a], axis=1)
        cp = bezier_spans.hermite_cubic(self.P[a], h[:, None] * self.T[a], self.P[b], h[:, None] * self.T[b])
        return cp, h, h[:, None] * self.D[a], h[:, None] * self.D[b]

    def insert(self, after, q, ids):
        """New nodes (parameters ``q``) after the nodes ``after`` (sorted)."""
        P, T, D = self.carrier.jet(q, ids)
        guide = self.T[after] + self.T[after + 1]
        flip = np.einsum("kd,kd->k", guide, T) < 0
        T[flip] *= -1
        D[flip] *= -1
        pos = after + 1
        fresh = np.arange(len(ids)) + self.label.max() + 1
        self.q = np.insert(self.q, pos, q, axis=0)
        self.ids = np.insert(self.ids, pos, ids)
        self.P = np.insert(self.P, pos, P, axis=0)
        self.T = np.insert(self.T, pos, T, axis=0)
        self.D = np.insert(self.D, pos, D, axis=0)
        self.label = np.insert(self.label, pos, fresh)

    def delete(self, idx):
        keep = np.ones(len(self.ids), bool)
        keep[idx] = False
        for name in ("q", "ids", "P", "T", "D", "label"):
            setattr(self, name, getattr(self, name)[keep])


class _Checked:
    """The latest check of every span checked so far, by the labels of its two nodes: its
    error and true check points (a span's nodes never change, so a result stays valid
    while both nodes remain neighbours)."""

    def __init__(self):
        self.keys, self.err, self.truth = [], [], []

    @staticmethod
    def key(nodes, a, b):
        return nodes.label[a].astype(np.int64) * (1 << 31) + nodes.label[b]

    def add(self, keys, err, truth):
        self.keys.append(keys)
        self.err.append(err)
        self.truth.append(truth)

    def get(self, keys):
        """(errors, true check points) of the spans ``keys`` (each must have been checked)."""
        allkeys = np.concatenate(self.keys)
        last = len(allkeys) - 1 - np.unique(allkeys[::-1], return_index=True)[1]  # latest entry per key
        order = np.argsort(allkeys[last])
        rows = last[order][np.searchsorted(allkeys[last][order], keys)]
        return np.concatenate(self.err)[rows], np.concatenate(self.truth)[rows]


def _check(nodes, a, b, extra=None, extra_span=None):
    """Errors (m,) of the spans a -> b against the true curve, the true check points
    (m, CHECKS, dim) and the projected parameters (m, CHECKS, 2).

    ``extra`` (e, dim) true points each belonging to span ``extra_span`` (e,)."""
    cp, h, g0, g1 = nodes.spans(a, b)
    w = np.arange(1, CHECKS + 1) / (CHECKS + 1.0)
    guess = _param_hermite(nodes.q[a], g0, nodes.q[b], g1, w)
    if getattr(nodes.carrier, "monotone", False):  # guesses crowded or out of order: equal steps
        qa, qb = nodes.q[a], nodes.q[b]
        chord = qb - qa
        steps = np.einsum("mkd,md->mk", np.diff(np.concatenate([qa[:, None], guess, qb[:, None]], axis=1), axis=1),
                          chord) * ((CHECKS + 1) / np.maximum(np.einsum("md,md->m", chord, chord), 1e-300))[:, None]
        spread = ((steps >= SPREAD) & (steps <= 1.0 / SPREAD)).all(axis=1)
        guess = np.where(spread[:, None, None], guess, qa[:, None] + w[None, :, None] * chord[:, None])
    if hasattr(nodes.carrier, "check_points"):  # true points the carrier knows already
        qt, truth = nodes.carrier.check_points(nodes.q[a], nodes.q[b], guess, nodes.ids[a])
    else:
        ids = np.repeat(nodes.ids[a], CHECKS)
        qt, truth = nodes.carrier.project_points(guess.reshape(-1, 2), ids, iterations=2)
        qt, truth = qt.reshape(guess.shape), truth.reshape(len(a), CHECKS, -1)
    moved = np.linalg.norm(qt - guess, axis=-1)
    reach = np.linalg.norm(nodes.q[b] - nodes.q[a], axis=1)[:, None]
    # from the span's own parameters two Newton steps settle the check points (against 8 steps:
    # within 4e-12 on the benchmark faces, whose tolerances are 1e-6 and more)
    _, dist = bezier_spans.foot_points(cp, truth, np.broadcast_to(w, truth.shape[:2]), iterations=2)
    dist = np.where(np.isfinite(dist) & (moved <= 0.5 * reach + 1e-300), dist, np.inf)
    err = dist.max(axis=1)
    if extra is not None and len(extra):
        de = bezier_spans.chord_foot_distances(cp[extra_span], extra[:, None])
        maximum_at(err, extra_span, de[:, 0])
    return err, truth, qt


def _refine(nodes, tol, checked):
    """Split spans above ``tol`` until none is; a span checked once and found within ``tol``
    is not checked again (its two nodes, by label, stay as they are). A span is not split
    where its middle check point is no true point (its projection failed: a degenerate
    patch, where the parameters barely move the point), nor once the nodes have grown
    ``MAX_GROWTH`` times: such spans keep their error, which ``check["max_error"]`` reports."""
    passed = np.zeros(0, np.int64)  # label pairs of the spans found within tol
    limit = MAX_GROWTH * len(nodes.ids) + MAX_GROWTH
    for level in range(MAX_LEVELS + 1):  # the last level only checks (every span is checked)
        budget.check("refining curve spans")
        s = nodes.span_starts()
        key = checked.key(nodes, s, s + 1)
        fresh = ~np.isin(key, passed)
        s, key = s[fresh], key[fresh]
        if not len(s):
            return
        err, truth, qt = _check(nodes, s, s + 1)
        checked.add(key, err, truth)
        # a span no longer than tol is within tol of the curve near it: not split again
        # (at a singular point the tangent is undefined and the check never passes)
        bad = (err > tol) & (np.linalg.norm(nodes.P[s + 1] - nodes.P[s], axis=1) > tol)
        mid = qt[:, CHECKS // 2]
        bad &= np.isfinite(truth[:, CHECKS // 2]).all(axis=1) & _projected_near(nodes, s, mid)
        passed = np.union1d(passed, key[~bad])
        if not bad.any() or len(nodes.ids) + int(bad.sum()) > limit or level == MAX_LEVELS:
            return
        split = s[bad]
        nodes.insert(split, mid[bad], nodes.ids[split])


def _projected_near(nodes, s, mid):
    """Whether the middle check points ``mid`` of the spans ``s`` are finite and within the span's
    parameter reach (the distance between its end parameters) of its ends' midpoint."""
    q0, q1 = nodes.q[s], nodes.q[s + 1]
    reach = np.linalg.norm(q1 - q0, axis=1)
    return np.isfinite(mid).all(axis=1) & (np.linalg.norm(mid - 0.5 * (q0 + q1), axis=1) <= reach)


def _coarsen(nodes, tol, checked):
    absorbed = np.zeros((0, nodes.P.shape[1]))
    owner = np.zeros(0, int)  # label of the start node of the span holding the point
    quiet = 0
    refused = set()  # (previous, node, next) labels of removals found above tol: they stay so
    for p in range(MAX_PASSES):
        budget.check("coarsening curve spans")
        n = len(nodes.ids)
        inner = np.zeros(n, bool)
        inner[1:-1] = (nodes.ids[:-2] == nodes.ids[1:-1]) & (nodes.ids[1:-1] == nodes.ids[2:])
        first = np.searchsorted(nodes.ids, nodes.ids)
        cand = np.nonzero(inner & ((np.arange(n) - first) % 2 == p % 2))[0]
        triples = list(zip(nodes.label[cand - 1].tolist(), nodes.label[cand].tolist(), nodes.label[cand + 1].tolist()))
        fresh = np.array([t not in refused for t in triples], bool)
        cand, triples = cand[fresh], [t for t, f in zip(triples, fresh) if f]
        if cand.size:  # only removals the h^4 law expects within PREDICT_SLACK tol are checked
            e_left = checked.get(checked.key(nodes, cand - 1, cand))[0]
            e_right = checked.get(checked.key(nodes, cand, cand + 1))[0]
            with np.errstate(invalid="ignore"):
                likely = (np.sqrt(np.sqrt(e_left)) + np.sqrt(np.sqrt(e_right))) ** 4 <= PREDICT_SLACK * tol
            cand, triples = cand[likely], [t for t, f in zip(triples, likely) if f]
        accepted = np.zeros(0, int)
        if cand.size:
            slot = {int(lab): k for k, lab in enumerate(nodes.label[cand - 1])}
            slot.update({int(lab): k for k, lab in enumerate(nodes.label[cand])})
            mine = np.array([slot.get(int(o), -1) for o in owner], int)
            sel = mine >= 0
            extra = np.vstack([absorbed[sel], nodes.P[cand]])
            extra_span = np.concatenate([mine[sel], np.arange(cand.size)])
            err, truth, _ = _check(nodes, cand - 1, cand + 1, extra, extra_span)
            ok = err <= tol
            accepted = cand[ok]
            checked.add(checked.key(nodes, accepted - 1, accepted + 1), err[ok], truth[ok])
            refused.update(t for t, e in zip(triples, err) if not e <= tol)
        if accepted.size:
            gone = set(nodes.label[accepted].tolist())
            prev_label = dict(zip(nodes.label[accepted].tolist(), nodes.label[accepted - 1].tolist()))
            absorbed = np.vstack([absorbed, nodes.P[accepted]])
            owner = np.concatenate([owner, nodes.label[accepted - 1]])
            owner = np.array([prev_label[o] if o in gone else o for o in owner.tolist()], int)
            nodes.delete(accepted)
            quiet = 0
        else:
            quiet += 1
            if quiet >= 2:
                break
    return absorbed, owner


def build_chains(carrier, polylines, tol):
    """Cubic Hermite chains (one per parameter polyline of true points) within ``tol``.

    ``polylines``: list of (k_i, 2) carrier parameters (the curve id of polyline ``i`` is
    ``i``). Returns a list of :class:`SpanChain` (``carriers = [carrier]``, ``qcp`` the
    spans' parameter images, ``truth`` the true points the check used)."""
    if not polylines:
        return []
    q = np.vstack([np.asarray(pl, float).reshape(-1, 2) for pl in polylines])
    ids = np.repeat(np.arange(len(polylines)), [len(pl) for pl in polylines])
    nodes = _Nodes(carrier, q, ids, 1e-3 * tol)
    checked = _Checked()
    _refine(nodes, tol, checked)
    absorbed, owner = _coarsen(nodes, tol, checked)
    s = nodes.span_starts()
    if not len(s):  # every polyline was one point (its nodes repeat each other)
        return [None] * len(polylines)
    slot = {int(lab): k for k, lab in enumerate(nodes.label[s])}
    extra_span = np.array([slot[int(o)] for o in owner], int)
    err, truth = checked.get(checked.key(nodes, s, s + 1))
    cp, h, g0, g1 = nodes.spans(s, s + 1)
    qa, qb = nodes.q[s], nodes.q[s + 1]
    qcp = np.stack([qa, qa + g0 / 3.0, qb - g1 / 3.0, qb], axis=1)  # the parameter Hermite as Bezier
    out = []
    bounds = np.searchsorted(nodes.ids[s], np.arange(len(polylines) + 1))
    for i in range(len(polylines)):
        j0, j1 = bounds[i], bounds[i + 1]
        if j1 == j0:
            out.append(None)
            continue
        span = slice(j0, j1)
        pts = np.vstack([nodes.P[s[span]], nodes.P[s[j1 - 1] + 1][None], truth[span].reshape(-1, truth.shape[2]),
                         absorbed[(extra_span >= j0) & (extra_span < j1)]])
        check = {"certified": False, "points_per_span": CHECKS, "max_error": float(err[span].max()), "tol": tol}
        out.append(SpanChain(cp[span], np.concatenate([[0.0], np.cumsum(h[span])]), carriers=[carrier],
                             span_carrier=np.zeros(j1 - j0, int), curve_ids=np.full(j1 - j0, i), qcp=qcp[span],
                             check=check, truth=pts))
    return out
