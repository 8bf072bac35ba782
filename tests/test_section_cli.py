"""The ``section`` command line: JSON, SVG and FreeCAD output, ``--level`` and its hidden alias
``--offset``, bad input as one line on stderr with exit status 2."""
import json
import os
import subprocess
import sys

import pytest

import FreeCAD

from freecad_cagd.app.ownership import owned_sketches

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "freecad_cagd", "section"] + list(args), cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)


def test_cli_json_fcstd_and_svg(tmp_path):
    out, svg = str(tmp_path / "die.FCStd"), str(tmp_path / "die.svg")
    proc = _cli("sample:die", "--normal", "0", "0", "2", "--level", "55", "60", "999", "--json",
                "--out", out, "--svg", svg)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert [p["level"] for p in data["planes"]] == [55.0, 60.0, 999.0]
    assert [p["offset"] for p in data["planes"]] == [55.0, 60.0, 999.0]  # the old name, one release
    assert data["seconds"] > 0
    comp = data["planes"][0]["components"][0]
    assert comp["kind"] == "open" and comp["length"] > 10
    assert all(abs(p[2] - 55.0) < 1e-9 for p in comp["points"])
    assert data["planes"][2]["components"] == [] and data["planes"][2]["messages"]
    drawn = open(svg).read()  # one polyline per curve component (a straight one needs only its end points)
    assert drawn.count("<polyline") == sum(c["kind"] != "point" for p in data["planes"] for c in p["components"]) > 0
    assert sorted(os.listdir(tmp_path)) == ["die.FCStd", "die.svg"]  # written atomically: no leftovers
    reopened = FreeCAD.openDocument(out)
    try:
        feature = reopened.getObject(data["out"]["feature"])
        sketches = owned_sketches(feature)
        assert len(sketches) == 3
        assert [round(s.Placement.Base.z, 9) for s in sketches] == [55.0, 60.0, 999.0]
        assert sketches[0].GeometryCount >= 1
    finally:
        FreeCAD.closeDocument(reopened.Name)


@pytest.mark.parametrize("args,text", [
    (["sample:die", "--normal", "0", "0", "0", "--level", "1"], "zero vector"),
    (["sample:die", "--normal", "0", "0", "1", "--level", "nan"], "finite"),
    (["sample:die", "--normal", "0", "0", "1", "--level", "inf"], "finite"),
    (["sample:die", "--normal", "0", "0", "1", "--level", "1", "--tol", "0"], "> 0"),
    (["/nonexistent/x.step", "--normal", "0", "0", "1", "--level", "1"], "no such file"),
    (["sample:die", "--normal", "0", "0", "1", "--level", "1", "--out", "/nonexistent/x.FCStd"], "cannot be written"),
    (["sample:die", "--normal", "0", "0", "1"], "--level"),
    (["sample:die", "--normal", "0", "0", "1", "--level", "1", "--offset", "2"], "--offset is its old name"),
])
def test_cli_bad_input_exit_2(args, text):
    proc = _cli(*args)
    assert proc.returncode == 2
    assert text in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_cli_unreadable_file(tmp_path):
    bad = tmp_path / "junk.step"
    bad.write_text("this is not STEP\n")
    proc = _cli(str(bad), "--normal", "0", "0", "1", "--level", "1")
    assert proc.returncode == 2 and proc.stderr.startswith("error:")


def test_offset_is_a_hidden_alias_of_level():
    by_level = _cli("sample:die", "--normal", "0", "0", "1", "--level", "60", "--json")
    by_offset = _cli("sample:die", "--normal", "0", "0", "1", "--offset", "60", "--json")
    assert by_level.returncode == 0 and by_offset.returncode == 0, by_offset.stderr
    planes = json.loads(by_level.stdout)["planes"]
    assert planes[0]["level"] == 60.0 and planes[0]["components"]
    assert json.loads(by_offset.stdout)["planes"] == planes
    text = _cli("sample:die", "--normal", "0", "0", "1", "--level", "60").stdout
    assert text.startswith("level = 60: 1 curves")
    usage = _cli("--help").stdout
    assert "--level" in usage and "--offset" not in usage


def test_cli_refuses_a_target_that_is_not_a_regular_file(tmp_path):
    folder = tmp_path / "taken.svg"
    folder.mkdir()
    proc = _cli("sample:die", "--normal", "0", "0", "1", "--level", "60", "--svg", str(folder))
    assert proc.returncode == 2 and "is a directory" in proc.stderr
    assert folder.is_dir() and list(folder.iterdir()) == []
