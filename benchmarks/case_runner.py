"""Runs each case of a benchmark script in its own process, with a time limit.

``main(argv, script, cases, run_case, report, figure=None, repeat=1)``: ``script --one CASE``
prints the JSON of ``run_case(CASE)``; without ``--one`` every case (or those named in
``argv``) runs as such a child process within ``--limit`` seconds (default 300), so a case
that hangs is reported as not finishing, and ``report(result)`` prints each result.

``--repeat N`` (default ``repeat``) runs each case N times, each in a fresh process (nothing
is warmed by an earlier run: every run is a first run); with ``figure(result)`` giving
``(name, value)`` (or None), a case run more than once ends with one line: the median of
the value over its runs and its range. On a shared machine one run's figure moves by
tens of per cent; the median of fresh runs is the figure to read.
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _option(argv, name, default, kind):
    if name not in argv:
        return argv, default
    i = argv.index(name)
    return argv[:i] + argv[i + 2:], kind(argv[i + 1])


def _run_once(script, case, limit):
    """The JSON result of one child process, or the line saying why there is none."""
    try:
        res = subprocess.run([sys.executable, os.path.abspath(script), "--one", case], cwd=ROOT,
                             capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return None, "%-12s did not finish in %.0f s" % (case, limit)
    lines = [ln for ln in res.stdout.splitlines() if ln.startswith("{")]
    if res.returncode != 0 or not lines:
        return None, "%-12s failed: %s" % (case, (res.stderr.strip().splitlines() or ["?"])[-1])
    return json.loads(lines[-1]), None


def main(argv, script, cases, run_case, report, figure=None, repeat=1):
    argv, limit = _option(argv, "--limit", 300.0, float)
    argv, repeat = _option(argv, "--repeat", repeat, int)
    if argv and argv[0] == "--one":
        print(json.dumps(run_case(argv[1])))
        return
    for case in argv or cases:
        values = []
        for _ in range(max(repeat, 1)):
            res, why = _run_once(script, case, limit)
            if res is None:
                print(why)
                continue
            report(res)
            got = figure(res) if figure else None
            if got is not None:
                values.append(got)
            sys.stdout.flush()
        if len(values) > 1:
            name = values[0][0]
            v = sorted(x for _n, x in values)
            mid = v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])
            print("%-12s %s over %d fresh runs: median %.3g (range %.3g .. %.3g)"
                  % (case, name, len(v), mid, v[0], v[-1]))
            sys.stdout.flush()
