"""Run a script inside the real FreeCAD GUI under Xvfb and collect what it reports.

``run_gui(body)`` writes a script that executes ``body`` in FreeCAD's GUI
(``xvfb-run -a freecad script.py``) with a dict ``result`` in scope; whatever the
body stores there comes back as a dict, plus ``"error"`` holding the traceback
if the body raised. Tests then assert on it: nothing is mocked.
"""
import json
import os
import subprocess
import tempfile
import textwrap

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

_WRAPPER = '''
import json, os, sys, traceback
sys.path.insert(0, {root!r})
sys.path.insert(0, {tests!r})
result = {{}}
try:
    import FreeCAD, FreeCADGui
    exec(compile({body!r}, "gui_test_body", "exec"), {{"result": result, "__name__": "gui_test", "FreeCAD": FreeCAD, "App": FreeCAD, "FreeCADGui": FreeCADGui, "Gui": FreeCADGui}})
except BaseException:
    result["error"] = traceback.format_exc()
with open({out!r}, "w") as fh:
    json.dump(result, fh, default=str)
os._exit(0)
'''


def run_gui(body, timeout=240):
    """Execute ``body`` in FreeCAD's GUI under Xvfb; return the ``result`` dict it filled."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "result.json")
        script = os.path.join(tmp, "gui_script.py")
        with open(script, "w") as fh:
            fh.write(_WRAPPER.format(root=ROOT, tests=os.path.join(ROOT, "tests"), body=textwrap.dedent(body), out=out))
        env = dict(os.environ, QTWEBENGINE_DISABLE_SANDBOX="1")
        proc = subprocess.run(["xvfb-run", "-a", "freecad", script], env=env, timeout=timeout,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        if not os.path.exists(out):
            raise AssertionError("FreeCAD GUI produced no result; output:\n"
                                 + proc.stdout.decode(errors="replace")[-4000:])
        with open(out) as fh:
            return json.load(fh)
