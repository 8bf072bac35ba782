"""Assembly of the kept pieces of the trimmed offset into ``OffsetChain``s.

The kept pieces meet at the cut nodes they share (crossings of raw paths); after the end
of a piece comes the kept piece starting at the same node: the continuation of the same
raw path if it was kept (a smooth pass through the crossing), else a piece of another
branch, and the node is a corner of the offset. Each chain is then split into *parts*:
maximal smooth stretches between corners (trim points and miter points); join arcs
turning by ``ARC_ALONE`` or more stay parts of their own (they are exact arcs).
"""
import math

import numpy as np

from freecad_cagd.core.geom2d import turn_angle

ARC_ALONE = math.radians(10.0)  # join arcs turning at least this much are output as arcs


class OffsetChain:
    """One connected trimmed offset curve: ``parts`` = list of (points (k, 2), kind) in order
    (split at corners and where the run changes), ``corners`` = the corner points, ``closed``;
    ``runs`` = per part, its stretches of one raw run each: (path id, run id, points, path
    positions of the points), from which ``core.curves.offset_curves`` reads the true offset."""

    def __init__(self, parts, corners, closed, sides, path_ids, runs, paths):
        self.parts, self.corners, self.closed, self.sides = parts, corners, closed, sides
        self.path_ids = frozenset(path_ids)  # the raw paths it was cut from
        self.runs = runs
        self.paths = paths  # all raw paths of the trimming (``runs`` index them)

    def points(self):
        pts = [self.parts[0][0]] + [p[1:] for p, _ in self.parts[1:]]
        return np.vstack(pts)

    def polylines(self):
        """``[(points, closed)]`` for the sketch writer (closed only for a corner-free loop)."""
        if self.closed and len(self.parts) == 1:
            return [(self.parts[0][0], True)]
        return [(p, False) for p, _ in self.parts]

    def length(self):
        P = self.points()
        return float(np.hypot(*np.diff(P, axis=0).T).sum())



def assemble(paths, kept):
    """Walk the kept pieces through their shared cut nodes into ``OffsetChain``s.

    After the end of a piece comes the kept piece starting at the same cut node: the
    continuation of the same raw path (a smooth pass through the crossing) if that
    was kept, else a piece of another branch, and the node is a corner."""
    starts = {}
    for idx, sub in enumerate(kept):
        if sub.n0 is not None:
            starts.setdefault(sub.n0, []).append(idx)
    succ = []
    for idx, sub in enumerate(kept):
        if sub.n1 is None:
            succ.append((idx, False) if sub.loop else (None, False))
            continue
        cand = starts.get(sub.n1, [])
        cont = [j for j in cand if kept[j].path_id == sub.path_id and kept[j].seq == sub.next_seq]
        others = [j for j in cand if j not in cont]
        if cont:
            succ.append((cont[0], False))
        elif others:
            succ.append((others[0], True))
        else:
            succ.append((None, False))
    has_pred = set(n for n, _ in succ if n is not None)
    order = [i for i in range(len(kept)) if i not in has_pred] + list(range(len(kept)))
    used = set()
    chains = []
    for first in order:
        if first in used:
            continue
        seq, idx, closed = [], first, False
        while idx is not None and idx not in used:
            used.add(idx)
            seq.append(idx)
            idx = succ[idx][0]
            if idx == first:
                closed = True
        chains.append(_chain_of(paths, kept, seq, succ, closed))
    return chains


def _chain_of(paths, kept, seq, succ, closed):
    """The parts of one chain: maximal smooth stretches between corners (trim points and
    miter points); arcs turning by ARC_ALONE or more stay parts of their own (exact arcs)."""
    pieces, sides = [], set()  # (points, kind, corner before it)
    for n, idx in enumerate(seq):
        sub = kept[idx]
        runs = paths[sub.path_id].runs
        seg_runs = np.asarray(sub.runs, dtype=int)
        sides.update(runs[q][2] for q in np.unique(seg_runs) if runs[q][2])
        corner = n > 0 and succ[seq[n - 1]][1]
        # the segments from ``start`` to each end share one run
        ends = list(np.nonzero(seg_runs[1:] != seg_runs[:-1])[0] + 1) + [len(seg_runs)]
        ends = ends if len(seg_runs) else []
        start = 0
        for i in ends:
            kind = runs[sub.runs[start]][0]
            pts, pos = sub.pts[start:i + 1], sub.pos[start:i + 1]
            record = (sub.path_id, int(sub.runs[start]))
            apex = [j for j in range(1, len(pts) - 1) if pos[j] == math.floor(pos[j])] if kind == "miter" else []
            if apex:  # its two legs meet at the miter point, the path vertex inside it
                j = apex[0]
                pieces.append((pts[:j + 1], "line", corner and start == 0, [record + (pts[:j + 1], pos[:j + 1])]))
                pieces.append((pts[j:], "line", True, [record + (pts[j:], pos[j:])]))
            else:
                pieces.append((pts, kind, corner and start == 0, [record + (pts, pos)]))
            start = i
    seam_corner = closed and succ[seq[-1]][1]
    parts, corners = [], []
    for pts, kind, corner, records in pieces:
        alone = kind == "arc" and _turning(pts) >= ARC_ALONE
        if parts and not corner and not alone and not parts[-1][2]:
            parts[-1] = (np.vstack([parts[-1][0], pts[1:]]), parts[-1][1], False, parts[-1][3] + records)
        else:
            if corner:
                corners.append(pts[0])
            parts.append((pts, kind, alone, records))
    if closed:
        if seam_corner or pieces[0][2]:
            corners.append(parts[0][0][0])
        elif len(parts) > 1 and not parts[0][2] and not parts[-1][2]:
            first = parts.pop(0)
            parts[-1] = (np.vstack([parts[-1][0], first[0][1:]]), parts[-1][1], False, parts[-1][3] + first[3])
    return OffsetChain([(p, k) for p, k, _, _ in parts], corners, closed, sides,
                       {kept[idx].path_id for idx in seq}, [r for _, _, _, r in parts], paths)


def _turning(pts):
    """Absolute angle between the first and the last segment of a polyline that have a length
    (a cut landing on a vertex leaves a segment of none); 0 with fewer than two."""
    steps = np.diff(pts, axis=0)
    lengths = np.hypot(steps[:, 0], steps[:, 1])
    live = np.flatnonzero(lengths > 0)
    if len(live) < 2:
        return 0.0
    t0, t1 = steps[live[0]] / lengths[live[0]], steps[live[-1]] / lengths[live[-1]]
    return abs(turn_angle(t0, t1))

