"""The form a chain is written in: an exact line or arc, else a compact B-spline, else itself.

A chain of cubic Hermite spans needs two poles per span, and one span per patch piece at
least. The written form of a branch that is no line or arc is a B-spline of degree
``DEGREE`` fitted by least squares (:mod:`.lsq_spline`) to points of the TRUE curve, with as
few poles as the search below finds within ``tol`` of them:

* *Samples.* ``PER_CHAIN_SPAN`` points per chain span: its parameter image at equal steps
  projected onto the true curve (so they crowd where the chain's spans do: where the curve
  is hard to follow); their parameter ``u`` is the cumulative chord. Where a fit span
  holds fewer than ``SAMPLES_PER_FIT_SPAN`` samples, the chain spans it meets get twice as
  many (up to ``MAX_PER_CHAIN_SPAN`` per chain span).
* *Fit.* The chain's end points are kept (a closed chain's form ends on its start, like the
  chain's own B-spline). The error is ``max_j |S(u_j) - x_j|`` over the
  samples: an upper bound of the distance of each true sample to the form and of each
  ``S(u_j)`` to the true curve.
* *Knots.* First ``K = m // FIRST_RATIO`` spans for a chain of ``m`` spans, their knots at
  every ``m / K``-th break of the chain (whose spans are short where the curve is hard to
  follow, so the first knots crowd there too), simple knots (C^(DEGREE-1)). At a joint of
  two pieces (two patches' carriers) the section of a C2 surface is C2 but its third
  derivative jumps, which a C^4 quintic follows only as ``h^3``: a joint where the error
  gathers (the samples within ``NEAR`` of its span's length are above ``tol`` and
  ``JOINT_FACTOR`` times above the rest of the span) gets a knot of multiplicity
  ``JOINT_MULT`` (C2).
* *Refinement.* All chains together, at most ``ROUNDS`` fits. Every other span above
  ``tol`` is cut into ``max(2, ceil(1.1 (e / tol)^(1 / (DEGREE + 1))))`` equal spans (the
  error of a degree-p fit falls as ``h^(p+1)``). A chain keeps its own lossless B-spline
  where it has more than ``MAX_SPANS`` spans (the work stays bounded; a long chain already
  has few poles per length), where the form would need more than ``GAIN`` of its poles,
  where a span would hold fewer than ``SAMPLES_PER_FIT_SPAN`` samples at the densest
  sampling, or after ``ROUNDS`` fits.

``fit_points`` runs the same knot search on fixed samples (the offset sampler's true
points of an offset: no resampling; C2 knots at every joint from the start where the hot
joints find nothing; checked between the samples too).

Checked at the samples only (``SAMPLES_PER_FIT_SPAN`` per span at least): sampled, not
certified. A sketch asks for ``CHAIN_SHARE tol``, what its chains are built to
(:mod:`.build`).
"""
import numpy as np

from freecad_cagd.core import budget
from freecad_cagd.core.grouped import maximum_at
from freecad_cagd.core.geom2d import segment_distances

from . import lsq_spline
from .build import CHAIN_SHARE
from .chain import span_steps, true_plane_points_of
from .primitives import Line, recognise

DEGREE = 5
JOINT_MULT = DEGREE - 2
NEAR = 0.15  # share of its span's length around a joint that counts as near it
JOINT_FACTOR = 4.0  # a joint's span this far above every span without a joint gets the joint
PER_CHAIN_SPAN = 4
MAX_PER_CHAIN_SPAN = 48
SAMPLES_PER_FIT_SPAN = DEGREE + 3
FIRST_RATIO = 3
GAIN = 0.85  # a form is sought while it would have at most this share of the chain's own poles
ROUNDS = 8
MAX_SPANS = 100  # longer chains are written as they are (bounded work)


