"""Document side of the workbench: the public Python API (``make_*``) and conversions.

Names are exported lazily (PEP 562) from the modules that hold them, so
``import freecad_cagd.app`` stays cheap and works headless. Every ``make_*`` and
``compute_sections`` take ``timeout=`` (seconds): the work budget of ``core.budget``
ends the call with an ``InputError`` and leaves the document as it was.
"""
from freecad_cagd.lazy_exports import lazy_exports

import freecad_cagd  # noqa: F401  (makes FreeCAD importable from plain python3)
import FreeCAD  # noqa: F401,E402  (must precede Part/Sketcher: importing Part first crashes 0.20)

_EXPORTS = {
    # spline conversion (app/convert.py)
    "surface_from_part": "freecad_cagd.app.convert",
    "curve_from_part": "freecad_cagd.app.convert",
    "surface_to_part": "freecad_cagd.app.convert",
    "curve_to_part": "freecad_cagd.app.convert",
    "face_data": "freecad_cagd.app.convert",
    # samples and sources
    "sample_face": "freecad_cagd.app.samples",
    "make_sample": "freecad_cagd.app.samples",
    "load_shape": "freecad_cagd.app.sources",
    # features (one line per public make_* function)
    "make_topology_sketch": "freecad_cagd.app.topology_sketch",
    "TopologyCancelled": "freecad_cagd.app.topology_sketch",
    # sketch writing (app/sketch_writer.py)
    "fit_curve_2d": "freecad_cagd.app.sketch_writer",
    "fill_sketch": "freecad_cagd.app.sketch_writer",
    "plane_placement": "freecad_cagd.app.sketch_writer",
    "to_sketch_coords": "freecad_cagd.app.sketch_writer",
    "from_sketch_coords": "freecad_cagd.app.sketch_writer",
    "make_section": "freecad_cagd.app.section_feature",
    "compute_sections": "freecad_cagd.app.section_compute",
    "make_offset": "freecad_cagd.app.offset_feature",
    "make_offset_surface_section": "freecad_cagd.app.offset_surface_section",
    "OffsetCancelled": "freecad_cagd.app.offset_base",
    "make_implicit_database": "freecad_cagd.app.implicit_database",
    "make_form_error": "freecad_cagd.app.form_error",
    "FormErrorCancelled": "freecad_cagd.app.form_error",
    "owned_sketches": "freecad_cagd.app.ownership",
}


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
