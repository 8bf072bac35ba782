"""The "CAGD Offset" feature and ``make_offset``: trimmed d-offsets of planar curves.

``make_offset(source, distance, side="both", join="sharp", tol=None, doc=None)``
offsets a sketch (e.g. a "CAGD Section" sketch) or any object with planar curves:

* the source becomes ``(placement, pieces)`` (``sources.object_source``: its plane
  and its smooth pieces in that plane's coordinates, corners kept);
* ``core.offsets.trim.offset_chains`` gives the trimmed offset and
  ``core.offsets.critical.critical_distances`` the critical distances, stored in
  ``CriticalDistances`` (one line per side) and ``FirstCritical`` (per side, the
  distance where the offset stops being a faithful copy; -1 = never);
* the feature owns its sketch on the same plane (``offset_base.OneSketchFeature``:
  lines, arcs and B-splines within the tolerance, Block constraints); its ``Shape``
  is the same curves in 3D. Changing the source, the distance, the side or the join
  recomputes it (the source is a link). Labels: ``Offset 5 mm both (SOURCE)`` and its
  sketch ``Offset sketch 5 mm both (SOURCE)`` (``labels``).

Progress and cancel (``app.progress``): one unit per chain offset, plus trimming and
critical distances; in the GUI the Qt dialog with Cancel shows it. Cancel raises
``OffsetCancelled`` in ``execute``; ``make_offset`` then removes the feature and its
sketch and re-raises it (in the GUI the recorded transaction aborts), so nothing is
left half-made.

The "CAGD Offset-surface section" lives in ``offset_surface_section``.
"""
import FreeCAD

from freecad_cagd.core.curves.exact_pieces import prebuild
from freecad_cagd.core.curves.offset_curves import offset_check, written_offsets
from freecad_cagd.core.errors import InputError
from freecad_cagd.core.offsets.critical import critical_distances
from freecad_cagd.core.offsets.pieces import chain_pieces, sample_frames
from freecad_cagd.core.offsets.limits import MAX_EXTRA_SAMPLES
from freecad_cagd.core.offsets.raw import JOINS, SIDES
from freecad_cagd.core.offsets.trim import check_distance, offset_chains
from freecad_cagd.core.precision import join_tolerance
from freecad_cagd.core.validate import finite
from freecad_cagd.core.budget import accepts_timeout

from . import chain_sketch, offset_surface_section, sketch_writer
from . import labels
from .feature_proxy import finish, remove_feature
from .offset_base import OffsetCancelled, OneSketchFeature, check_tolerance
from .progress import progress_driver
from .sources import live_object, object_source
from .translate import tip
from .view_hooks import attach_view

# documents saved before the offset-surface section had its own module store its proxy by this path
OffsetSurfaceSectionFeature = offset_surface_section.OffsetSurfaceSectionFeature


def chains_of(pieces, tol):
    """Chains of pieces meeting within ``10 tol`` (closed ones counter-clockwise)."""
    return chain_pieces(pieces, join_tolerance(tol))


def offset_pieces(pieces, distance, side, join, tol, progress=None):
    """(OffsetResult, critical distances) of planar pieces.

    Progress (``app.progress.progress_driver``: ``progress(done, total)`` returning
    False, the GUI's Qt dialog or ``Base.ProgressIndicator``): one unit per chain
    offset, one for the trimming, one for the critical distances; cancel raises
    ``OffsetCancelled``."""
    chains = chains_of(pieces, tol)
    step, stop = progress_driver("CAGD offset", len(chains) + 2, OffsetCancelled, progress,
                                 "offset cancelled by the user: nothing was changed")
    try:
        _presample(chains, distance, tol)
        critical = critical_distances(chains, side, tol)
        result = offset_chains(chains, distance, side, join, tol, progress=lambda done, _total: step(done),
                               critical=critical)
        step(len(chains) + 2)
    finally:
        stop()
    return result, critical


def _presample(chains, distance, tol):
    """Sample every piece at ``distance`` first (``sample_frames``): the source samples the critical
    distances and the limits ask for (d = 0) are then these, one pass instead of two. It stops
    at the first piece that would need more than ``limits.MAX_EXTRA_SAMPLES``: there the
    limits raise the tolerance first (an offset far beyond the model's size). The pieces' frame
    interpolants are built first, all together (``exact_pieces.prebuild``)."""
    prebuild([piece for chain in chains for piece in chain.pieces])
    for chain in chains:
        for piece in chain.pieces:
            if sample_frames(piece, tol, distance, limit=MAX_EXTRA_SAMPLES) is None:
                return


def critical_lines(critical):
    """One readable line per side."""
    def fmt(v):
        return "none" if v is None else "%.9g" % v
    out = []
    for c in critical:
        line = "%s: cusps from d = %s, collisions from d = %s" % (c["side"], fmt(c["cusp"]), fmt(c["collision"]))
        if c["collision_sampled"]:
            line += " (from grid samples, within %.3g)" % c["first_slack"]
        if c["concave_corners"]:
            line += ", %d concave corners (trimmed at any d)" % len(c["concave_corners"])
        out.append(line)
    return out


def check_line(check):
    """The report's line saying how the offset curves were checked (``offset_curves.offset_check``)."""
    return ("curves checked against the true offset C + dN (%d B-splines at every point of the offset "
            "sampler they were fitted to; span chains at %d points per span; largest error %.2g, within %.3g; "
            "lines and arcs within it at their true points; sampled, not certified)"
            % (check["fitted_to_points"], check["points_per_span"], check["max_error"], check["tol"]))


def preview_critical_distances(source, side="both", tol=None):
    """The critical-distance lines of ``source`` (what the task panel shows before OK)."""
    placement, pieces, tol = object_source(source, tol)
    return critical_lines(critical_distances(chains_of(pieces, tol), side, tol))


