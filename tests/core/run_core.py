"""Run the core tests with FreeCAD, its modules and Qt made unimportable.

An import hook (a ``sys.meta_path`` finder) refuses ``FreeCAD``, ``FreeCADGui``,
``Part``, ``Sketcher`` and the Qt bindings, and FreeCAD's library folders are
taken off ``sys.path``: only numpy, scipy, sympy and python-flint (and the standard
library) remain. A core module that imports FreeCAD, even lazily inside a
function a test reaches, fails here. Exit status: pytest's.
"""
import importlib.abc
import os
import sys

BLOCKED = ("FreeCAD", "FreeCADGui", "Part", "Sketcher", "Mesh", "Points", "Import", "PySide", "PySide2",
           "shiboken2", "pivy")
HERE = os.path.dirname(os.path.abspath(__file__))


class BlockFreeCAD(importlib.abc.MetaPathFinder):
    """Refuses the FreeCAD and Qt modules."""

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError("%s is blocked: core tests run without FreeCAD and Qt" % name)
        return None


def main():
    sys.meta_path.insert(0, BlockFreeCAD())
    sys.path[:] = [p for p in sys.path if "freecad" not in p.lower()]
    import pytest
    return pytest.main(["-q", "-p", "no:cacheprovider", "--confcutdir", HERE, "--rootdir", HERE, HERE]
                       + sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
