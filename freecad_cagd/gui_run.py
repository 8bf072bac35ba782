"""Running a Python script inside FreeCAD's GUI under Xvfb (the demo, the README screenshots).

``run_in_gui(script, folder)`` writes ``script`` into ``folder``, runs ``xvfb-run -a
freecad SCRIPT`` on a 1400x900 virtual screen (``QTWEBENGINE_DISABLE_SANDBOX=1``, needed
as root) and removes the script again; the script ends FreeCAD itself (``os._exit``).
"""
import os
import subprocess
import tempfile

SCREEN = "-screen 0 1400x900x24"


def run_in_gui(script, folder, timeout=600):
    """Run ``script`` (Python source) in FreeCAD's GUI under Xvfb; returns the exit status."""
    fd, path = tempfile.mkstemp(suffix="_gui.py", dir=folder)
    with os.fdopen(fd, "w") as fh:
        fh.write(script)
    env = dict(os.environ, QTWEBENGINE_DISABLE_SANDBOX="1")
    try:
        return subprocess.run(["xvfb-run", "-a", "-s", SCREEN, "freecad", path], env=env, check=False,
                              timeout=timeout, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    finally:
        os.remove(path)
