"""CAGD Sections & Offsets: algebraic plane sections and d-offsets of B-spline faces.

Layers (one direction only): ``core`` (pure mathematics, never imports FreeCAD),
``app`` (document side, never imports Qt/FreeCADGui), ``gui`` (thin commands).

Importing this package makes FreeCAD importable from Debian's plain
``/usr/bin/python3`` (it appends FreeCAD's library folder when FreeCAD is not yet
imported) and puts the Addon-Manager package folder
``<UserAppData>/AdditionalPythonPackages`` (where ``make deps`` installs
python-flint) on ``sys.path``.
"""
import os
import sys

__version__ = "0.1.0"

FREECAD_LIB_DIRS = ("/usr/lib/freecad-python3/lib", "/usr/lib/freecad/lib")


def _user_app_data_dir():
    """FreeCAD's user data folder, without importing FreeCAD (same rule as 0.20)."""
    if "FreeCAD" in sys.modules:
        return sys.modules["FreeCAD"].getUserAppDataDir()
    return os.path.join(os.path.expanduser("~"), ".local", "share", "FreeCAD")


def _setup_paths():
    if "FreeCAD" not in sys.modules:
        for folder in FREECAD_LIB_DIRS:
            if os.path.isdir(folder) and folder not in sys.path:
                sys.path.append(folder)
    extra = os.path.join(_user_app_data_dir(), "AdditionalPythonPackages")
    if os.path.isdir(extra) and extra not in sys.path:
        sys.path.append(extra)


_setup_paths()