class CompactSpline:
    """A B-spline form {"degree", "knots", "mults", "poles", "weights"}, its sampled error and
    whether it was fitted to given points (``fit_points``) or to points projected from a
    chain (``compact_forms``)."""
    kind = "bspline"

    def __init__(self, spline, error):
        self.spline, self.error, self.to_points = spline, float(error), False

    def to_bspline(self):
        return self.spline


def _samples(chains, counts, before=None):
    """Per chain (TRUE points (R+1, dim), chord parameters (R+1,), parameters of the chain's
    breaks (m+1,)): ``counts[k][i]`` points in span ``i`` of chain ``k``, its parameter image
    at equal steps projected onto the true curve (all chains together; one Newton step from
    the image, which is within the chain's tolerance of the curve), and the chain's end.
    ``before[k]`` = (counts, points) of an earlier sampling whose counts divide these: its
    points are kept and only the new ones projected."""
    before = before or [None] * len(chains)
    layouts, fresh = [], []
    for count, old in zip(counts, before):
        idx, w = span_steps(count, 0)
        known, pos = np.zeros(len(idx), bool), None
        if old is not None:  # keys idx + j / count: j / count and 2j / 2count round to the same float
            old_key = np.add(*span_steps(old[0], 0))
            pos = np.minimum(np.searchsorted(old_key, idx + w), len(old_key) - 1)
            known = old_key[pos] == idx + w
        layouts.append((idx, w, known, pos))
        fresh.append(~known)
    projected = true_plane_points_of(chains, [l[0][f] for l, f in zip(layouts, fresh)],
                                     [l[1][f] for l, f in zip(layouts, fresh)], iterations=1)
    out = []
    for c, (idx, w, known, pos), old, new in zip(chains, layouts, before, projected):
        pts = np.empty((len(idx), c.cp.shape[2]))
        pts[~known] = new
        if old is not None:
            pts[known] = old[1][pos[known]]
        x = np.vstack([pts, c.cp[-1, -1]])
        u = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
        out.append((x, u, np.append(u[:-1][w == 0], u[-1])))
    return out


def _joints(chain, at):
    """Parameters ``at`` of the chain's breaks where one piece (carrier curve) meets the next."""
    return at[1:-1][chain.joint_breaks()]


def _hot_joints(brk, joints, u, err, tol):
    """The joints that get a C2 knot: a joint is hot when
    the samples within ``NEAR`` of its span's length around it are above ``tol`` and
    ``JOINT_FACTOR`` times above the rest of its span."""
    span = np.clip(np.searchsorted(brk, joints, side="right") - 1, 0, len(brk) - 2)
    reach = NEAR * (brk[span + 1] - brk[span])
    near = np.abs(u[None, :] - joints[:, None]) <= reach[:, None]  # (joints, samples)
    inside = (u[None, :] >= brk[span, None]) & (u[None, :] <= brk[span + 1, None])
    at = np.where(near, err[None, :], 0.0).max(axis=1, initial=0.0)
    away = np.where(inside & ~near, err[None, :], 0.0).max(axis=1, initial=0.0)
    return joints[(at > tol) & (at > JOINT_FACTOR * away)]


def _thin_fit_spans(brk, u):
    """The fit spans (breaks ``brk``) holding fewer than ``SAMPLES_PER_FIT_SPAN`` of the samples ``u``."""
    held = np.bincount(np.clip(np.searchsorted(brk, u, side="right") - 1, 0, len(brk) - 2), minlength=len(brk) - 1)
    return np.nonzero(held < SAMPLES_PER_FIT_SPAN)[0]


def _thin_chain_spans(brk, u, at):
    """The chain spans (breaks ``at`` in ``u``) that meet a fit span (breaks ``brk``) holding
    fewer than ``SAMPLES_PER_FIT_SPAN`` samples: they get twice as many samples."""
    g = _thin_fit_spans(brk, u)
    if not len(g):
        return np.zeros(len(at) - 1, bool)
    meets = (at[None, :-1] < brk[g + 1, None]) & (at[None, 1:] > brk[g, None])  # (thin fit spans, chain spans)
    return meets.any(axis=0)


