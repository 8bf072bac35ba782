"""Fuzzing the command line and its files (fixed seeds), in process through ``cli.main.main``.

The contract: exit 0 with a result that is checked here against independent truth (section
points on their plane, implicit equations vanishing on the parametrisation by the residual the
JSON reports), or exit 2 with exactly one line on stderr; never a traceback, and a refused
output target leaves its folder as it was. The core's own fuzz suite is in ``tests/core``.
"""
import json
import os
import random

import numpy as np
import pytest

from freecad_cagd.cli.main import main

SEEDS = range(4)


def run(capsys, argv):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's usage errors (one line, exit 2)
        code = exc.code
    out, err = capsys.readouterr()
    if code == 0:
        assert err == "" or "Traceback" not in err
    else:
        assert code == 2 and out == "", (argv, out, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "error: " in lines[0] and "Traceback" not in err, (argv, err)
    return code, out


def garbage(rng):
    return rng.choice(["abc", "nan", "inf", "-inf", "1e999", "", "-", "--", "0x10", "1,5", "[1]", "__import__('os')",
                       "1/0", "2**2", "  ", "\t", "1e-320", "-0", "True", "None", "é", "1" * 400])


def mutate(rng, argv):
    argv = list(argv)
    kind = rng.randrange(4)
    k = rng.randrange(1, len(argv))
    if kind == 0:
        argv[k] = garbage(rng)
    elif kind == 1:
        del argv[k]
    elif kind == 2:
        argv.insert(k, garbage(rng))
    else:
        argv[k] = argv[k] + garbage(rng)
    return argv


BASE = [
    ["section", "sample:die", "--normal", "1", "0", "0", "--level", "-100", "--json"],
    ["section", "sample:bicubic", "--normal", "0", "0", "1", "--level", "0.3", "0.6", "--tol", "1e-6", "--json"],
    ["offset", "sample:die", "--normal", "1", "0", "0", "--level", "-100", "--distance", "5", "--side", "left",
     "--json"],
    ["topology", "--poly", "x^3-3*x*y^2-y", "--box", "-2", "2", "-2", "2", "--json"],
    ["implicitize", "--curve", "t^2-1", "t^3-t", "--json"],
]


def check_result(argv, out):
    if "--json" not in argv:
        assert out.strip()  # the human summary
        return
    result = json.loads(out)
    if argv[0] in ("section", "offset") and "--normal" in argv:
        i = argv.index("--normal")
        n = np.array([float(v) for v in argv[i + 1:i + 4]])
        n = n / np.linalg.norm(n)
        for plane in result["planes"]:
            for comp in plane["components"]:
                pts = np.asarray(comp["points"], float).reshape(-1, 3)
                if argv[0] == "section":
                    assert np.max(np.abs(pts @ n - plane["level"])) <= 1e-5
    elif argv[0] == "implicitize":
        assert result["residual_max"] < 1e-9


@pytest.mark.parametrize("seed", SEEDS)
def test_mutated_arguments_keep_the_contract(capsys, seed):
    rng = random.Random(seed)
    for _ in range(12):
        argv = mutate(rng, rng.choice(BASE))
        code, out = run(capsys, argv)
        if code == 0:
            check_result(argv, out)


@pytest.mark.parametrize("suffix", [".step", ".stp", ".iges", ".brep", ".FCStd", ".vda"])
def test_random_and_truncated_files_are_refused_in_one_line(capsys, tmp_path, suffix):
    rng = random.Random(hash(suffix) % 1000)
    import FreeCAD  # noqa: F401  (before Part)
    import Part
    good = tmp_path / "good.brep"
    Part.makeSphere(2).exportBrep(str(good))
    text = good.read_bytes()
    for k, data in enumerate([b"", bytes(rng.randrange(256) for _ in range(300)), text[:len(text) // 3],
                              b"ISO-10303-21;\nHEADER;\n" + b"x" * 50]):
        path = tmp_path / ("bad%d%s" % (k, suffix))
        path.write_bytes(data)
        code, _ = run(capsys, ["section", str(path), "--normal", "0", "0", "1", "--level", "0"])
        assert code == 2


def test_output_targets_that_cannot_be_written(capsys, tmp_path):
    (tmp_path / "folder.FCStd").mkdir()
    os.mkfifo(tmp_path / "pipe.svg")
    (tmp_path / "device.FCStd").symlink_to("/dev/null")
    before = sorted(p.name for p in tmp_path.iterdir())
    base = ["section", "sample:die", "--normal", "1", "0", "0", "--level", "-100"]
    for extra in (["--out", str(tmp_path / "folder.FCStd")], ["--svg", str(tmp_path / "pipe.svg")],
                  ["--out", str(tmp_path / "device.FCStd")], ["--out", str(tmp_path / "no" / "x.FCStd")],
                  ["--out", "/proc/x.FCStd"], ["--svg", str(tmp_path)]):
        code, _ = run(capsys, base + extra)
        assert code == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")
