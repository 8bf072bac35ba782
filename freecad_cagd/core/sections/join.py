"""Joining section pieces into wires: by distance (``join_pieces``) or by B-rep keys
(``join_tagged``: pieces of neighbouring faces ending at the same edge crossing).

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

``join_tagged`` replaces step 1 for the ends that carry a key: ends with the same
key are one node whatever their distance (the caller has put the node's one point,
plane ∩ edge, at all of them), so a join never depends on a distance guess where
the B-rep's topology says which pieces meet.
"""
import numpy as np

from freecad_cagd.core.geom2d import point_to_polyline


class Component:
    """A connected section wire: ``kind`` in {"closed", "open", "point"}, ``points`` (k, 3);
    ``params`` (k, c): extra columns joined along with the points (surface parameters
    of a face's own pieces), or None; ``end_keys``: the B-rep keys of an open wire's
    ends (None where unknown); ``parts``: the (piece index, forward) of the input
    pieces it runs through, in order. ``chain``, ``branches``, ``plane``: the
    component's curve as chains (``core.curves.section_chains.attach_chains``) or None."""

    def __init__(self, kind, points, end_keys=(None, None), parts=()):
        self.kind = kind
        arr = np.asarray(points, dtype=float)
        arr = arr.reshape(-1, arr.shape[-1] if arr.ndim == 2 else 3)
        self._points = arr[:, :3]
        self.params = arr[:, 3:] if arr.shape[1] > 3 else None
        self.end_keys = tuple(end_keys)
        self.parts = list(parts)
        self.chain, self.branches, self.plane, self.dense_tol = None, None, None, None

    @property
    def points(self):
        """(k, 3) points of the wire; with a chain (and ``dense_tol`` set), made on first use:
        points ON the true curve at the chain's chord samples for ``dense_tol``, an open
        wire's own end points kept (the joining nodes; a closed wire's chain may start
        elsewhere, at a corner: it ends on its own start)."""
        if self.chain is not None and self.dense_tol is not None:
            pts = self.chain.true_points(self.dense_tol)
            if self.kind == "closed":
                pts[-1] = pts[0]
            else:
                pts[0], pts[-1] = self._points[0], self._points[-1]
            self._points, self.dense_tol = pts, None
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
        or ``points`` (within the tolerance of the true curve) for ``points_tol`` None or 0
        or without a chain."""
        if self.chain is None or not points_tol:
            return self.points
        from freecad_cagd.core.curves.section_chains import lift
        return lift(self.chain.sample(points_tol), *self.plane)

    def to_dict(self, points_tol=None):
        out = {"kind": self.kind, "points": self.sample(points_tol).tolist(), "length": self.length}
        if self.chain is not None:
            from freecad_cagd.core.curves.section_chains import bspline_3d
            out["bspline"] = bspline_3d(self.chain, *self.plane)
            out["check"] = check_summary(self.chain.check)
        return out


def check_summary(check):
    """How a chain was checked against its true curve, for reports: ``{"certified": bool,
    "points_per_span": k, "max_error": e, "tol": t}`` (sampled at k points per span: ``max_error``),
    and where it was certified (``core.curves.certify.certify_chains``) ``certified_spans``,
    ``spans`` and ``bound`` (the largest Bernstein bound of a span's distance to the true curve)."""
    keys = ("certified", "points_per_span", "max_error", "tol", "certified_spans", "spans", "bound")
    return {key: check[key] for key in keys if key in check}


def certified_counts(checks):
    """(spans certified, spans) summed over the ``checks`` that were certified, or None if none was."""
    certified = [c for c in checks if "certified_spans" in c]
    if not certified:
        return None
    return sum(c["certified_spans"] for c in certified), sum(c["spans"] for c in certified)


def cluster_points(points, tol):
    """Labels (n,) grouping ``points`` (n, 3 or more columns; the first three count) whose
    distance chains stay below ``tol``."""
    pts = np.asarray(points, dtype=float)
    pts = pts.reshape(-1, pts.shape[-1] if pts.ndim == 2 else 3)[:, :3]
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


def join_pieces(pieces, isolated=(), singular=(), join_tol=1e-7):
    """Wires from ``pieces`` [(xyz (k, 3), closed)], isolated points and singular points,
    joined by distance alone.

    Returns (components [Component], singular_points [(x, y, z)])."""
    open_idx = [i for i, (p, closed) in enumerate(pieces) if not closed and len(p) >= 2]
    open_idx = [i for i, p in zip(open_idx, _long_enough([np.asarray(pieces[i][0], float) for i in open_idx],
                                                          join_tol)) if p]
    closed_idx = [i for i, (p, closed) in enumerate(pieces) if closed and len(p) >= 3]
    open_pieces = [np.asarray(pieces[i][0], float) for i in open_idx]
    labels, nodes = _distance_nodes(open_pieces, join_tol)
    return _assemble(open_pieces, labels, nodes, [np.asarray(pieces[i][0], float) for i in closed_idx], isolated,
                     singular, join_tol, None, (open_idx, closed_idx))[:2]


def join_tagged(pieces, isolated=(), singular=(), join_tol=1e-7, aliases=()):
    """Wires from pieces whose ends carry B-rep *keys*: ``pieces`` [(xyz, (key0, key1), closed)].

    Ends with the same key are one node (its point: the piece ends, which the caller
    set to the one crossing point of that key); ends without a key (None) are merged
    by distance, and into a keyed node within ``join_tol``; ``aliases`` [(key, key)]
    name one node twice. Returns (components,
    singular_points, open_keys): ``open_keys`` lists the key (or None) of every node
    where a wire stops (one piece end only)."""
    open_idx = [i for i, (p, keys, closed) in enumerate(pieces) if not closed and len(p) >= 2]
    open_pieces = [(np.asarray(pieces[i][0], float), pieces[i][1]) for i in open_idx]
    long = [_longer_than(p, join_tol) or (k[0] is not None and k[1] is not None and k[0] != k[1])
            for p, k in open_pieces]
    open_idx = [i for i, ok in zip(open_idx, long) if ok]
    open_pieces = [e for e, ok in zip(open_pieces, long) if ok]
    closed_idx = [i for i, (p, _keys, closed) in enumerate(pieces) if closed and len(p) >= 3]
    closed_pieces = [np.asarray(pieces[i][0], float) for i in closed_idx]
    m = len(open_pieces)
    same = _key_classes(aliases)
    keys = [same(k[0]) for _, k in open_pieces] + [same(k[1]) for _, k in open_pieces]
    ends = np.array([p[0] for p, _ in open_pieces] + [p[-1] for p, _ in open_pieces]).reshape(-1, 3)
    key_label, labels, node_pts, node_keys = {}, np.zeros(2 * m, int), [], []
    for i, k in enumerate(keys):
        if k is not None:
            if k not in key_label:
                key_label[k] = len(node_pts)
                node_pts.append(ends[i])
                node_keys.append(k)
            labels[i] = key_label[k]
    free = [i for i, k in enumerate(keys) if k is None]
    if free:
        lab = cluster_points(ends[free], join_tol)
        keyed = np.array(node_pts).reshape(-1, 3)
        for c in range(lab.max() + 1):
            members = [free[i] for i in np.nonzero(lab == c)[0]]
            centre = ends[members].mean(axis=0)
            near = np.linalg.norm(keyed - centre, axis=1) if len(keyed) else np.zeros(0)
            if near.size and near.min() <= join_tol:
                labels[members] = int(np.argmin(near))
            else:
                labels[members] = len(node_pts)
                node_pts.append(centre)
                node_keys.append(None)
    comps, sing, open_nodes = _assemble([p for p, _ in open_pieces], labels, np.array(node_pts).reshape(-1, 3),
                                        closed_pieces, isolated, singular, join_tol, node_keys,
                                        (open_idx, closed_idx))
    return comps, sing, [node_keys[k] for k in open_nodes]


def _key_classes(aliases):
    """``canonical(key)``: one representative of each class of keys named equal by ``aliases``."""
    parent = {}

    def find(k):
        while parent.get(k, k) != k:
            k = parent[k]
        return k

    for a, b in aliases:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb, key=repr)] = min(ra, rb, key=repr)
    return lambda k: None if k is None else find(k)


