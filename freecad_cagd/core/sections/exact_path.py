"""The exact path of a patch section: levels at or near a critical value, degenerate patches.

``F``'s Bernstein coefficients are taken exactly (doubles are dyadic rationals), edges
lying in the plane are divided out (``s``, ``1 - s``, ``t``, ``1 - t``) and returned as
straight parameter pieces, and the cofactor goes to the exact topology engine
(``core.topology.analyze`` on the box [0, 1]^2): tangent points, saddles, tangencies
with the edges. Boundary points where the plane only touches the patch are isolated
points.
"""
from fractions import Fraction

import numpy as np

from freecad_cagd.core.poly.basis import bernstein_to_power, bernstein_to_power_2d


def exact_bernstein(hf, d):
    """Exact (Fraction) Bernstein coefficients ``n . Pw_ij[:3] - d w_ij`` of F (nested lists).

    Doubles are dyadic rationals, so this is F of the given data with no rounding;
    coefficients below 1e-13 of the largest control height are set to 0 (an edge
    lying in the plane up to rounding of a rotated normal is then recognised)."""
    nq = [Fraction(float(c)) for c in hf.normal]
    dq = Fraction(float(d))
    scale = max(float(np.max(np.abs(hf.Nb))), abs(d) * float(np.max(np.abs(hf.Wb))), 1e-300)
    out = []
    for i in range(hf.Pw.shape[0]):
        row = []
        for j in range(hf.Pw.shape[1]):
            w = hf.Pw[i, j]
            v = sum((nq[k] * Fraction(float(w[k])) for k in range(3)), Fraction(0)) - dq * Fraction(float(w[3]))
            row.append(Fraction(0) if abs(float(v)) <= 1e-13 * scale else v)
        out.append(row)
    return out


def _bern_edge_factor(Fb):
    """Divide out of F (exact Bernstein lists) the edges lying in the curve.

    ``F(s, 0) = 0`` iff its row ``b_i0`` vanishes; then ``F = t G`` with
    ``G_ij = b_i(j+1) q / (j+1)`` (degree q-1), and likewise for ``s``, ``1 - s``,
    ``1 - t``. Returns (edges subset of {"s0","s1","t0","t1"}, G)."""
    edges = []
    while True:
        p, q = len(Fb) - 1, len(Fb[0]) - 1
        if all(v == 0 for row in Fb for v in row):
            return edges, Fb
        if p > 0 and all(v == 0 for v in Fb[0]):
            Fb = [[Fraction(p, i + 1) * v for v in Fb[i + 1]] for i in range(p)]
            edges.append("s0")
        elif p > 0 and all(v == 0 for v in Fb[p]):
            Fb = [[Fraction(p, p - i) * v for v in Fb[i]] for i in range(p)]
            edges.append("s1")
        elif q > 0 and all(row[0] == 0 for row in Fb):
            Fb = [[Fraction(q, j + 1) * row[j + 1] for j in range(q)] for row in Fb]
            edges.append("t0")
        elif q > 0 and all(row[q] == 0 for row in Fb):
            Fb = [[Fraction(q, q - j) * row[j] for j in range(q)] for row in Fb]
            edges.append("t1")
        else:
            return edges, Fb


_EDGE_LINES = {"s0": ((0.0, 0.0), (0.0, 1.0)), "s1": ((1.0, 0.0), (1.0, 1.0)),
               "t0": ((0.0, 0.0), (1.0, 0.0)), "t1": ((0.0, 1.0), (1.0, 1.0))}


def _boundary_touches(Fb):
    """Points of the square's boundary where F = 0 without crossing: corners with a zero
    corner coefficient, and double roots of the four edge polynomials (local s, t)."""
    from freecad_cagd.core.poly.dense import real_roots
    p, q = len(Fb) - 1, len(Fb[0]) - 1
    out = [(float(i), float(j)) for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)) if Fb[i * p][j * q] == 0]
    edges = {"t0": ([r[0] for r in Fb], lambda x: (x, 0.0)), "t1": ([r[q] for r in Fb], lambda x: (x, 1.0)),
             "s0": (list(Fb[0]), lambda x: (0.0, x)), "s1": (list(Fb[p]), lambda x: (1.0, x))}
    for coeffs, point in edges.values():
        c = np.array(bernstein_to_power([float(v) for v in coeffs]), float)
        scale = np.max(np.abs(c))
        if scale == 0.0 or len(c) < 3:
            continue
        roots = real_roots(c)
        dc = c[1:] * np.arange(1, len(c))
        for r in roots if roots is not None else []:
            if 1e-9 < r < 1 - 1e-9 and abs(np.polyval(dc[::-1], r)) <= 1e-6 * scale:
                out.append(point(float(r)))
    return out


