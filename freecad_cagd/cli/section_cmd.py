"""``section SOURCE --normal NX NY NZ --offset D [D ...] [--tol T] [--out FILE.FCStd] [--svg FILE.svg]``.

Plane sections ``n . x = D`` (``n`` normalised) of every face of SOURCE, computed by
``app.section_compute.compute_sections``. JSON (DESIGN.md): ``{"planes": [{"offset",
"components": [{"kind", "points", "length"}], "singular_points"}], "seconds"}``
plus per-plane counts and messages. ``--out`` writes a FreeCAD document holding
the source shape and a "CAGD Section" feature with one sketch per plane;
``--svg`` a picture of the sections seen along the normal.
"""
import os
import time

from freecad_cagd.core.errors import InputError

from .common import finite, positive, unit_normal

POINTS_TOL = 1e-4  # default chord tolerance of the JSON points, relative to the model size
HELP = "plane sections of the faces of a model (sketches, JSON, SVG)"


def add_arguments(parser):
    parser.add_argument("source", help="model file (.step .stp .iges .igs .brep .FCStd) or sample:NAME")
    parser.add_argument("--normal", nargs=3, required=True, metavar=("NX", "NY", "NZ"), help="plane normal")
    parser.add_argument("--offset", nargs="+", required=True, metavar="D", help="plane offsets (n.x = D)")
    parser.add_argument("--tol", help="tolerance (default 1e-7 of the model size)")
    parser.add_argument("--points-tol", help="chord tolerance of the JSON/SVG points (default 1e-4 of the model "
                        "size; 0: points on the true curve within --tol)")
    parser.add_argument("--out", metavar="FILE.FCStd", help="write a FreeCAD document with the sketches")
    parser.add_argument("--svg", metavar="FILE.svg", help="write a picture of the sections")


def _writable(path, suffix):
    if not path.lower().endswith(suffix):
        raise InputError("%s: the file name must end in %s" % (path, suffix))
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        raise InputError("%s: cannot write there" % path)
    return os.path.abspath(path)


def run(args):
    normal = unit_normal(args.normal)
    offsets = [finite(d, "--offset") for d in args.offset]
    tol = positive(args.tol, "--tol") if args.tol is not None else None
    out = _writable(args.out, ".fcstd") if args.out else None
    svg = _writable(args.svg, ".svg") if args.svg else None
    from freecad_cagd.app.section_compute import compute_sections, default_tolerance
    from freecad_cagd.app.sources import load_shape
    shape = load_shape(args.source)
    started = time.perf_counter()
    sections = compute_sections(shape, normal, offsets, tol=tol)
    seconds = time.perf_counter() - started
    points_tol = _points_tol(args, shape)
    result = {"planes": [s.to_dict(points_tol) for s in sections], "seconds": seconds,
              "normal": list(normal), "tolerance": tol if tol is not None else default_tolerance(shape.Faces)}
    if svg:
        from freecad_cagd.app.section_svg import write_svg
        write_svg(svg, sections, points_tol=points_tol)
        result["svg"] = svg
    if out:
        result["out"] = _write_document(out, args.source, shape, normal, offsets, tol)
    return result


def _points_tol(args, shape):
    """``--points-tol``, or 1e-4 of the model's bounding-box diagonal."""
    if args.points_tol is None:
        return POINTS_TOL * shape.BoundBox.DiagonalLength
    value = finite(args.points_tol, "--points-tol")
    if value < 0:
        raise InputError("--points-tol must be >= 0, got %g" % value)
    return value


def _write_document(path, source, shape, normal, offsets, tol):
    import FreeCAD
    from freecad_cagd.app.section_feature import make_section
    doc = FreeCAD.newDocument("CAGDSection")
    try:
        src = doc.addObject("Part::Feature", "Source")
        src.Label = "Source %s" % os.path.basename(source)
        src.Shape = shape
        feature = make_section(src, normal=normal, offsets=offsets, tol=tol, doc=doc)
        doc.saveAs(path)
        return {"file": path, "feature": feature.Name, "sketches": list(feature.SketchNames)}
    finally:
        FreeCAD.closeDocument(doc.Name)


def summary(result):
    lines = []
    for p in result["planes"]:
        c = p["counts"]
        lines.append("d = %.9g: %d curves (%d closed), %d isolated points, %d singular points%s"
                     % (p["offset"], c["curves"], c["closed"], c["isolated_points"], c["singular_points"],
                        (" [%s]" % "; ".join(p["messages"])) if p.get("messages") else ""))
    lines.append("%.3f s" % result["seconds"])
    if result.get("out"):
        lines.append("wrote %s" % result["out"]["file"])
    if result.get("svg"):
        lines.append("wrote %s" % result["svg"])
    return "\n".join(lines)