def _longer_than(p, length):
    """Whether the polyline ``p`` is longer than ``length`` (its chord first: no longer than it)."""
    return bool(np.linalg.norm(p[-1, :3] - p[0, :3]) > length
                or np.sum(np.linalg.norm(np.diff(p[:, :3], axis=0), axis=1)) > length)


def _long_enough(open_pieces, join_tol):
    """Per piece, whether it is longer than the tolerance (a trimming cut at a face corner is no curve)."""
    return [_longer_than(p, join_tol) for p in open_pieces]


def _distance_nodes(open_pieces, join_tol):
    """(labels (2m,), node points) of the pieces' ends merged by distance (start ends first)."""
    if not open_pieces:
        return np.zeros(0, int), np.zeros((0, 3))
    ends = np.array([p[0] for p in open_pieces] + [p[-1] for p in open_pieces])
    labels = cluster_points(ends, join_tol)
    return labels, np.array([ends[labels == k].mean(axis=0) for k in range(labels.max() + 1)])


def _assemble(open_pieces, labels, nodes, closed_pieces, isolated, singular, join_tol, node_keys, origins):
    """Walk pieces through their end nodes into components (see the module docstring).

    ``labels``: node of each start end (first m) and end end (last m); ``node_keys``:
    the key of each node (open components get theirs as ``end_keys``) or None;
    ``origins``: (open, closed) input indices of the pieces (the components' ``parts``).
    Returns (components, singular_points, nodes where a wire stops)."""
    open_idx, closed_idx = origins
    components = []
    for i, p in zip(closed_idx, closed_pieces):
        q = p if np.linalg.norm(p[0] - p[-1]) <= join_tol else np.vstack([p, p[:1]])
        q[-1] = q[0]
        components.append(Component("closed", q, parts=[(i, True)]))
    sing = np.asarray(list(singular), float).reshape(-1, 3)
    if len(sing):
        lab = cluster_points(sing, join_tol)
        sing = np.array([sing[lab == k].mean(axis=0) for k in range(lab.max() + 1)])
    singular_out = [tuple(s) for s in sing]
    stops = []
    if open_pieces:
        m = len(open_pieces)
        for i, p in enumerate(open_pieces):
            p[0] = nodes[labels[i]]
            p[-1] = nodes[labels[m + i]]
        keep = _unique_pieces(open_pieces, labels, m, join_tol)
        open_pieces = [open_pieces[i] for i in keep]
        open_idx = [open_idx[i] for i in keep]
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
            if len(sing) and np.min(np.linalg.norm(sing - node[:3], axis=1)) <= join_tol:
                is_sing[k] = True
        for k in np.nonzero(is_sing)[0]:
            if not len(sing) or np.min(np.linalg.norm(sing - nodes[k][:3], axis=1)) > join_tol:
                singular_out.append(tuple(nodes[k][:3]))
        stops = [k for k, inc in enumerate(incident) if len(inc) == 1]
        passthrough = [len(inc) == 2 and not is_sing[k] for k, inc in enumerate(incident)]
        used = np.zeros(m, bool)
        parts = []

        def keys_of(a, b):
            return (None, None) if node_keys is None else (node_keys[a], node_keys[b])

        def walk(i, forward):
            """Chain starting with piece i (oriented), following pass-through nodes."""
            chain = [open_pieces[i] if forward else open_pieces[i][::-1]]
            parts.append([(open_idx[i], forward)])
            used[i] = True
            end_node = labels[m + i] if forward else labels[i]
            while passthrough[end_node]:
                nxt = [(j, st) for j, st in incident[end_node] if not used[j]]
                if not nxt:
                    break
                j, at_start = nxt[0]
                used[j] = True
                chain.append(open_pieces[j] if at_start else open_pieces[j][::-1])
                parts[-1].append((open_idx[j], at_start))
                end_node = labels[m + j] if at_start else labels[j]
            return chain, end_node

        # chains from nodes that are not pass-through
        for k, inc in enumerate(incident):
            if passthrough[k]:
                continue
            for i, at_start in inc:
                if used[i]:
                    continue
                chain, end_node = walk(i, at_start)
                if end_node == k:     # a loop through a singular point (one lobe of a figure-eight)
                    components.append(Component("closed", _concat(chain), parts=parts[-1]))
                else:
                    components.append(Component("open", _concat(chain), keys_of(k, end_node), parts[-1]))
        for i in range(m):  # what remains forms loops through pass-through nodes
            if used[i]:
                continue
            start_node = labels[i]
            chain, end_node = walk(i, True)
            pts = _concat(chain)
            kind = "closed" if end_node == start_node else "open"
            components.append(Component(kind, pts, keys_of(start_node, end_node) if kind == "open" else (None, None),
                                        parts[-1]))
    curves = [c.points for c in components]
    iso = np.asarray(list(isolated), float).reshape(-1, 3)
    if len(iso):
        lab = cluster_points(iso, join_tol)
        for k in range(lab.max() + 1):
            p = iso[lab == k].mean(axis=0)
            if any(len(c) >= 2 and point_to_polyline(p[:3], c[:, :3]) <= join_tol for c in curves):
                continue
            if any(np.linalg.norm(np.asarray(s) - p) <= join_tol for s in singular_out):
                continue
            components.append(Component("point", p[None, :]))
    return components, singular_out, stops


def _unique_pieces(pieces, labels, m, tol):
    """Indices of the pieces to keep: one of each group with the same end nodes and middle."""
    keep, seen = [], {}
    for i, p in enumerate(pieces):
        key = tuple(sorted((int(labels[i]), int(labels[m + i]))))
        mid = 0.5 * (p[0] + p[1]) if len(p) == 2 else p[len(p) // 2]
        if any(point_to_polyline(mid[:3], pieces[j][:, :3]) <= tol for j in seen.get(key, [])):
            continue
        seen.setdefault(key, []).append(i)
        keep.append(i)
    return keep


def _concat(chain):
    out = [chain[0]]
    for c in chain[1:]:
        out.append(c[1:])
    return np.vstack(out)

