"""The form a chain is written in: an exact line or arc, else a compact B-spline, else itself.

A chain of cubic Hermite spans needs two poles per span, and one span per patch piece at
least. The written form of a branch that is no line or arc is a B-spline of degree
``DEGREE`` fitted to the chain by least squares (:mod:`.lsq_spline`), with as few poles as
the search below finds within ``tol`` of the chain:

* *Samples.* ``PER_CHAIN_SPAN`` points per chain span, at equal steps of its parameter (so
  they crowd where the chain's spans do: where the curve is hard to follow); their
  parameter ``u`` is the cumulative chord. A chain whose span above ``tol`` holds too few
  samples to be cut is sampled twice as densely (up to ``MAX_PER_CHAIN_SPAN``).
* *Knots.* The first knots are every ``FIRST_RATIO``-th chain break (simple knots:
  C^(DEGREE-1)).
* *Fit.* The chain's end points are kept. The error of a span of the form is
  ``max_j |S(u_j) - x_j|`` over its samples: an upper bound of the distance of each
  sample to the form and of each ``S(u_j)`` to the chain.
* *Refinement.* All chains together. At a joint of two pieces (two patches' carriers)
  the section of a C2 surface is C2 but its third derivative jumps, which a C^4 quintic
  follows only as ``h^3``: a span above ``tol`` and ``JOINT_FACTOR`` times above every span
  without a joint gets a knot of multiplicity ``JOINT_MULT`` (C2) at its joints. Any other span above ``tol`` is cut into
  ``ceil(1.1 (e / tol)^(1 / (DEGREE + 1)))`` spans of equal sample counts (the error of a
  degree-p fit falls as ``h^(p+1)``), each keeping ``SAMPLES_PER_FIT_SPAN`` samples. A chain
  keeps its own lossless B-spline where it has more than ``MAX_SPANS`` spans (the work
  stays bounded: its own poles are already fewer per length than on short chains), where
  the form would need more than ``GAIN`` of its poles, or a span
  cannot be cut at the densest sampling, or after ``ROUNDS`` fits.

Checked at the samples only (``SAMPLES_PER_FIT_SPAN`` per span at least): sampled, not
certified. A sketch at tolerance ``tol`` asks for a form within ``tol`` minus the chain's
own checked error (:func:`margins`; a section chain is built within ``CHAIN_SHARE tol``,
:mod:`.build`), so the form is within ``tol`` of the true curve at the samples.
"""

import math

import numpy as np

from . import bezier_spans, lsq_spline
from .primitives import recognise

DEGREE = 5
JOINT_MULT = DEGREE - 2
JOINT_FACTOR = 4.0  # a joint's span this far above every span without a joint gets the joint
PER_CHAIN_SPAN = 12
MAX_PER_CHAIN_SPAN = 48
SAMPLES_PER_FIT_SPAN = 2 * (DEGREE + 1)
FIRST_RATIO = 4
GAIN = 0.6  # a form is sought while it would have at most this share of the chain's own poles
MAX_GROWTH = 2.0  # span count growth per round at most (far from the h^(p+1) regime)
ROUNDS = 8
MAX_SPANS = 64  # longer chains are written as they are (bounded work)


class CompactSpline:
    """A B-spline form {"degree", "knots", "mults", "poles", "weights"} and its sampled error."""
    kind = "bspline"

    def __init__(self, spline, error):
        self.spline, self.error = spline, float(error)

    def to_bspline(self):
        return self.spline


def _samples(chain, per):
    """(points (R, dim), chord parameters (R,), parameters of the chain's breaks (m+1,)):
    ``per`` points per chain span."""
    w = np.arange(per) / per
    x = np.einsum("kj,mjd->mkd", bezier_spans.bernstein_rows(chain.degree, w), chain.cp)
    x = np.vstack([x.reshape(-1, chain.cp.shape[2]), chain.cp[-1, -1]])
    u = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    return x, u, u[::per]


def _joints(chain, at):
    """Parameters of the chain's breaks where one piece (carrier curve) meets the next."""
    piece = np.stack([chain.span_carrier, chain.curve_ids], axis=1)
    return at[1:-1][np.any(piece[1:] != piece[:-1], axis=1)]