def _with_knots(brk, mult, new, new_mult, scale):
    """Breaks and inner multiplicities with the knots ``new`` (multiplicity ``new_mult``)
    added; a simple knot within rounding of a joint's is that joint's."""
    inner = np.concatenate([brk[1:-1], new])
    m = np.concatenate([mult, np.full(len(new), new_mult, int)])
    order = np.lexsort((-m, inner))
    inner, m = inner[order], m[order]
    keep = np.ones(len(inner), bool)
    keep[1:] = np.diff(inner) > 1e-9 * scale
    return np.concatenate([[brk[0]], inner[keep], [brk[-1]]]), m[keep]


def _split(brk, bad, parts):
    """Knots cutting the spans ``bad`` of ``brk`` into ``parts`` equal pieces each."""
    out = [brk[g] + (brk[g + 1] - brk[g]) * np.arange(1, n) / n for g, n in zip(bad, parts)]
    return np.concatenate(out) if out else np.zeros(0)


def _search(state, tol, denser):
    """The knot search of the module docstring on every curve of ``state`` together:
    ``state[k]`` holds its samples ``x`` at chord parameters ``u``, its ``breaks`` and inner
    ``mults``, candidate ``joints``, whether it is ``closed`` and the ``most`` poles it may
    have (fewer than that); with ``between``, a fit within ``tol`` is kept only if at the middle
    parameter of every two consecutive samples it is within ``tol + between`` of their chord
    (else the curve is given up). ``denser(thin)`` is given the curves ``[k]`` whose refined breaks left a fit span
    with fewer than ``SAMPLES_PER_FIT_SPAN`` samples; it samples those it can anew (updating
    their state) and returns them; the others are given up. Returns ``{k: CompactSpline}``
    for the curves found within ``tol``."""
    out = {}
    pending = list(state)
    for _ in range(ROUNDS):
        budget.check("fitting the sketch curves")
        pending = [k for k in pending if DEGREE + 1 + int(state[k]["mults"].sum()) < state[k]["most"]]
        if not pending:
            break
        x = np.vstack([state[k]["x"] for k in pending])
        u = np.concatenate([state[k]["u"] for k in pending])
        local = np.repeat(np.arange(len(pending)), [len(state[k]["u"]) for k in pending])
        knots = lsq_spline.Knots([state[k]["breaks"] for k in pending], DEGREE, [state[k]["mults"] for k in pending])
        mids = [0.5 * (state[k]["u"][:-1] + state[k]["u"][1:]) if "between" in state[k] else np.zeros(0)
                for k in pending]
        mid_first = np.concatenate([[0], np.cumsum([len(m) for m in mids])])
        N, fp = knots.basis(np.concatenate([local, np.repeat(np.arange(len(pending)), np.diff(mid_first))]),
                            np.concatenate([u] + mids))  # the samples' rows, then the middles'
        N, fp, N_mid, fp_mid = N[:len(u)], fp[:len(u)], N[len(u):], fp[len(u):]
        counts = np.bincount(local)
        first = np.concatenate([[0], np.cumsum(counts)[:-1]])
        ends = x[first + counts - 1].copy()
        loops = np.array([state[k]["closed"] for k in pending])
        ends[loops] = x[first][loops]  # a closed curve's form ends where it starts
        poles = lsq_spline.solve(knots, N, fp, x, x[first], ends)
        gspan = knots.first_span[local] + knots.span_of(local, u)
        sample_err = np.linalg.norm(lsq_spline.values(poles, N, fp) - x, axis=1)
        at_mid = lsq_spline.values(poles, N_mid, fp_mid)
        err = np.zeros(int(knots.spans.sum()))
        maximum_at(err, gspan, sample_err)
        keep_going, thin = [], []
        for j, k in enumerate(pending):
            st = state[k]
            e = err[knots.first_span[j]:knots.first_span[j] + knots.spans[j]]
            if e.max() <= tol:
                if "between" not in st or _off_chords(at_mid[mid_first[j]:mid_first[j + 1]], st["x"]) <= \
                        tol + st["between"]:
                    out[k] = CompactSpline(knots.as_dict(j, poles), e.max())
                continue
            brk = st["breaks"]
            fresh = _hot_joints(brk, np.setdiff1d(st["joints"], brk), st["u"],
                                sample_err[first[j]:first[j] + counts[j]], tol)
            at_joint = np.zeros(len(e), bool)
            at_joint[np.clip(np.searchsorted(brk, fresh, side="right") - 1, 0, len(e) - 1)] = True
            bad = np.nonzero((e > tol) & ~at_joint)[0]
            parts = np.maximum(2, np.ceil(1.1 * (e[bad] / tol) ** (1.0 / (DEGREE + 1)))).astype(int)
            brk, mult = _with_knots(brk, st["mults"], fresh, JOINT_MULT, st["u"][-1])
            brk, mult = _with_knots(brk, mult, _split(st["breaks"], bad, parts), 1, st["u"][-1])
            st["breaks"], st["mults"] = brk, mult
            keep_going.append(k)
            if len(_thin_fit_spans(brk, st["u"])):
                thin.append(k)
        kept = set(denser(thin)) if thin else set()
        pending = [k for k in keep_going if k in kept or k not in thin]
    return out


