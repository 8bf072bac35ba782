"""Joining section pieces into wires, and cutting them to a face's trimming region.

Pieces come from many patches (and faces). Their end points lie on patch edges or
face edges, where the neighbouring patch's piece ends too: the same root of the
same univariate edge polynomial, computed twice, so equal up to rounding. Joining
is done in 3-D (it also closes wires across periodic seams and across faces that
share an edge):

1. end points closer than ``join_tol`` are merged into one *node* (union-find on
   the pairs found after sorting by x); the node's point is the mean, and every
   piece ending there gets exactly that point (no duplicate, no gap at seams);
2. a node with two piece ends, not a singular point of the section, is passed
   through; any other node ends a chain: 1 end (open wire), 3 or more ends or a
   known singular point (branches meet: a singular point of the section);
3. pieces found twice (a patch edge lying in the plane belongs to both patches
   beside it) are kept once: same end nodes and same middle point;
4. chains are walked from ends and then from what is left (closed loops).

Pieces shorter than ``join_tol`` (cuts at a face corner) are dropped. Isolated
points are merged the same way and dropped when a curve passes through.
"""
import numpy as np


class Component:
    """A connected section wire: ``kind`` in {"closed", "open", "point"}, ``points`` (k, 3);
    ``parts``: the (tag, forward) of the joined pieces. With a ``chain`` (set by
    ``core.curves.section_chains.attach_chains``) ``points`` are made on demand: points on
    the true curve at the chain's chord samples for ``dense_tol``."""

    def __init__(self, kind, points, parts=None):
        self.kind = kind
        self._points = np.asarray(points, dtype=float).reshape(-1, 3)
        self.parts = parts
        self.chain, self.branches, self.dense_tol = None, None, None

    @property
    def points(self):
        if self.chain is not None and self.dense_tol is not None:
            self._points, self.dense_tol = self.chain.true_points(self.dense_tol), None
        return self._points

    @property
    def length(self):
        if self.chain is not None:
            return self.chain.length()
        if len(self.points) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))

    def sample(self, points_tol=None):
        """Display points: the chain sampled at chords of ``points_tol`` (lifted to the plane),
        or the dense ``points`` (``points_tol`` None or 0, or no chain)."""
        if self.chain is None or not points_tol:
            return self.points
        from freecad_cagd.core.curves.section_chains import lift
        return lift(self.chain.sample(points_tol), *self.plane)

    def to_dict(self, points_tol=None):
        out = {"kind": self.kind, "points": self.sample(points_tol).tolist(), "length": self.length}
        if self.chain is not None:
            from freecad_cagd.core.curves.section_chains import bspline_3d
            out["bspline"] = bspline_3d(self.chain, *self.plane)
        return out


