"""Paths of the workbench's resource files (icons, .ui forms)."""
import os

RESOURCES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                         "resources")


def icon(name):
    """Absolute path of ``resources/icons/<name>.svg``."""
    return os.path.join(RESOURCES, "icons", name + ".svg")
