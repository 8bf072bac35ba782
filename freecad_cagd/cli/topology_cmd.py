"""``topology --poly EXPR [--box XMIN XMAX YMIN YMAX] [--tol T]``: the exact topology of
the real curve EXPR(x, y) = 0 (core/topology, section 4 of the notes).

JSON (DESIGN.md): components, isolated_points, singular_points [{point, branches}],
vertices, edges; with ``--tol`` each edge also carries its traced ``points``.
"""
import math
import time

from freecad_cagd.core.errors import InputError

from .common import positive

HELP = "exact topology (graph, singular and isolated points) of a plane curve f(x, y) = 0"


def add_arguments(parser):
    parser.add_argument("--poly", required=True, help="polynomial in x and y, e.g. 'y^2 - x^3'")
    parser.add_argument("--box", nargs=4, metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
                        help="restrict to this box; inf allowed, and -inf written 'ninf' (or ' -inf',"
                             " which argparse does not mistake for an option); default: the whole plane")
    parser.add_argument("--tol", help="also trace every edge within this tolerance")


def _box(values):
    if values is None:
        return None
    out = []
    for v in values:
        v = v.strip()
        if v.lower() in ("ninf", "minf", "-infinity"):
            v = "-inf"
        try:
            x = float(v)
        except ValueError:
            raise InputError("--box values must be numbers, got %r" % v)
        if math.isnan(x):
            raise InputError("--box values must be numbers, got %r" % v)
        out.append(x)
    return tuple(out)


def run(args):
    from freecad_cagd.core.topology import analyze
    start = time.perf_counter()
    topo = analyze(args.poly, _box(args.box))
    result = topo.to_dict()
    if args.tol is not None:
        tol = positive(args.tol, "--tol")
        for edge_id, points in topo.trace(tol):
            result["edges"][edge_id]["points"] = points.tolist()
    result["seconds"] = time.perf_counter() - start
    return result


def summary(result):
    lines = ["components: %d" % result["components"]]
    for p in result["singular_points"]:
        lines.append("singular point (%.12g, %.12g): %d half-branches"
                     % (p["point"][0], p["point"][1], p["branches"]))
    for p in result["isolated_points"]:
        lines.append("isolated point (%.12g, %.12g)" % tuple(p))
    lines.append("%d vertices, %d edges" % (len(result["vertices"]), len(result["edges"])))
    for m in result.get("messages", []):
        lines.append("note: " + m)
    return "\n".join(lines)