def preview_offset(source, distance, side="both", join="sharp", tol=None):
    """The trimmed offset of ``source`` as 3-D polylines and points (what the task panel
    draws before OK); nothing is added to the document."""
    d, tol = check_options(distance, side, join, tol)
    placement, pieces, tol = object_source(source, tol)
    result = offset_chains(chains_of(pieces, tol), d, side, join, tol)
    polylines = [sketch_writer.from_sketch_coords(placement, chain.points()) for chain in result.chains]
    points = [sketch_writer.from_sketch_coords(placement, [xy])[0] for _c, _s, xy in result.points]
    return polylines, points


def check_options(distance, side, join, tol):
    """(distance, tol) checked, with ``side`` and ``join`` (``InputError`` for bad ones)."""
    d = check_distance(finite(distance, "the offset distance"))
    if side not in SIDES:
        raise InputError("side must be one of %s, got %r" % (", ".join(SIDES), side))
    if join not in JOINS:
        raise InputError("join must be 'sharp' or 'round', got %r" % (join,))
    return d, check_tolerance(tol)


class OffsetFeature(OneSketchFeature):
    """Proxy of the "CAGD Offset" ``Part::FeaturePython`` (see the module docstring)."""

    KIND = "CAGDOffset"
    PROPERTIES = (
        ("App::PropertyLink", "Source", "Offset", tip("Sketch or planar wire to offset")),
        ("App::PropertyLength", "Distance", "Offset", tip("Offset distance d > 0")),
        ("App::PropertyEnumeration", "Side", "Offset", tip("left, right or both (closed curves: left = inside)")),
        ("App::PropertyEnumeration", "Join", "Offset", tip("Joins at corners of the input: sharp or round")),
        ("App::PropertyLength", "Tolerance", "Offset", tip("Tolerance (0: 1e-7 of the source size)")),
        ("App::PropertyStringList", "CriticalDistances", "Output", tip("Per side: where cusps and collisions begin")),
        ("App::PropertyFloatList", "FirstCritical", "Output",
         tip("Per side (as listed): smallest critical distance in mm, -1 = none")),
        ("App::PropertyStringList", "Report", "Output", tip("Curves, corners and messages")),
    )
    ENUMS = {"Side": list(SIDES), "Join": list(JOINS)}
    READ_ONLY = ("CriticalDistances", "FirstCritical", "Report")

    def execute(self, obj):
        d, tol = check_options(obj.Distance.Value, obj.Side, obj.Join, obj.Tolerance.Value or None)
        placement, pieces, tol = self._source(obj, tol)
        result, critical = self.computing(offset_pieces, pieces, d, obj.Side, obj.Join, tol)
        obj.CriticalDistances = critical_lines(critical)
        obj.FirstCritical = [c["first"] if c["first"] is not None else -1.0 for c in critical]
        per_chain = written_offsets(result.chains, d, tol)
        shapes = [s for chain_shapes in per_chain for s in chain_shapes]
        report = ["d = %.9g, side %s, join %s: %d curves (%d closed), %d corners"
                  % (d, obj.Side, obj.Join, len(result.chains), sum(c.closed for c in result.chains),
                     len(result.corners()))] + [check_line(offset_check(shapes, tol))] + result.messages
        obj.Report = report
        self.write(obj, placement, [], tol,
                   labels.with_source("Offset %s %s" % (labels.length(d), obj.Side), [obj.Source]),
                   [g for chain, chain_shapes in zip(result.chains, per_chain)
                    for g in chain_sketch.meet_ends([chain_sketch.curve_geometry(s) for s in chain_shapes],
                                                    chain.closed, tol)])
        FreeCAD.Console.PrintMessage("CAGD Offset %s:\n  %s\n" % (obj.Label, "\n  ".join(report)))

    def _source(self, obj, tol):
        """``object_source(obj.Source, tol)``; the first recompute after ``make_offset`` takes the
        one ``make_offset`` validated (``validated``: source name, tolerance, result), which is
        still the source's: it was kept only when neither the source nor anything it depends
        on was touched, so the recompute that follows does not change them."""
        validated, self.validated = getattr(self, "validated", None), None
        if validated is not None and obj.Source is not None and validated[:2] == (obj.Source.Name, tol):
            return validated[2]
        return object_source(obj.Source, tol)


@accepts_timeout
def make_offset(source, distance, side="both", join="sharp", tol=None, doc=None):
    """Create a "CAGD Offset" of ``source`` (a sketch or an object with planar curves).

    ``distance`` > 0; ``side`` "left", "right" or "both" (for closed curves left is
    the inside); ``join`` "sharp" or "round" at corners of the input; ``tol`` None =
    1e-7 of the source size. Bad input raises ``InputError`` and leaves the document
    unchanged. Returns the feature (its sketch: ``freecad_cagd.app.owned_sketches(feature)[0]``)."""
    d, tol = check_options(distance, side, join, tol)
    source = live_object(source, doc)
    validated = object_source(source, tol)  # validates: planar, not empty
    doc = doc or source.Document
    obj = doc.addObject("Part::FeaturePython", "CAGDOffset")
    try:
        OffsetFeature(obj)
        if not any("Touched" in o.State for o in [source] + source.OutListRecursive):
            obj.Proxy.validated = (source.Name, tol, validated)
        attach_view(obj, "CAGD_Offset")  # GUI: icon, the sketch as its tree child
        obj.Label = "CAGD Offset"
        obj.Source = source
        obj.Distance = d
        obj.Side = side
        obj.Join = join
        obj.Tolerance = tol or 0.0
    except Exception:
        remove_feature(obj)
        raise
    return finish(obj, "offset")
