"""Test set-up: the checkout on sys.path, real FreeCAD importable, a fresh document fixture."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import freecad_cagd  # noqa: E402,F401  (puts FreeCAD's library folder on sys.path)

import FreeCAD  # noqa: E402  (before any Part/Sketcher import: Part first crashes)
import pytest  # noqa: E402


@pytest.fixture
def doc():
    """A new FreeCAD document, closed after the test."""
    document = FreeCAD.newDocument("CAGDTest")
    yield document
    FreeCAD.closeDocument(document.Name)
