"""Runs each case of a benchmark script in its own process, with a time limit.

``main(argv, script, cases, run_case, report)``: ``script --one CASE`` prints the JSON of
``run_case(CASE)``; without ``--one`` every case (or those named in ``argv``) runs as such a
child process within ``--limit`` seconds (default 300), so a case that hangs is reported
as not finishing, and ``report(result)`` prints each result.
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main(argv, script, cases, run_case, report):
    limit = 300.0
    if "--limit" in argv:
        i = argv.index("--limit")
        limit = float(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    if argv and argv[0] == "--one":
        print(json.dumps(run_case(argv[1])))
        return
    for case in argv or cases:
        try:
            res = subprocess.run([sys.executable, os.path.abspath(script), "--one", case], cwd=ROOT,
                                 capture_output=True, text=True, timeout=limit)
        except subprocess.TimeoutExpired:
            print("%-12s did not finish in %.0f s" % (case, limit))
            continue
        lines = [ln for ln in res.stdout.splitlines() if ln.startswith("{")]
        if res.returncode != 0 or not lines:
            print("%-12s failed: %s" % (case, (res.stderr.strip().splitlines() or ["?"])[-1]))
            continue
        report(json.loads(lines[-1]))
        sys.stdout.flush()
