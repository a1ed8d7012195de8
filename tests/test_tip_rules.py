"""Tip rules of the paper scheme (issue 13, item 2): simulate(..., scheme="paper", tip=RULE)."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_kernel_validity import assert_physical, plausible_inputs
from test_kernel_validity import run as run_plausible

import replicate as rp
from replicate.abrasion import PAPER, wear_speed
from replicate.cases import case
from replicate.procedure import LAWS, REASONS, TIP_RULES
from replicate.schemes import paper
from replicate.schemes.paper import JUNCTIONS, MIRROR, ONE_SIDED, REMESH

C3, C5 = case(3), case(5)
TEST_SHOTS = [(C3, 1024.0), (C5, 1162.0)]
BREAKDOWNS = set(REASONS) - {"stopped"}


def run(c, v, tip, nodes=128, dt=None, **kw):
    numerics = rp.Numerics(nodes=nodes, dt=dt)
    return rp.simulate(
        c.projectile,
        c.target,
        v,
        forcing=c.forcing,
        scheme="paper",
        tip=tip,
        numerics=numerics,
        **kw,
    )


def test_rules_and_codes():
    assert TIP_RULES == ("mirror", "one-sided", "remesh")
    assert [TIP_RULES.index(t) for t in TIP_RULES] == [MIRROR, ONE_SIDED, REMESH]


def test_mirror_is_the_default_and_bit_identical():
    c = C3
    default = rp.simulate(
        c.projectile,
        c.target,
        700.0,
        forcing=c.forcing,
        scheme="paper",
        numerics=rp.Numerics(dt=1e-6),
    )
    mirror = run(c, 700.0, "mirror", dt=1e-6)
    assert default.steps == mirror.steps
    assert np.array_equal(default.z, mirror.z) and np.array_equal(default.m, mirror.m)
    assert np.array_equal(default.nose.h, mirror.nose.h)


def test_godunov_has_no_tip_option():
    c = C3
    for tip in TIP_RULES:  # it has no tip node: its slopes are mirror-symmetric about the axis
        with pytest.raises(TypeError, match=r"scheme='godunov' takes no option 'tip'"):
            rp.simulate(c.projectile, c.target, 700.0, forcing=c.forcing, tip=tip)
    with pytest.raises(ValueError, match="tip"):
        rp.simulate(c.projectile, c.target, 700.0, forcing=c.forcing, scheme="paper", tip="sharp")


def test_tip_node_angle_per_rule():
    r = np.array([0.0, 1.0, 2.0, 2.5])
    h = np.array([0.0, 3.0, 6.0, 9.0])
    first = math.atan2(1.0, 3.0)
    assert paper.node_angles(r, h, MIRROR)[0] == pytest.approx(0.0, abs=1e-15)
    assert paper.node_angles(r, h, ONE_SIDED)[0] == pytest.approx(first)
    assert paper.node_angles(r, h, REMESH)[0] == pytest.approx(first)
    # the other nodes do not depend on the rule
    assert np.array_equal(paper.node_angles(r, h, MIRROR)[1:], paper.node_angles(r, h, REMESH)[1:])


def test_tip_recession_is_where_the_moved_first_segment_meets_the_axis():
    theta, sigma, kv_dt, mu = 0.3, 8e8, 2e-12, 0.1
    va = wear_speed(kv_dt, sigma, math.sin(theta), math.cos(theta), mu, PAPER, 1.0)
    # a line at angle theta to the axis moved by va along its normal crosses the axis va/sin further
    got = paper.tip_recession(kv_dt, sigma, math.sin(theta), math.cos(theta), mu, PAPER, 1.0)
    assert got == pytest.approx(va / math.sin(theta), rel=1e-14)
    assert paper.tip_recession(kv_dt, sigma, 0.0, 1.0, mu, PAPER, 1.0) == math.inf


def test_remesh_puts_the_nodes_evenly_on_the_old_polyline():
    rng = np.random.default_rng(1)
    h = np.sort(rng.uniform(0, 1, 12))
    h[0] = 0.0
    r = np.sqrt(h) * 0.5 + rng.uniform(0, 1e-3, 12)
    r[0] = 0.0
    r2, h2 = r.copy(), h.copy()
    paper.remesh(r2, h2, np.empty(12), np.empty(12))
    assert (r2[0], h2[0], r2[-1], h2[-1]) == (r[0], h[0], r[-1], h[-1])
    seg = np.hypot(np.diff(r2), np.diff(h2))
    # nodes on the old polyline: the new chords are no longer than the old arc between them
    assert seg.sum() <= np.hypot(np.diff(r), np.diff(h)).sum() * (1 + 1e-12)
    for rj, hj in zip(r2, h2):  # every new node lies on a segment of the old contour
        k = np.clip(np.searchsorted(h, hj) - 1, 0, 10)
        u = (hj - h[k]) / (h[k + 1] - h[k])
        assert rj == pytest.approx(r[k] + u * (r[k + 1] - r[k]), abs=1e-12)
    arc = np.r_[0, np.cumsum(np.hypot(np.diff(r), np.diff(h)))]
    s_new = np.interp(h2, h, arc)
    assert np.diff(s_new) == pytest.approx(np.full(11, arc[-1] / 11), rel=1e-9)


@pytest.mark.parametrize("tip", TIP_RULES)
@pytest.mark.parametrize("c,velocities", [(C3, (300.0, 800.0, 1024.0)), (C5, (500.0, 1162.0))])
def test_paper_cases_are_valid_or_flagged(c, velocities, tip):
    df = rp.sweep(c.projectile, c.target, velocities, forcing=c.forcing, scheme="paper", tip=tip)
    assert df[["depth_m", "tip_depth_m", "mass_loss"]].notna().all().all()
    for _, row in df.iterrows():
        assert row.valid or row.reason in BREAKDOWNS, row
        if row.valid:
            assert row.reason == "stopped"
            exact = rp.mass_loss_exact(row.striking_velocity_m_s, c.projectile, c.target)
            assert 0 < row.mass_loss < 1.01 * exact
    # at the paper's two test shots every rule stays valid (the measured result, not a filter)
    assert df.valid.all()


@pytest.mark.parametrize("c,v", TEST_SHOTS)
def test_remesh_keeps_nodes_off_the_axis_and_moves_the_tip(c, v):
    mirror, remesh = run(c, v, "mirror"), run(c, v, "remesh")
    # the mirror rule grows a zero-radius needle of nodes on the axis; remesh keeps one tip node
    assert np.count_nonzero(mirror.nose.r[1:] == 0.0) >= 5
    assert np.count_nonzero(remesh.nose.r[1:] == 0.0) == 0
    assert remesh.nose.front == remesh.nose.h[0]  # no needle in front of the material
    seg = np.hypot(np.diff(remesh.nose.r), np.diff(remesh.nose.h))
    assert seg[:-1].min() > 0.5 * seg[:-1].mean()  # evenly spread, up to the last remesh
    assert remesh.tip_recession > mirror.tip_recession


@pytest.mark.parametrize("tip", TIP_RULES)
@pytest.mark.parametrize("c,v", TEST_SHOTS)
def test_refinement_converges(c, v, tip):
    """Nodes 128 -> 256 with dt halved: depth, tip depth, mass loss and tip recession settle.

    Measured (see book/deviations.md): the changes are below 0.2 % in depth and mass loss and
    below 0.4 mm in tip recession for every rule; the test allows about twice that.
    """
    coarse, fine = run(c, v, tip, 128, 2.5e-7), run(c, v, tip, 256, 1.25e-7)
    assert coarse.valid and fine.valid
    assert fine.depth == pytest.approx(coarse.depth, rel=4e-3)
    assert fine.tip_depth == pytest.approx(coarse.tip_depth, rel=4e-3)
    assert fine.mass_loss == pytest.approx(coarse.mass_loss, rel=4e-3)
    assert fine.tip_recession == pytest.approx(coarse.tip_recession, abs=8e-4)


@pytest.mark.parametrize("c,v", TEST_SHOTS)
def test_no_converged_tip_rule_of_the_paper_scheme_removes_a_tenth_of_the_depth(c, v):
    """The paper's small effect survives every tip rule: the tip depth stays within 10 % of the
    rigid depth, while the default (viscosity) scheme removes more than 15 %."""
    rigid = rp.simulate(
        c.projectile, c.target, v, forcing=c.forcing, abrasion=False, scheme="paper"
    ).depth
    for tip in TIP_RULES:
        assert 0.9 * rigid < run(c, v, tip).tip_depth < rigid
    default = rp.simulate(c.projectile, c.target, v, forcing=c.forcing)
    assert default.tip_depth < 0.85 * rigid


# ---------------------------------------------------------------- the property, with every option
@settings(suppress_health_check=[HealthCheck.too_slow])
@given(
    inputs=plausible_inputs(),
    options=st.one_of(
        st.fixed_dictionaries(
            {
                "scheme": st.just("paper"),
                "tip": st.sampled_from(TIP_RULES),
                "junction": st.sampled_from(JUNCTIONS),
                "law": st.sampled_from(LAWS),
                "crater": st.booleans(),
            }
        ),
        st.fixed_dictionaries(
            {"scheme": st.just("godunov"), "law": st.sampled_from(LAWS), "crater": st.booleans()}
        ),
    ),
)
def test_valid_implies_physical_with_every_option(inputs, options):
    """The validity property of tests/test_kernel_validity.py for the tip rules, wear laws and
    the crater: a valid run is physical, an invalid one names its reason, nothing is NaN, and
    the default scheme represents every plausible run."""
    scheme = options.pop("scheme")
    res = run_plausible(inputs, scheme, **options)
    assert np.isfinite(res.depth) and np.isfinite(res.mass_loss) and np.isfinite(res.tip_depth)
    assert res.valid or res.reason != "stopped" or not res.nose.valid
    if scheme == "godunov":
        assert res.valid, res.reason
    if res.valid:
        assert_physical(res)
