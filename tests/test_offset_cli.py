"""``python3 -m freecad_cagd offset``: JSON contract, distances, bad input (exit 2), --out, ``--level``
and its hidden alias ``--offset``."""
import json
import os
import subprocess

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = "/usr/bin/python3"


def run_cli(*args):
    return subprocess.run([PY, "-m", "freecad_cagd", "offset", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)


def test_revolution_section_offsets_are_circles_at_distance_d():
    out = run_cli("sample:revolution", "--normal", "0", "0", "1", "--level", "0.5",
                  "--distance", "0.1", "--side", "both", "--json")
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout)
    assert res["distance"] == 0.1 and res["side"] == "both"
    assert res["planes"][0]["level"] == 0.5 and res["planes"][0]["offset"] == 0.5
    alias = run_cli("sample:revolution", "--normal", "0", "0", "1", "--offset", "0.5",
                    "--distance", "0.1", "--side", "both", "--json")
    assert alias.returncode == 0, alias.stderr
    assert json.loads(alias.stdout)["planes"] == res["planes"]
    assert len(res["critical_distances"]) == 2
    section = res["section"]["components"]
    assert section and all(c["kind"] == "closed" for c in section)
    r_sec = [np.hypot(*np.array(c["points"])[:, :2].T).mean() for c in section]
    comps = res["planes"][0]["components"]
    assert len(comps) == 2 * len(section)
    for c in comps:
        p = np.array(c["points"])
        assert np.allclose(p[:, 2], 0.5, atol=1e-9)
        r = np.hypot(p[:, 0], p[:, 1])
        assert min(abs(r.mean() - (rs + s * 0.1)) for rs in r_sec for s in (1, -1)) < 1e-5
        assert np.ptp(r) < 2e-5
    inside = [c for c in res["critical_distances"] if c["side"] == "left"][0]
    assert min(abs(inside["cusp"] - rs) for rs in r_sec) < 1e-5  # a circle's radius


def test_die_section_offset_and_document(tmp_path):
    path = str(tmp_path / "die_offset.FCStd")
    out = run_cli("sample:die", "--normal", "1", "0", "0", "--level", "-100", "--distance", "5",
                  "--side", "left", "--join", "round", "--json", "--out", path)
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout)
    comps = res["planes"][0]["components"]
    assert len(comps) == 1 and comps[0]["kind"] == "open"
    src = np.vstack([np.array(c["points"]) for c in res["section"]["components"]])
    pts = np.array(comps[0]["points"])
    assert np.allclose(pts[:, 0], -100.0, atol=1e-6)
    # every offset point is 5 from the section polyline (dense: within its tolerance)
    seg_a, seg_b = src[:-1], src[1:]
    ab = seg_b - seg_a
    for p in pts[::25]:
        u = np.clip(((p - seg_a) * ab).sum(1) / (ab * ab).sum(1), 0, 1)
        dist = np.linalg.norm(p - seg_a - u[:, None] * ab, axis=1).min()
        assert abs(dist - 5.0) < 1e-3
    assert os.path.getsize(path) > 1000 and res["out"]["feature"]
    assert "of the plane n.x = -100" in run_cli("sample:die", "--normal", "1", "0", "0", "--level", "-100",
                                                "--distance", "5").stdout


def test_bad_input_exits_2_with_one_line():
    cases = [("--distance", "0"), ("--distance", "-1"), ("--distance", "nan"), ("--distance", "x")]
    for flag, value in cases:
        out = run_cli("sample:die", "--normal", "1", "0", "0", "--offset", "-100", flag, value)
        assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, (value, out.stderr)
    out = run_cli("sample:die", "--normal", "1", "0", "0", "--level", "1000", "--distance", "1")
    assert out.returncode == 2 and "nothing to offset" in out.stderr
    out = run_cli("sample:die", "--normal", "1", "0", "0", "--distance", "1")
    assert out.returncode == 2 and "--level" in out.stderr
    out = run_cli("sample:die", "--normal", "1", "0", "0", "--level", "1", "--offset", "1", "--distance", "1")
    assert out.returncode == 2 and "old name" in out.stderr
    out = run_cli("sample:die", "--normal", "0", "0", "0", "--offset", "0", "--distance", "1")
    assert out.returncode == 2


def _brep(tmp_path, name, make):
    """A FreeCAD shape saved as BREP (in a subprocess: the CLI is what is tested)."""
    path = str(tmp_path / (name + ".brep"))
    script = ("import sys; sys.path.insert(0, '/usr/lib/freecad-python3/lib'); import FreeCAD, Part; "
              "Part.%s.exportBrep(%r)" % (make, path))
    subprocess.run([PY, "-c", script], check=True, timeout=120)
    return path


def torus_section_distance(q, x_level=2.0, R=3.0, r=1.0, samples=40001):
    """Distance (in the plane x = 2) to the exact section of the torus: for v on the tube,
    cos u = x / (R + r cos v) gives the points (y, z) = (+-(R + r cos v) sin u, r sin v)."""
    v = np.linspace(0.0, 2 * np.pi, samples)
    rho = R + r * np.cos(v)
    ok = np.abs(x_level / rho) <= 1
    u = np.arccos(x_level / rho[ok])
    pts = np.vstack([np.column_stack([rho[ok] * np.sin(u), r * np.sin(v[ok])]),
                     np.column_stack([-rho[ok] * np.sin(u), r * np.sin(v[ok])])])
    return np.array([np.hypot(*(pts - p).T).min() for p in q])


