"""Written forms of chains (core.curves.compact) against closed forms of the true curves."""
import numpy as np

from freecad_cagd.core.curves import compact
from freecad_cagd.core.curves.assemble import concatenate
from freecad_cagd.core.curves.build import CHAIN_SHARE, build_chains
from freecad_cagd.core.curves.chain import SpanChain
from test_curves_core import arc_nodes, kernel_points, paraboloid_carrier


def _dense(spline, k=4001):
    return kernel_points(spline, np.linspace(spline["knots"][0], spline["knots"][-1], k))


def test_circle_arc_form_is_a_few_pole_quintic_within_tol_of_the_true_circle():
    tol = 1e-7
    chain = build_chains(paraboloid_carrier([0.64]), [arc_nodes(0.8, 9, 0.1, 2.9)], CHAIN_SHARE * tol)[0]
    own = len(chain.to_bspline()["poles"])
    form = compact.compact_forms([chain], CHAIN_SHARE * tol)[0]
    spline = form.to_bspline()
    assert spline["degree"] == compact.DEGREE and len(spline["poles"]) < own / 2, (len(spline["poles"]), own)
    deviation = np.abs(np.linalg.norm(_dense(spline, 20001), axis=1) - 0.8).max()
    # within tol of the true circle x^2 + y^2 = 0.8^2 everywhere, not only at the samples
    assert deviation <= tol
    assert np.allclose(spline["poles"][0], chain.start, atol=0) and np.allclose(spline["poles"][-1], chain.end, atol=0)
    # the sampled error it reports is the true one (the samples do not miss the largest deviation)
    assert abs(deviation - form.error) <= 0.05 * deviation


def test_circle_across_five_pieces_is_one_form_over_the_joints():
    """Five pieces of one circle (five curves of the carrier: joints between them), joined:
    one form with far fewer poles than the joined chain, within tol of the true circle."""
    tol = 1e-7
    edges = np.linspace(0.1, 2.9, 6)
    pieces = build_chains(paraboloid_carrier([0.64] * 5), [arc_nodes(0.8, 4, a, b) for a, b in zip(edges, edges[1:])],
                          CHAIN_SHARE * tol)
    chain = concatenate(pieces)
    assert len(set(chain.curve_ids.tolist())) == 5
    own = len(chain.to_bspline()["poles"])
    form = compact.compact_forms([chain], CHAIN_SHARE * tol)[0]
    spline = form.to_bspline()
    assert len(spline["poles"]) <= own / 2, (len(spline["poles"]), own)
    assert np.abs(np.linalg.norm(_dense(spline), axis=1) - 0.8).max() <= tol


def test_circle_is_written_as_its_arc_and_a_chain_without_carrier_as_itself():
    tol = 1e-7
    chain = build_chains(paraboloid_carrier([0.64]), [arc_nodes(0.8, 9, 0.1, 2.9)], CHAIN_SHARE * tol)[0]
    arc = compact.written_forms([chain], tol)[0]
    assert arc.kind == "arc" and abs(arc.radius - 0.8) <= 1e-9
    # no carrier to read true points from: nothing is fitted, the chain is kept
    bare = SpanChain(chain.cp, chain.breaks)
    assert compact.compact_forms([bare], CHAIN_SHARE * tol) == [None]
