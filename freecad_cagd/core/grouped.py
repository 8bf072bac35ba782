"""Reductions of values by group index: what ``np.maximum.at`` does, by sort and ``reduceat``.

``ufunc.at`` is unbuffered in numpy 1.24 (one inner-loop call per element): for the errors
of 45,000 fit samples gathered onto their 3,000 spans it takes 5.8 ms, where sorting the
indices (already sorted when they run along curves) and one ``np.maximum.reduceat`` per
run take 0.6 ms. The results are the same maxima (NaN propagates as with ``np.maximum``).
"""
import numpy as np


def maximum_at(out, index, values):
    """``out[i] = max(out[i], values[index == i])`` for every ``i`` in ``index``, in place (like
    ``np.maximum.at(out, index, values)``); returns ``out``."""
    index, values = np.asarray(index).reshape(-1), np.asarray(values).reshape(-1)
    if not len(index):
        return out
    if (index[1:] < index[:-1]).any():
        order = np.argsort(index, kind="stable")
        index, values = index[order], values[order]
    starts = np.concatenate([[0], np.flatnonzero(index[1:] != index[:-1]) + 1])
    keys = index[starts]
    out[keys] = np.maximum(out[keys], np.maximum.reduceat(values, starts))
    return out