def test_torus_section_through_its_inner_equator_offsets_without_recursion(tmp_path):
    """The plane x = 2 touches the torus (3, 1) along its inner equator: the section is a
    figure eight whose pieces meet at the singular point; the offset used to raise
    RecursionError in the bridge between them."""
    torus = _brep(tmp_path, "torus", "makeTorus(3, 1)")
    out = run_cli(torus, "--normal", "1", "0", "0", "--offset", "2", "--distance", "0.1", "--json")
    assert out.returncode == 0, out.stderr
    comps = json.loads(out.stdout)["planes"][0]["components"]
    assert comps
    pts = np.vstack([np.array(c["points"])[::50] for c in comps])
    assert np.allclose(pts[:, 0], 2.0, atol=1e-9)
    assert np.abs(torus_section_distance(pts[:, 1:]) - 0.1).max() < 1e-4


def test_cylinder_circle_at_and_near_its_critical_distance(tmp_path):
    cylinder = _brep(tmp_path, "cylinder", "makeCylinder(1, 3)")
    for d in ("1", "0.9999999999999989"):
        out = run_cli(cylinder, "--normal", "0", "0", "1", "--offset", "1.5", "--distance", d,
                      "--side", "left", "--json")
        assert out.returncode == 0, out.stderr
        plane = json.loads(out.stdout)["planes"][0]
        assert plane["components"] == []
        assert any("single point" in m for m in plane["messages"])
    out = run_cli(cylinder, "--normal", "0", "0", "1", "--offset", "1.5", "--distance", "1e6",
                  "--side", "both", "--json")
    assert out.returncode == 0, out.stderr
    plane = json.loads(out.stdout)["planes"][0]
    p = np.array(plane["components"][0]["points"])
    assert len(plane["components"]) == 1
    assert np.abs(np.hypot(p[:, 0], p[:, 1]) - (1e6 + 1)).max() < 1e-2
    assert any("vanishes" in m for m in plane["messages"])


def square_distance(p, a):
    """Distance of plane points to the boundary of the square [0, a]^2 (closed form)."""
    q = np.abs(p - a / 2) - a / 2
    outside = np.hypot(np.maximum(q[:, 0], 0), np.maximum(q[:, 1], 0))
    return np.where((q[:, 0] > 0) | (q[:, 1] > 0), outside, -np.maximum(q[:, 0], q[:, 1]))


def test_offset_json_gives_the_sketch_curves_as_one_bspline_and_points_at_points_tol(tmp_path):
    """A 10 mm box cut at z = 5 offset outwards by 2 with round joins: the component's
    ``bspline``, built in FreeCAD from the JSON and sampled by OCC, is at distance 2 from
    the square; its length is 4 a + 2 pi d; the ``points`` lie on it (OCC ``distToShape``)
    with chords within ``--points-tol`` of it at their midpoints."""
    import FreeCAD
    import Part
    box = _brep(tmp_path, "box", "makeBox(10, 10, 10)")
    out = run_cli(box, "--normal", "0", "0", "1", "--level", "5", "--distance", "2", "--side", "right",
                  "--join", "round", "--points-tol", "0.01", "--json")
    assert out.returncode == 0, out.stderr
    (comp,) = json.loads(out.stdout)["planes"][0]["components"]
    form, check = comp["bspline"], comp["check"]
    assert comp["kind"] == "closed" and check["certified"] is False and check["points_per_span"] == 5
    curve = Part.BSplineCurve()
    curve.buildFromPolesMultsKnots([FreeCAD.Vector(*p) for p in form["poles"]], form["mults"], form["knots"],
                                   False, form["degree"], form["weights"])
    edge = curve.toShape()
    assert abs(edge.Length - (40 + 4 * np.pi)) < 1e-6
    pts = np.array([[v.x, v.y, v.z] for v in edge.discretize(400)])
    assert np.abs(pts[:, 2] - 5).max() < 1e-9
    assert np.abs(square_distance(pts[:, :2], 10.0) - 2.0).max() < 1e-6
    P = np.array(comp["points"])
    mids = 0.5 * (P[:-1] + P[1:])
    on = [edge.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0] for p in P[::5]]
    sag = [edge.distToShape(Part.Vertex(FreeCAD.Vector(*m)))[0] for m in mids]
    assert max(on) < 1e-9 and max(sag) <= 0.01 and len(P) < 200
    fine = run_cli(box, "--normal", "0", "0", "1", "--level", "5", "--distance", "2", "--side", "right",
                   "--join", "round", "--points-tol", "0", "--json")
    P0 = np.array(json.loads(fine.stdout)["planes"][0]["components"][0]["points"])
    assert len(P0) > 10 * len(P) and np.abs(square_distance(P0[:, :2], 10.0) - 2.0).max() < 1e-6