def cluster_points(points, tol):
    """Labels (n,) grouping ``points`` (n, 3) whose distance chains stay below ``tol``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    n = len(pts)
    parent = np.arange(n)

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    order = np.argsort(pts[:, 0], kind="stable")
    xs = pts[order, 0]
    for a in range(n):
        b = a + 1
        while b < n and xs[b] - xs[a] <= tol:
            i, j = order[a], order[b]
            if np.linalg.norm(pts[i] - pts[j]) <= tol:
                ri, rj = find(i), find(j)
                if ri != rj:
                    parent[max(ri, rj)] = min(ri, rj)
            b += 1
    roots = np.array([find(i) for i in range(n)], dtype=int)
    _, labels = np.unique(roots, return_inverse=True)
    return labels


def _point_to_polyline(p, pl):
    a, b = pl[:-1], pl[1:]
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    w = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + w[:, None] * ab - p, axis=1)))


def join_pieces(pieces, isolated=(), singular=(), join_tol=1e-7):
    """Wires from ``pieces`` [(xyz (k, 3), closed[, tag])], isolated points and singular points.

    An open component lists in ``parts`` the (tag, forward) of the pieces it runs through.
    Returns (components [Component], singular_points [(x, y, z)])."""
    tagged = [(np.asarray(e[0], float), e[2] if len(e) > 2 else None) for e in pieces if not e[1] and len(e[0]) >= 2]
    # a piece shorter than the tolerance (a trimming cut at a face corner) is no curve
    tagged = [e for e in tagged if np.sum(np.linalg.norm(np.diff(e[0], axis=0), axis=1)) > join_tol]
    open_pieces, tags = [e[0] for e in tagged], [e[1] for e in tagged]
    closed_pieces = [np.asarray(e[0], float) for e in pieces if e[1] and len(e[0]) >= 3]
    components = []
    for p in closed_pieces:
        q = p if np.linalg.norm(p[0] - p[-1]) <= join_tol else np.vstack([p, p[:1]])
        q[-1] = q[0]
        components.append(Component("closed", q))
    # merge singular points given by the per-patch analyses
    sing = np.asarray(list(singular), float).reshape(-1, 3)
    if len(sing):
        lab = cluster_points(sing, join_tol)
        sing = np.array([sing[lab == k].mean(axis=0) for k in range(lab.max() + 1)])
    singular_out = [tuple(s) for s in sing]
    if open_pieces:
        ends = np.array([p[0] for p in open_pieces] + [p[-1] for p in open_pieces])
        m = len(open_pieces)
        labels = cluster_points(ends, join_tol)
        nodes = np.array([ends[labels == k].mean(axis=0) for k in range(labels.max() + 1)])
        for i, p in enumerate(open_pieces):
            p[0] = nodes[labels[i]]
            p[-1] = nodes[labels[m + i]]
        keep = _unique_pieces(open_pieces, labels, m, join_tol)
        open_pieces = [open_pieces[i] for i in keep]
        tags = [tags[i] for i in keep]
        labels = np.concatenate([labels[keep], labels[m + np.asarray(keep, int)]]) if keep else labels[:0]
        m = len(open_pieces)
        incident = [[] for _ in nodes]  # (piece, at_start)
        for i in range(m):
            incident[labels[i]].append((i, True))
            incident[labels[m + i]].append((i, False))
        is_sing = np.zeros(len(nodes), bool)
        for k, node in enumerate(nodes):
            if len(incident[k]) != 2:
                is_sing[k] = len(incident[k]) >= 3
            if len(sing) and np.min(np.linalg.norm(sing - node, axis=1)) <= join_tol:
                is_sing[k] = True
        for k in np.nonzero(is_sing)[0]:
            if not len(sing) or np.min(np.linalg.norm(sing - nodes[k], axis=1)) > join_tol:
                singular_out.append(tuple(nodes[k]))
        passthrough = [len(inc) == 2 and not is_sing[k] for k, inc in enumerate(incident)]
        used = np.zeros(m, bool)
        parts = []

        def walk(i, forward):
            """Chain starting with piece i (oriented), following pass-through nodes."""
            chain = [open_pieces[i] if forward else open_pieces[i][::-1]]
            parts.append([(tags[i], forward)])
            used[i] = True
            end_node = labels[m + i] if forward else labels[i]
            while passthrough[end_node]:
                nxt = [(j, st) for j, st in incident[end_node] if not used[j]]
                if not nxt:
                    break
                j, at_start = nxt[0]
                used[j] = True
                chain.append(open_pieces[j] if at_start else open_pieces[j][::-1])
                parts[-1].append((tags[j], at_start))
                end_node = labels[m + j] if at_start else labels[j]
            return chain, end_node

        # chains from nodes that are not pass-through
        for k, inc in enumerate(incident):
            if passthrough[k]:
                continue
            for i, at_start in inc:
                if used[i]:
                    continue
                chain, _ = walk(i, at_start)
                components.append(Component("open", _concat(chain), parts[-1]))
        for i in range(m):  # what remains forms loops through pass-through nodes
            if used[i]:
                continue
            start_node = labels[i]
            chain, end_node = walk(i, True)
            pts = _concat(chain)
            kind = "closed" if end_node == start_node else "open"
            components.append(Component(kind, pts, parts[-1]))
    curves = [c.points for c in components]
    iso = np.asarray(list(isolated), float).reshape(-1, 3)
    if len(iso):
        lab = cluster_points(iso, join_tol)
        for k in range(lab.max() + 1):
            p = iso[lab == k].mean(axis=0)
            if any(len(c) >= 2 and _point_to_polyline(p, c) <= join_tol for c in curves):
                continue
            if any(np.linalg.norm(np.asarray(s) - p) <= join_tol for s in singular_out):
                continue
            components.append(Component("point", p[None, :]))
    return components, singular_out


def _unique_pieces(pieces, labels, m, tol):
    """Indices of the pieces to keep: one of each group with the same end nodes and middle."""
    keep, seen = [], {}
    for i, p in enumerate(pieces):
        key = tuple(sorted((int(labels[i]), int(labels[m + i]))))
        mid = p[len(p) // 2]
        if any(_point_to_polyline(mid, pieces[j]) <= tol for j in seen.get(key, [])):
            continue
        seen.setdefault(key, []).append(i)
        keep.append(i)
    return keep


def _concat(chain):
    out = [chain[0]]
    for c in chain[1:]:
        out.append(c[1:])
    return np.vstack(out)


def clip_to_region(uv, inside, refine):
    """Parts of the parameter polyline ``uv`` (k, 2) inside a trimming region.

    ``inside(points) -> bool array``; ``refine(a, b) -> point`` returns the boundary
    crossing between an inside point ``a`` and an outside point ``b`` (on the curve).
    Returns a list of (uv (m, 2), start_cut, end_cut) with cut flags for ends made here."""
    flags = np.asarray(inside(uv), bool)
    if flags.all():
        return [(uv, False, False)]
    out = []
    k = len(uv)
    i = 0
    while i < k:
        if not flags[i]:
            i += 1
            continue
        j = i
        while j + 1 < k and flags[j + 1]:
            j += 1
        seg = [uv[i:j + 1]]
        start_cut = end_cut = False
        if i > 0:
            seg.insert(0, np.asarray(refine(uv[i], uv[i - 1]))[None, :])
            start_cut = True
        if j < k - 1:
            seg.append(np.asarray(refine(uv[j], uv[j + 1]))[None, :])
            end_cut = True
        piece = np.vstack(seg)
        if len(piece) >= 2:
            out.append((piece, start_cut, end_cut))
        i = j + 1
    return out
