"""``offset SOURCE --normal NX NY NZ --level D --distance R [--side both|left|right]
[--join sharp|round] [--surface] [--tol T] [--points-tol P] [--out FILE.FCStd]``.

Sections SOURCE by the plane ``n . x = D`` (``app.section_compute.compute_sections``;
``--offset`` is a hidden alias of ``--level``)
and offsets all its curve components together at distance R (trimmed: the
boundary of the points at distance >= R on the chosen side; closed components are
oriented counter-clockwise seen along n, so *left* is their inside). JSON as for
``section`` (``planes[0].level``, and ``offset`` for one release) — ``planes[0].components``
are the offset curves, each with its ``bspline`` (the lines, arcs and splines the sketch
holds, joined exactly into one B-spline: ``core.curves.joined``), its ``points`` sampled from
that at ``--points-tol`` (0: the trimmed polyline, within tol / 4 of the true offset),
``length``, ``corners`` and ``check`` (how the curves were checked against the true offset:
``offset_curves.offset_check``) — plus ``distance``,
``side``, ``join``, ``critical_distances`` (per side: ``cusp``, ``collision``,
``first``, with their points in 3D; ``collision_sampled`` when the collision is a pair of grid
samples, then within ``first_slack`` of the true one) and ``section`` (the section itself).

``--surface`` gives instead the section by the same plane of the offset *surface*
at distance R of the faces (the path of the centre of a ball tool of radius R,
``core.offsets.surface``), which is not the 2D offset of the section.
``--out`` writes a FreeCAD document with the source, the "CAGD Section" and the
"CAGD Offset" (or "CAGD Offset-surface section") features.
"""
import time

from freecad_cagd.core.errors import InputError

from .common import (add_level_argument, add_points_tol_argument, finite, levels, output_path, points_tolerance,
                     positive, unit_normal, write_document)

HELP = "trimmed d-offsets of a plane section (or the section of the offset surface)"


def add_arguments(parser):
    parser.add_argument("source", help="model file (.step .stp .iges .igs .brep .FCStd) or sample:NAME")
    parser.add_argument("--normal", nargs=3, required=True, metavar=("NX", "NY", "NZ"), help="plane normal")
    add_level_argument(parser, several=False)
    parser.add_argument("--distance", required=True, metavar="R", help="offset distance R > 0")
    parser.add_argument("--side", choices=("both", "left", "right"), default="both",
                        help="side of the curves (closed curves: left = inside)")
    parser.add_argument("--join", choices=("sharp", "round"), default="sharp", help="joins at corners")
    parser.add_argument("--surface", action="store_true",
                        help="section of the offset surface (ball-tool centre path) instead")
    parser.add_argument("--tol", help="tolerance (default 1e-7 of the model size)")
    add_points_tol_argument(parser)
    parser.add_argument("--out", metavar="FILE.FCStd", help="write a FreeCAD document with the features")


def _point3(placement, p):
    from freecad_cagd.app.sketch_writer import from_sketch_coords
    return [float(v) for v in from_sketch_coords(placement, [p])[0]]


def _critical_3d(placement, critical):
    out = []
    for c in critical:
        c = dict(c)
        if c["cusp_at"] is not None:
            c["cusp_at"] = _point3(placement, c["cusp_at"])
        if c["collision_between"] is not None:
            c["collision_between"] = [_point3(placement, p) for p in c["collision_between"]]
        c["concave_corners"] = [_point3(placement, p) for p in c["concave_corners"]]
        out.append(c)
    return out


def _curve_offsets(section, d, side, join, tol, points_tol):
    from freecad_cagd.app.offset_feature import offset_pieces
    from freecad_cagd.app.sources import section_pieces
    from freecad_cagd.app.sketch_writer import from_sketch_coords
    from freecad_cagd.core.curves.joined import join_forms, sample_form
    from freecad_cagd.core.curves.offset_curves import offset_check, written_offsets
    placement, pieces = section_pieces(section, tol)
    if not pieces:
        raise InputError("the plane n.x = %g meets the source in no curve: nothing to offset" % section.level)
    result, critical = offset_pieces(pieces, d, side, join, tol)
    comps = []
    for ch, shapes in zip(result.chains, written_offsets(result.chains, d, tol)):
        comp = {"kind": "closed" if ch.closed else "open", "length": ch.length(),
                "corners": [_point3(placement, c) for c in ch.corners]}
        form = join_forms([s.to_bspline() for s in shapes], closed=ch.closed) if shapes else None
        # the form sampled at --points-tol, or (0, or no form) the trimmed polyline, within tol / 4
        points = sample_form(form, points_tol) if form is not None and points_tol else ch.points()
        if form is not None:
            form["poles"] = from_sketch_coords(placement, form["poles"]).tolist()
            comp["bspline"], comp["check"] = form, offset_check(shapes, tol)
        comp["points"] = from_sketch_coords(placement, points).tolist()
        comps.append(comp)
    return comps, result.messages, _critical_3d(placement, critical)


