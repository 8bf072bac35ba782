"""The command line's common contract: --version, and --timeout on every command (one
budget: a time limit ends any command with one line on stderr and exit status 2)."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "freecad_cagd"] + list(args), cwd=cwd or ROOT,
                          capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, PYTHONPATH=ROOT))


def test_version():
    import freecad_cagd
    proc = cli("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == "cagd %s" % freecad_cagd.__version__


@pytest.mark.parametrize("args", [
    ["section", "sample:bicubic", "--normal", "0.3", "0.4", "1"] + ["--offset"] + ["%g" % (0.01 * k) for k in range(1, 60)],
    ["offset", "sample:die", "--normal", "1", "0", "0", "--offset", "-100", "--distance", "5"],
    ["topology", "--poly", "(x^2+y^2-1)*(x^2+4*y^2-2)*(x-y^3)"],
    ["implicitize", "--surface", "s^3+t", "t^3-s", "s*t^2+1"],
])
def test_every_command_honours_the_time_limit(args):
    proc = cli(*(args + ["--timeout", "1e-6", "--json"]))
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "time limit of 1e-06 s reached" in lines[0]


@pytest.mark.parametrize("value", ["abc", "0", "-1", "inf", "nan"])
def test_bad_timeouts_are_refused(value):
    proc = cli("topology", "--poly", "x-y", "--timeout", value)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1 and "--timeout" in proc.stderr \
        or "timeout" in proc.stderr


@pytest.mark.parametrize("command", [
    ["section", "sample:die", "--normal", "1", "0", "0", "--level", "-100"],
    ["offset", "sample:die", "--normal", "1", "0", "0", "--level", "-100", "--distance", "5"],
])
def test_a_tolerance_below_double_resolution_is_refused(command):
    """The die is about 455 long: 1e-20 cannot be met in doubles (the limit is 1000 eps x size,
    about 1e-10); 1e-9 can, and its points are on the plane within it."""
    proc = cli(*(command + ["--tol", "1e-20", "--json"]))
    assert proc.returncode == 2 and "double precision" in proc.stderr and len(proc.stderr.splitlines()) == 1
    if command[0] == "section":
        import json
        ok = cli(*(command + ["--tol", "1e-9", "--json"]))
        assert ok.returncode == 0
        pts = [p for c in json.loads(ok.stdout)["planes"][0]["components"] for p in c["points"]]
        assert pts and max(abs(p[0] + 100) for p in pts) <= 1e-9
