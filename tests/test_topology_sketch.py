"""app/topology_sketch.py: the sketch of a curve's topology in a real FreeCAD document."""
import json

import numpy as np
import pytest

import FreeCAD

from freecad_cagd.app.topology_sketch import make_topology_sketch
from freecad_cagd.core.errors import InputError


def test_nodal_cubic_and_isolated_point_sketch(tmp_path):
    doc = FreeCAD.newDocument("TopologySketchTest")
    sk = make_topology_sketch("(y^2 - x^2*(x+1))*((x-3)^2 + y^2)", box=(-2, 4, -2, 2), tol=1e-6, doc=doc)
    assert sk.isValid()
    report = json.loads(sk.TopologyReport)
    assert report["components"] == 2
    kinds = [type(g).__name__ for g in sk.Geometry]
    assert kinds.count("Point") == 2                        # the node and the isolated point
    assert len(sk.Shape.Edges) == report["edges"] == 4
    assert all(c.Type == "Block" for c in sk.Constraints) and len(sk.Constraints) == len(kinds)
    pts = sorted((round(g.X, 12), round(g.Y, 12)) for g in sk.Geometry if type(g).__name__ == "Point")
    assert pts == [(0.0, 0.0), (3.0, 0.0)]
    # every sketch edge within tol of the curve y^2 = x^2 (x + 1) (away from the node)
    for e in sk.Shape.Edges:
        p = np.array([[v.x, v.y] for v in e.discretize(400)])
        p = p[np.hypot(p[:, 0], p[:, 1]) > 1e-2]
        f = p[:, 1] ** 2 - p[:, 0] ** 2 * (p[:, 0] + 1)
        g = np.hypot(-3 * p[:, 0] ** 2 - 2 * p[:, 0], 2 * p[:, 1])
        assert np.abs(f / g).max() <= 1e-6
    assert "1 component" not in sk.Label2 and "4 branches" in sk.Label2
    path = str(tmp_path / "topology.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    again = FreeCAD.openDocument(path)
    try:
        s = again.getObject("CurveTopology")
        again.recompute()
        assert s.isValid() and len(s.Shape.Edges) == 4
        assert json.loads(s.TopologyReport)["components"] == 2
    finally:
        FreeCAD.closeDocument(again.Name)


def test_circle_becomes_arcs_and_bad_input_creates_nothing(doc):
    sk = make_topology_sketch("x^2 + y^2 - 4", tol=1e-7, doc=doc)
    assert [type(g).__name__ for g in sk.Geometry] == ["ArcOfCircle", "ArcOfCircle"]
    assert all(abs(g.Radius - 2) < 1e-9 for g in sk.Geometry)
    before = len(doc.Objects)
    for bad in ("5", "x + q", "x^2 + y^2 - 1"):
        with pytest.raises(InputError):
            make_topology_sketch(bad, box=(0, 1, 1, 0) if bad.startswith("x^2") else None, doc=doc)
    with pytest.raises(InputError):
        make_topology_sketch("x - y", tol=0, doc=doc)
    assert len(doc.Objects) == before
