"""Crossings of raw offset polylines (``offsets.intersect.segment_intersections``) against a
brute-force comparison of every pair of segments.

The search skips the chunk pairs of one path whose stretch turns by less than pi (such a
stretch cannot cross itself); these cases turn a lot within a few segments (the loops of a
prolate cycloid, like an offset's swallowtails), wander at random, or cross another path.
"""
import numpy as np

from freecad_cagd.core.offsets.intersect import circle_crossings, segment_intersections
from freecad_cagd.core.offsets.raw import EndCircle, RawPath


def path_of(points, closed=False):
    path = RawPath(closed)
    path.add_run("bridge", points)
    return path.finish()


def brute_force(paths):
    """Every crossing (k1, i1, k2, i2) of two non-neighbouring segments, k1 <= k2."""
    out = set()
    for k1, p in enumerate(paths):
        for k2 in range(k1, len(paths)):
            q = paths[k2]
            m1, m2 = len(p.V) - 1, len(q.V) - 1
            for i in range(m1):
                A0, r = p.V[i], p.V[i + 1] - p.V[i]
                for j in range(i + 2 if k1 == k2 else 0, m2):
                    if k1 == k2 and p.closed and i == 0 and j == m1 - 1:
                        continue  # neighbours across the seam
                    B0, s = q.V[j], q.V[j + 1] - q.V[j]
                    den = r[0] * s[1] - r[1] * s[0]
                    if den == 0:
                        continue
                    w = B0 - A0
                    a = (w[0] * s[1] - w[1] * s[0]) / den
                    b = (w[0] * r[1] - w[1] * r[0]) / den
                    if 0 <= a < 1 and 0 <= b < 1:
                        out.add((k1, i, k2, j))
    return out


def found(paths):
    out = set()
    for k1, i1, _a1, k2, i2, _a2 in segment_intersections(paths):
        out.add((k1, i1, k2, i2) if (k1, i1) <= (k2, i2) else (k2, i2, k1, i1))
    return out


def test_the_loops_of_a_prolate_cycloid():
    t = np.linspace(0.0, 6 * np.pi, 400)
    paths = [path_of(np.column_stack([t - 1.5 * np.sin(t), 1 - 1.5 * np.cos(t)]))]
    truth = brute_force(paths)
    assert len(truth) == 2 and found(paths) == truth  # the loops about t = 2 pi and 4 pi


def test_a_random_walk_and_a_closed_wobbly_loop_crossed_by_a_line():
    rng = np.random.default_rng(11)
    walk = np.cumsum(rng.normal(size=(150, 2)), axis=0)
    th = np.linspace(0.0, 2 * np.pi, 241)
    loop = np.column_stack([(5 + np.sin(7 * th)) * np.cos(th), (5 + np.sin(7 * th)) * np.sin(th)])
    line = np.array([[-8.0, -1.0], [8.0, 1.5]])
    paths = [path_of(walk), path_of(loop, closed=True), path_of(line)]
    truth = brute_force(paths)
    assert len(truth) > 20 and found(paths) == truth


def test_end_circles_cut_a_random_walk_where_it_crosses_them():
    """Against the sign changes of ``|X - c| - R`` at the walk's vertices (a segment crosses a
    circle an odd number of times exactly when its ends lie on different sides; even counts
    are the segments whose middle dips in, found by their nearest point to the centre)."""
    rng = np.random.default_rng(5)
    walk = path_of(np.cumsum(rng.normal(size=(300, 2)), axis=0))
    circles = [EndCircle(walk.V[40] + (0.3, -0.2), 4.0, 1e-9), EndCircle(walk.V[200], 2.5, 1e-9)]
    got = circle_crossings([walk], circles)
    for c in circles:
        side = np.hypot(*(walk.V - c.centre).T) > c.radius
        A, r = walk.V[:-1] - c.centre, np.diff(walk.V, axis=0)
        a = np.clip(-np.einsum("ij,ij->i", A, r) / np.einsum("ij,ij->i", r, r), 0, 1)
        dips = (np.hypot(*(A + a[:, None] * r).T) < c.radius) & side[:-1] & side[1:]
        want = np.where(side[:-1] != side[1:], 1, 0) + np.where(dips, 2, 0)
        mine = [(i, x) for k, i, x in got if abs(np.hypot(*(walk.V[i] + x * r[i] - c.centre)) - c.radius) < 1e-9]
        assert np.bincount([i for i, _ in mine], minlength=len(r)).tolist() == want.tolist()
    assert len(got) > 10



def test_collinear_overlapping_segments_are_cut_at_the_ends_of_the_overlap():
    """Parallel segments never cross, so two raw offsets that coincide along a stretch (the
    offsets of an edge two components share) must be cut where one's end vertices lie inside
    the other's segment: here B = (2, 0) -> (8, 0) -> (8, 3) runs along A = (0, 0) -> (10, 0)."""
    a = path_of(np.array([[0.0, 0.0], [10.0, 0.0]]))
    b = path_of(np.array([[2.0, 0.0], [8.0, 0.0], [8.0, 3.0]]))
    cuts = segment_intersections([a, b])
    on_a = sorted(round(i + f, 12) for k1, i, f, k2, j, g in cuts)
    on_b = sorted(round(j + g, 12) for k1, i, f, k2, j, g in cuts)
    assert on_a == [0.2, 0.8] and on_b == [0.0, 1.0]
    # a parallel segment off the line is no overlap
    c = path_of(np.array([[2.0, 1e-6], [8.0, 1e-6]]))
    assert segment_intersections([a, c]) == []


def test_an_open_path_turning_less_than_pi_is_simple_and_the_others_are_not_taken_so():
    """``is_simple_open``: random open paths (seed 11) turning by less than 0.9 pi in all are
    simple, and the brute force finds no crossing on any of them; the loops of a prolate
    cycloid (they cross) and closed paths are not taken as simple."""
    from freecad_cagd.core.offsets.intersect import is_simple_open
    rng = np.random.default_rng(11)
    simple = 0
    for _ in range(200):
        heading = np.cumsum(rng.normal(scale=0.1, size=30))
        P = np.cumsum(np.column_stack([np.cos(heading), np.sin(heading)]) * rng.uniform(0.1, 2, (30, 1)), axis=0)
        path = path_of(P)
        if is_simple_open(path):
            simple += 1
            assert not brute_force([path])
    assert simple >= 50
    t = np.linspace(0, 4 * np.pi, 200)
    cycloid = path_of(np.column_stack([t - 2 * np.sin(t), 1 - 2 * np.cos(t)]))
    assert brute_force([cycloid]) and not is_simple_open(cycloid)
    square = path_of(np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], float), closed=True)
    assert not is_simple_open(square)