def _surface_offsets(shape, normal, level, d, tol):
    from freecad_cagd.app.offset_surface_section import offset_surface_section
    sec = offset_surface_section(shape.Faces, normal, level, d, tol)
    comps = [{"kind": c.kind, "points": c.points.tolist(), "length": c.length,
              "corners": [p.tolist() for p in c.corners]} for c in sec.components]
    critical = [{"face": k + 1, "cusp": f} for k, f in enumerate(sec.focal)]
    return comps, sec.messages, critical


def run(args):
    normal = unit_normal(args.normal)
    level = levels(args)
    from freecad_cagd.core.offsets.trim import check_distance
    d = check_distance(finite(args.distance, "--distance"))
    tol = positive(args.tol, "--tol") if args.tol is not None else None
    out = output_path(args.out, ".fcstd", "--out") if args.out else None
    from freecad_cagd.app.section_compute import compute_sections, default_tolerance
    from freecad_cagd.app.sources import load_shape
    shape = load_shape(args.source)
    tol_used = tol if tol is not None else default_tolerance(shape.Faces)
    started = time.perf_counter()
    section = compute_sections(shape, normal, [level], tol=tol)[0]
    plane = {"level": level, "offset": level, "singular_points": []}
    result = {"distance": d, "side": args.side, "join": args.join, "normal": list(normal),
              "tolerance": tol_used, "section": section.to_dict(), "surface": bool(args.surface)}
    if args.surface:
        comps, messages, critical = _surface_offsets(shape, normal, level, d, tol_used)
        result["critical_distances"] = critical
    else:
        comps, messages, critical = _curve_offsets(section, d, args.side, args.join, tol_used,
                                                   points_tolerance(args.points_tol, shape))
        result["critical_distances"] = critical
    plane["components"] = comps
    plane["messages"] = messages
    result["planes"] = [plane]
    result["seconds"] = time.perf_counter() - started
    if out:
        result["out"] = _write_document(out, args, shape, normal, level, d, tol)
    return result


def _write_document(path, args, shape, normal, level, d, tol):
    from freecad_cagd.app.offset_feature import make_offset
    from freecad_cagd.app.offset_surface_section import make_offset_surface_section
    from freecad_cagd.app.ownership import owned_sketches
    from freecad_cagd.app.section_feature import make_section

    def build(doc, src):
        if args.surface:
            feature = make_offset_surface_section(src, normal, level, d, tol=tol, doc=doc)
            names = {"feature": feature.Name}
        else:
            section = make_section(src, normal=normal, levels=[level], tol=tol, doc=doc)
            feature = make_offset(owned_sketches(section)[0], d, side=args.side, join=args.join, tol=tol, doc=doc)
            names = {"section": section.Name, "feature": feature.Name}
        names["sketch"] = owned_sketches(feature)[0].Name
        return names
    return write_document(path, "CAGDOffset", args.source, shape, build)


def summary(result):
    plane = result["planes"][0]
    kinds = [c["kind"] for c in plane["components"]]
    what = "offset-surface section" if result["surface"] else "offset"
    lines = ["%s at d = %.9g (side %s, join %s) of the plane n.x = %.9g: %d curves (%d closed)"
             % (what, result["distance"], result["side"], result["join"], plane["level"],
                len(kinds), kinds.count("closed"))]
    lines += ["  " + m for m in plane["messages"]]
    for c in result["critical_distances"]:
        if "face" in c:
            lines.append("  critical (face %d): cusps from %s" % (c["face"], "none" if c["cusp"] is None
                                                                   else "%.9g" % c["cusp"]))
            continue
        lines.append("  critical (%s): cusps from %s, collisions from %s"
                     % (c["side"], "none" if c["cusp"] is None else "%.9g" % c["cusp"],
                        "none" if c["collision"] is None else "%.9g" % c["collision"]))
    lines.append("%.3f s" % result["seconds"])
    if result.get("out"):
        lines.append("wrote %s" % result["out"]["file"])
    return "\n".join(lines)