def exact_section(hf, d, param_tol, analyze=None):
    """Section of one patch at offset ``d`` through the exact topology engine.

    F's Bernstein coefficients are taken exactly (:func:`exact_bernstein`), edges
    lying in the plane are divided out and returned as straight parameter pieces, the
    cofactor goes (in exact power form) to ``analyze`` on the box [0,1]^2. Boundary
    points where the plane touches the patch without a curve through them (a corner,
    an edge tangency) are isolated points. Returns (polylines (param), isolated
    [(s, t)], singular [((s, t), branches)], messages)."""
    if analyze is None:
        from freecad_cagd.core.topology import analyze
    Fb = exact_bernstein(hf, d)
    if all(v == 0 for row in Fb for v in row):
        return [], [], [], ["a patch lies in the plane (its section is a region; not drawn)"]
    edges, G = _bern_edge_factor(Fb)
    polylines = [np.array(_EDGE_LINES[e], float) for e in edges]
    isolated, singular, messages = [], [], []
    if len(G) > 1 or len(G[0]) > 1:
        Gp = bernstein_to_power_2d(G)
        poly = {(i, j): c for i, row in enumerate(Gp) for j, c in enumerate(row) if c != 0}
        if poly and any(k != (0, 0) for k in poly):
            topo = analyze(poly, box=(0.0, 1.0, 0.0, 1.0))
            arcs = [np.asarray(pl, float) for _eid, pl in topo.trace(param_tol)]
            polylines.extend(close_loops([pl for pl in arcs if len(pl) >= 2]))
            isolated = [tuple(p) for p in topo.isolated_points]
            isolated += [tuple(p) for p, k in topo.singular_points if k == 0 and tuple(p) not in isolated]
            singular = [(tuple(p), k) for p, k in topo.singular_points if k > 0]
            messages = list(topo.messages)  # the tracer's fallbacks (arcs closed by chords)
    if edges:
        polylines = _split_edges_at(polylines, len(edges))
    else:
        ends = np.array([pl[i] for pl in polylines for i in (0, -1)]).reshape(-1, 2)
        for pt in _boundary_touches(Fb):
            if not len(ends) or np.min(np.linalg.norm(ends - np.array(pt), axis=1)) > 1e-7:
                if all(np.hypot(pt[0] - x, pt[1] - y) > 1e-9 for x, y in isolated):
                    isolated.append(pt)
    return polylines, isolated, singular, messages


def close_loops(polylines):
    """The tracer's arcs with two arcs between the same two nodes and no other arc at
    either node joined into one closed polyline (its last point repeats its first): a
    small oval of the section (near a tangent plane) is then one closed curve, whatever
    its size against the join distance. Nodes are the arcs' exact end points."""
    degree = {}
    for pl in polylines:
        for end in (pl[0], pl[-1]):
            key = tuple(end)
            degree[key] = degree.get(key, 0) + 1
    pairs, out = {}, []
    for pl in polylines:
        a, b = tuple(pl[0]), tuple(pl[-1])
        if a != b and degree[a] == 2 and degree[b] == 2:
            pairs.setdefault(frozenset((a, b)), []).append(pl)
        else:
            out.append(pl)
    for arcs in pairs.values():
        if len(arcs) == 2:
            first, second = arcs
            if tuple(second[0]) == tuple(first[-1]):
                out.append(np.vstack([first, second[1:]]))
            else:
                out.append(np.vstack([first, second[::-1][1:]]))
        else:
            out.extend(arcs)
    return out


def _split_edges_at(polylines, n_edges):
    """Cut the straight edge pieces (first ``n_edges``) at end points of the other pieces on them."""
    ends = [pl[0] for pl in polylines[n_edges:]] + [pl[-1] for pl in polylines[n_edges:]]
    out = []
    for a, b in polylines[:n_edges]:
        ab = b - a
        ws = [0.0, 1.0]
        for e in ends:
            w = float((e - a) @ ab / (ab @ ab))
            if 1e-9 < w < 1 - 1e-9 and np.linalg.norm(a + w * ab - e) < 1e-9:
                ws.append(w)
        ws = sorted(set(ws))
        pts = a + np.array(ws)[:, None] * ab
        for k in range(len(pts) - 1):
            seg = np.linspace(pts[k], pts[k + 1], 9)
            out.append(seg)
    return out + polylines[n_edges:]