def compact_forms(chains, tols):
    """A :class:`CompactSpline` within ``tols[k]`` of chain ``k``, or None where the chain's
    own B-spline is as small (see the module docstring)."""
    out = [None] * len(chains)
    own = np.array([len(c.to_bspline()["poles"]) for c in chains], int)
    state = {}
    for k, c in enumerate(chains):
        if DEGREE + 1 < own[k] and c.spans <= MAX_SPANS and tols[k] > 0:
            x, u, at = _samples(c, PER_CHAIN_SPAN)
            state[k] = {"x": x, "u": u, "at": at, "per": PER_CHAIN_SPAN, "spans": max(1, c.spans // FIRST_RATIO),
                        "joints": _joints(c, at), "used": np.zeros(0)}
    pending = list(state)
    for _ in range(ROUNDS):
        pending = [k for k in pending if DEGREE + state[k]["spans"] + JOINT_MULT * len(state[k]["used"]) < GAIN * own[k]]
        if not pending:
            break
        breaks, mults = [], []
        for k in pending:
            st = state[k]
            uniform = np.linspace(0.0, st["u"][-1], st["spans"] + 1)
            inner = np.concatenate([uniform[1:-1], st["used"]])
            order = np.argsort(inner, kind="stable")
            inner = inner[order]
            mult = np.concatenate([np.ones(st["spans"] - 1, int), np.full(len(st["used"]), JOINT_MULT)])[order]
            # a uniform knot within rounding of a joint is that joint
            close = np.nonzero(np.diff(inner) <= 1e-9 * st["u"][-1])[0]
            keep = np.ones(len(inner), bool)
            keep[close[mult[close] == 1]] = False
            keep[close[mult[close] != 1] + 1] = False
            breaks.append(np.concatenate([[0.0], inner[keep], [st["u"][-1]]]))
            mults.append(mult[keep])
        x = np.vstack([state[k]["x"] for k in pending])
        u = np.concatenate([state[k]["u"] for k in pending])
        local = np.repeat(np.arange(len(pending)), [len(state[k]["u"]) for k in pending])
        knots = lsq_spline.Knots(breaks, DEGREE, mults)
        N, fp = knots.basis(local, u)
        counts = np.bincount(local)
        first = np.concatenate([[0], np.cumsum(counts)[:-1]])
        poles = lsq_spline.solve(knots, N, fp, x, x[first], x[first + counts - 1])
        gspan = knots.first_span[local] + knots.span_of(local, u)
        err = np.zeros(int(knots.spans.sum()))
        np.maximum.at(err, gspan, np.linalg.norm(lsq_spline.values(poles, N, fp) - x, axis=1))
        forms = knots.as_dicts(poles)
        keep_going = []
        for j, k in enumerate(pending):
            st = state[k]
            tol = tols[k]
            e = err[knots.first_span[j]:knots.first_span[j] + knots.spans[j]]
            if e.max() <= tol:
                out[k] = CompactSpline(forms[j], e.max())
                continue
            # joints inside spans above tol become C2 knots; the other spans set the new count
            brk = breaks[j]
            js = np.setdiff1d(st["joints"], st["used"])
            span = np.clip(np.searchsorted(brk, js, side="right") - 1, 0, len(e) - 1)
            rest = np.ones(len(e), bool)
            rest[span] = False
            worst = e[rest].max() if rest.any() else 0.0
            hot = (e[span] > tol) & (e[span] > JOINT_FACTOR * worst)
            fresh = js[hot]
            worst = max(worst, e[span[~hot]].max() if (~hot).any() else 0.0)
            st["used"] = np.sort(np.concatenate([st["used"], fresh]))
            if worst > tol:
                grow = min(MAX_GROWTH, 1.1 * (worst / tol) ** (1.0 / (DEGREE + 1)))
                st["spans"] = max(st["spans"] + 1, int(math.ceil(grow * st["spans"])))
            if SAMPLES_PER_FIT_SPAN * (st["spans"] + len(st["used"])) > len(st["u"]):
                if 2 * st["per"] > MAX_PER_CHAIN_SPAN:
                    continue  # too thinly sampled at the densest sampling: its own B-spline
                x_k, u_k, at = _samples(chains[k], 2 * st["per"])
                st["used"], st["joints"] = (np.interp(st[n], st["at"], at) for n in ("used", "joints"))
                st.update(x=x_k, u=u_k, at=at, per=2 * st["per"])
            keep_going.append(k)
        pending = keep_going
    return out


def margins(chains, tol):
    """What is left of ``tol`` for each chain's written form: ``tol`` minus the error the
    chain was checked to (``check["max_error"]``)."""
    return [tol - c.check.get("max_error", tol) for c in chains]


def written_forms(chains, tol):
    """What a sketch at tolerance ``tol`` writes for each branch chain: a ``primitives.Line``
    or ``Arc`` within ``tol / 2`` of its true points, else its :class:`CompactSpline` within
    :func:`margins` of the chain, else the chain itself (cached on the chain as ``written``,
    keyed by ``tol``)."""
    fresh = [c for c in chains if c.written[0] != tol]
    shapes = [recognise(c, 0.5 * tol) for c in fresh]
    rest = [c for c, s in zip(fresh, shapes) if s is None]
    compact = dict(zip(map(id, rest), compact_forms(rest, margins(rest, tol))))
    for c, s in zip(fresh, shapes):
        c.written = (tol, s if s is not None else (compact[id(c)] or c))
    return [c.written[1] for c in chains]
