"""An SVG picture of plane sections, seen along the common normal.

Points are mapped to the in-plane frame of ``sketch_writer.plane_placement`` (the
same coordinates the sketches use), so the picture shows the sections as they sit
in their sketches, stacked; y grows upwards. Curves are polylines (one colour per
plane, blue to red), isolated points dots, singular points crosses.
"""
import numpy as np

from . import sketch_writer


def _colour(k, n):
    a = k / max(n - 1, 1)
    return "#%02x%02x%02x" % (int(40 + 200 * a), 60, int(230 - 200 * a))


def write_svg(path, sections, width=800, points_tol=None):
    """Write the SVG of ``sections`` (list of PlaneSection) to ``path``; curves drawn through
    their points sampled at ``points_tol`` (``Component.sample``)."""
    items = []
    all_pts = []
    for k, sec in enumerate(sections):
        placement = sketch_writer.plane_placement(sec.normal, sec.level)
        for c in sec.components:
            pts = sketch_writer.to_sketch_coords(placement, c.sample(points_tol))
            items.append((k, c.kind, pts))
            all_pts.append(pts)
        for p in sec.singular_points:
            pts = sketch_writer.to_sketch_coords(placement, [p])
            items.append((k, "singular", pts))
            all_pts.append(pts)
    if all_pts:
        pts = np.vstack(all_pts)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
    else:
        lo, hi = np.zeros(2), np.ones(2)
    span = max(float(np.max(hi - lo)), 1e-12)
    margin = 20.0
    scale = (width - 2 * margin) / span
    height = int((hi[1] - lo[1]) * scale + 2 * margin) + 1

    def xy(p):
        return margin + (p[0] - lo[0]) * scale, height - margin - (p[1] - lo[1]) * scale

    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d">'
           % (width, height, width, height),
           '<rect width="100%" height="100%" fill="white"/>']
    n = len(sections)
    for k, kind, pts in items:
        col = _colour(k, n)
        if kind in ("open", "closed"):
            step = max(1, len(pts) // 2000)
            sel = np.vstack([pts[::step], pts[-1:]])
            coords = " ".join("%.2f,%.2f" % xy(p) for p in sel)
            out.append('<polyline fill="none" stroke="%s" stroke-width="1.2" points="%s"/>' % (col, coords))
        elif kind == "point":
            x, y = xy(pts[0])
            out.append('<circle cx="%.2f" cy="%.2f" r="3" fill="%s"/>' % (x, y, col))
        else:
            x, y = xy(pts[0])
            out.append('<path d="M%.2f %.2fl8 8m0 -8l-8 8" stroke="red" stroke-width="1.5" transform="translate(-4 -4)"/>'
                       % (x, y))
    out.append("</svg>")
    with open(path, "w") as fh:
        fh.write("\n".join(out) + "\n")
    return path
