"""``section SOURCE --normal NX NY NZ --level D [D ...] [--tol T] [--certify] [--out FILE.FCStd] [--svg FILE.svg]``.

Plane sections ``n . x = D`` (``n`` normalised) of every face of SOURCE, computed by
``app.section_compute.compute_sections``; ``--offset`` is a hidden alias of ``--level``.
JSON (DESIGN.md): ``{"planes": [{"level", "offset" (the same value, its old name),
"components": [{"kind", "points", "length", "bspline"}], "singular_points"}], "seconds"}``
plus per-plane counts and messages; ``bspline`` ({"degree", "knots", "mults", "poles",
"weights"}) is the component's curve (its chain, lossless), ``points`` its samples at the
chord tolerance ``--points-tol`` (default 1e-4 of the model size; 0: the points within
``--tol`` of the true curve). ``--certify`` bounds every curve span's distance to the true
curve (``core.curves.certify``): each component's ``check`` then gives ``certified_spans``,
``spans`` and ``bound``. ``--out`` writes a FreeCAD document holding
the source shape and a "CAGD Section" feature with one sketch per plane;
``--svg`` a picture of the sections seen along the normal.
"""
import time

from freecad_cagd.core.sections.join import certified_counts

from .common import (add_level_argument, add_points_tol_argument, levels, output_path, points_tolerance, positive,
                     unit_normal, write_document)
HELP = "plane sections of the faces of a model (sketches, JSON, SVG)"


def add_arguments(parser):
    parser.add_argument("source", help="model file (.step .stp .iges .igs .brep .FCStd) or sample:NAME")
    parser.add_argument("--normal", nargs=3, required=True, metavar=("NX", "NY", "NZ"), help="plane normal")
    add_level_argument(parser, several=True)
    parser.add_argument("--tol", help="tolerance (default 1e-7 of the model size)")
    add_points_tol_argument(parser, "JSON/SVG")
    parser.add_argument("--certify", action="store_true",
                        help="bound each curve span's distance to the true curve (Bernstein bounds; slower)")
    parser.add_argument("--out", metavar="FILE.FCStd", help="write a FreeCAD document with the sketches")
    parser.add_argument("--svg", metavar="FILE.svg", help="write a picture of the sections")


def run(args):
    normal = unit_normal(args.normal)
    ds = levels(args)
    tol = positive(args.tol, "--tol") if args.tol is not None else None
    out = output_path(args.out, ".fcstd", "--out") if args.out else None
    svg = output_path(args.svg, ".svg", "--svg") if args.svg else None
    from freecad_cagd.app.section_compute import compute_sections, default_tolerance
    from freecad_cagd.app.sources import load_shape
    shape = load_shape(args.source)
    started = time.perf_counter()
    sections = compute_sections(shape, normal, ds, tol=tol, certify=args.certify)
    seconds = time.perf_counter() - started
    points_tol = points_tolerance(args.points_tol, shape)
    result = {"planes": [s.to_dict(points_tol) for s in sections], "seconds": seconds,
              "normal": list(normal), "tolerance": tol if tol is not None else default_tolerance(shape.Faces)}
    if svg:
        from freecad_cagd.app.files import write_atomic
        from freecad_cagd.app.section_svg import write_svg
        write_atomic(svg, lambda tmp: write_svg(tmp, sections, points_tol=points_tol), "--svg")
        result["svg"] = svg
    if out:
        result["out"] = _write_document(out, args.source, shape, normal, ds, tol, args.certify)
    return result


def _write_document(path, source, shape, normal, ds, tol, certify=False):
    from freecad_cagd.app.ownership import owned_sketches
    from freecad_cagd.app.section_feature import make_section

    def build(doc, src):
        feature = make_section(src, normal=normal, levels=ds, tol=tol, doc=doc, certify=certify)
        return {"feature": feature.Name, "sketches": [s.Name for s in owned_sketches(feature)]}
    return write_document(path, "CAGDSection", source, shape, build)


def summary(result):
    lines = []
    for p in result["planes"]:
        c = p["counts"]
        counts = certified_counts([comp.get("check", {}) for comp in p["components"]])
        certified = ", %d of %d curve spans certified" % counts if counts else ""
        lines.append("level = %.9g: %d curves (%d closed), %d isolated points, %d singular points%s%s"
                     % (p["level"], c["curves"], c["closed"], c["isolated_points"], c["singular_points"], certified,
                        (" [%s]" % "; ".join(p["messages"])) if p.get("messages") else ""))
    lines.append("%.3f s" % result["seconds"])
    if result.get("out"):
        lines.append("wrote %s" % result["out"]["file"])
    if result.get("svg"):
        lines.append("wrote %s" % result["svg"])
    return "\n".join(lines)