def compact_forms(chains, tol):
    """A :class:`CompactSpline` within ``tol`` of each chain's true curve, or None where the
    chain's own B-spline is as small (see the module docstring)."""
    own = np.array([c.pole_count() for c in chains], int)
    state = {}
    tried = [k for k, c in enumerate(chains)
             if DEGREE + 1 < own[k] and c.spans <= MAX_SPANS and c.qcp is not None and np.isfinite(c.qcp).all()]
    first_counts = [np.full(chains[k].spans, PER_CHAIN_SPAN) for k in tried]
    for k, count, (x, u, at) in zip(tried, first_counts, _samples([chains[k] for k in tried], first_counts)):
        first_spans = max(1, chains[k].spans // FIRST_RATIO)
        brk = at[np.round(np.linspace(0, chains[k].spans, first_spans + 1)).astype(int)]
        state[k] = {"x": x, "u": u, "at": at, "count": count, "joints": _joints(chains[k], at), "breaks": brk,
                    "mults": np.ones(first_spans - 1, int), "closed": chains[k].closed, "most": GAIN * own[k]}

    def denser(thin):
        """Twice the samples in the chain spans that meet a thin fit span (``MAX_PER_CHAIN_SPAN``
        at most: a chain that would need more is given up, its own B-spline written)."""
        asked = []
        for k in thin:
            st = state[k]
            count = np.where(_thin_chain_spans(st["breaks"], st["u"], st["at"]), 2 * st["count"], st["count"])
            if count.max() <= MAX_PER_CHAIN_SPAN:
                asked.append((k, count))
        resampled = _samples([chains[k] for k, _ in asked], [count for _, count in asked],
                             [(state[k]["count"], state[k]["x"]) for k, _ in asked])
        for (k, count), (x_k, u_k, at) in zip(asked, resampled):
            st = state[k]
            st["breaks"], st["joints"] = (np.interp(st[n], st["at"], at) for n in ("breaks", "joints"))
            st.update(x=x_k, u=u_k, at=at, count=count)
        return [k for k, _ in asked]

    found = _search(state, tol, denser)
    return [found.get(k) for k in range(len(chains))]


def fit_points(curves, tol, between=0.0):
    """A :class:`CompactSpline` within ``tol`` of fixed samples, or None: ``curves`` is a list
    of ``(x, breaks, joints, closed)``: the samples ``x`` (R, dim) of one curve in order
    (dense: the polyline through them is within ``between`` of the curve), its first inner
    breaks and its joints as indices into ``x``. Chord parameters; end poles at the first
    and last samples (the first one for a ``closed`` curve); the search of the module
    docstring, its joints given knots of multiplicity ``JOINT_MULT`` where they get hot. A
    curve not found so is searched again with those knots at every joint from the start
    (dense samples can leave the error above ``tol`` all along at first, where no joint
    stands out: a section across 10 x 10 patches got none within 8 fits, and 278 poles so).
    A form is kept only if it is also within ``tol + between`` of the chord between every
    two consecutive samples at their middle parameter (where samples crowd, a least-squares
    span can swing far out between them: on a wandering fitted sketch curve, a spike 10
    long between two samples 0.001 apart). A curve whose fit spans would hold fewer than
    ``SAMPLES_PER_FIT_SPAN`` samples, or that is not within ``tol`` after ``ROUNDS`` fits,
    gets None (its samples are too few for this form)."""
    found = {}
    for joints_first in (False, True):
        state = {}
        for k, (x, at, joints, closed) in enumerate(curves):
            if k not in found:
                st = _points_state(x, at, joints, closed, joints_first, between)
                if st is not None:
                    state[k] = st
        for k, form in _search(state, tol, lambda thin: []).items():
            form.to_points = True
            found[k] = form
    return [found.get(k) for k in range(len(curves))]


def _off_chords(middles, x):
    """The largest distance of the points ``middles`` (one between every two consecutive
    samples ``x``) from the chords between those samples."""
    return float(segment_distances(middles, x[:-1], x[1:]).max())


def _points_state(x, at, joints, closed, joints_first, between=0.0):
    """The search state of :func:`fit_points` for one curve (None for too few samples)."""
    x = np.asarray(x, float)
    u = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    brk = u[np.unique(np.concatenate([[0], np.asarray(at, int), [len(x) - 1]]))]
    if len(x) < SAMPLES_PER_FIT_SPAN or not u[-1] > 0 or (np.diff(brk) <= 0).any():
        return None
    joints = u[np.asarray(joints, int)]
    mults = np.ones(len(brk) - 2, int)
    if joints_first:
        brk, mults = _with_knots(brk, mults, joints, JOINT_MULT, u[-1])
    return {"x": x, "u": u, "breaks": brk, "mults": mults, "joints": joints, "closed": closed, "most": np.inf,
            "between": between}


def written_forms(chains, tol):
    """What a sketch at tolerance ``tol`` writes for each branch chain: a ``primitives.Line``
    or ``Arc`` within ``tol / 2`` of its true points, else its :class:`CompactSpline` within
    ``CHAIN_SHARE tol`` of its true curve (as the chain itself), else the chain itself; a
    certified chain (``certify.certify_chains``) as :func:`_certified_form`, so the sketch
    holds the bounded curve (cached on the chain as ``written``, keyed by ``tol``)."""
    fresh = [c for c in chains if c.written[0] != tol]
    shapes = [_certified_form(c) if "certified_spans" in c.check else recognise(c, 0.5 * tol) for c in fresh]
    rest = [c for c, s in zip(fresh, shapes) if s is None]
    compact = dict(zip(map(id, rest), compact_forms(rest, CHAIN_SHARE * tol)))
    for c, s in zip(fresh, shapes):
        c.written = (tol, s if s is not None else (compact[id(c)] or c))
    return [c.written[1] for c in chains]


def _certified_form(chain):
    """The form of a certified chain (``certify.certify_chains``): its segment where it lies on
    one straight closed-form curve (exact, the chain's own end points), else the chain itself,
    whose spans are the bounded ones."""
    if chain.spans and len(set(chain.curve_ids.tolist())) == 1 and len(set(chain.span_carrier.tolist())) == 1:
        carrier = chain.carriers[int(chain.span_carrier[0])]
        if int(chain.curve_ids[0]) in getattr(carrier, "segments", {}):
            return Line(chain.start, chain.end)
    return chain
