"""Admissibility of the sharp tip (Oleinik), wear laws and nose factors (issue 13 item 1)."""

import numpy as np
import pytest
from analysis import admissibility as ad
from hypothesis import given, settings
from hypothesis import strategies as st

import replicate as rp
from replicate.cases import case

C3, C5 = case(3), case(5)


def test_tip_slope_is_cot_of_the_tip_angle():
    p = C3.projectile
    assert ad.tip_slope(p) == pytest.approx((p.ogive_radius - p.radius) / p.nose_length)
    assert ad.tip_slope(rp.Projectile(**{**p.__dict__, "tip_radius": 1e-3})) == pytest.approx(
        0.0, abs=1e-15
    )


@pytest.mark.parametrize("c", [C3, C5])
def test_frictionless_paper_law_opens_the_tip_into_a_fan(c):
    """g falls with the slope, so the speeds diverge and Oleinik's condition fails."""
    t = ad.tip_admissibility(c.projectile, c.target, c.forcing, [200.0, 600.0, 1000.0])
    assert (t["speed_left_m_s"] < 0).all() and (t["speed_right_m_s"] > 0).all()
    assert t["expansion"].all() and not t["sharp_admissible"].any()
    assert (t["oleinik_margin"] > 0.1).all() and (t["entropy_tip_slope"] == 0.0).all()
    # a face normal to the axis recedes faster than the flank: H(0) > H(s0)
    assert (t["tip_rate_m_s"] > t["flank_rate_m_s"]).all()
    # the margin is H(0)/H(s0) - 1 exactly here, since H is largest at s = 0
    assert np.allclose(t["oleinik_margin"], t["tip_rate_m_s"] / t["flank_rate_m_s"] - 1, rtol=1e-12)


def test_characteristic_speed_is_the_derivative_of_the_hamiltonian():
    c, v = C3, 800.0
    s0 = ad.tip_slope(c.projectile)
    t = ad.tip_admissibility(c.projectile, c.target, c.forcing, [v]).iloc[0]
    left, right = t["speed_left_m_s"], t["speed_right_m_s"]
    # H = k V^(2q-1) (A + C V^2 / (1 + s^2)) with B = 0: dH/ds in closed form
    k = rp.abrasion_coefficient(c.projectile, c.target)
    dh = k * v ** (2 * 0.805 - 1) * c.forcing.C * v**2 * (-2 * s0) / (1 + s0**2) ** 2
    assert left == pytest.approx(dh, rel=1e-6) and right == pytest.approx(-dh, rel=1e-6)


@settings(max_examples=20, deadline=None)
@given(v=st.floats(200.0, 1000.0), extra=st.floats(0.02, 1.0))
def test_friction_threshold_separates_admissible_from_not(v, extra):
    c = C3
    s0 = ad.tip_slope(c.projectile)
    mu = ad.friction_threshold(s0, v, c.forcing)
    assert 0 < mu < np.inf

    def margin(friction):
        return ad.tip_admissibility(c.projectile, c.target, c.forcing, [v], friction=friction)[
            "oleinik_margin"
        ].iloc[0]

    assert margin(mu * (1 + extra)) <= 0.0 < margin(mu * (1 - extra) if extra < 1 else 0.0)


def test_friction_threshold_grows_with_velocity():
    s0 = ad.tip_slope(C3.projectile)
    mus = [ad.friction_threshold(s0, v, C3.forcing) for v in (200.0, 600.0, 1000.0)]
    assert mus[0] < 0.1 < mus[1] < mus[2]


@pytest.mark.parametrize("c", [C3, C5])
def test_sliding_law_keeps_the_tip_and_eq7_blunts_it(c):
    t = ad.wear_laws(c.projectile, c.target, c.forcing, [200.0, 600.0, 1000.0]).set_index("law")
    assert not t.loc["paper", "increasing"].any() and not t.loc["paper", "sharp_admissible"].any()
    assert t.loc["sliding", "increasing"].all() and t.loc["sliding", "sharp_admissible"].all()
    assert (t.loc["sliding", "face_rate_ratio"] == 0.0).all()  # a flat face does not slide
    assert (t.loc["paper", "face_rate_ratio"] > 1.0).all()


@pytest.mark.parametrize("v", [300.0, 1000.0])
def test_sliding_law_gives_eq4_rate_on_the_intact_nose(v):
    c = C3
    r = np.linspace(0.0, c.projectile.radius, 8193)
    s = np.abs(np.gradient(c.projectile.nose_height(r), r))
    rates = [
        np.trapezoid(r * ad.hamiltonian(s, v, c.projectile, c.target, c.forcing, law=law), r)
        for law in ad.LAWS
    ]
    assert rates[1] == pytest.approx(rates[0], rel=1e-3)


def test_effective_nose_factor_of_simple_shapes():
    p = C3.projectile
    h = np.linspace(0.0, p.nose_length, 20001)
    assert ad.effective_nose_factor(p.nose_radius(h), h, p.radius) == pytest.approx(
        (8 * 3 - 1) / (24 * 9), rel=1e-6
    )
    assert ad.effective_nose_factor([0.0, 1.0], [0.0, 0.0], 1.0) == 1.0  # a flat face
    # a cone of half-angle theta: N* = sin^2(theta)
    theta = 0.4
    assert ad.effective_nose_factor([0.0, np.sin(theta)], [0.0, np.cos(theta)], np.sin(theta)) == (
        pytest.approx(np.sin(theta) ** 2)
    )
    # a needle on the axis adds nothing
    assert ad.effective_nose_factor([0, 0, 1.0], [0, 5.0, 5.0], 1.0) == 1.0
    with pytest.raises(ValueError, match="same length"):
        ad.effective_nose_factor([0.0, 1.0], [0.0], 1.0)
    with pytest.raises(ValueError, match="radius must be"):
        ad.effective_nose_factor([0.0, 1.0], [0.0, 1.0], -1.0)


@pytest.mark.parametrize(
    ("scheme", "options"),
    [("godunov", {}), ("paper", {}), ("paper", {"junction": "pinned"})],
    ids=["godunov", "paper", "paper-pinned"],
)
def test_nose_factor_of_the_schemes(scheme, options):
    c = C3
    rigid = rp.simulate(
        c.projectile, c.target, 1000.0, forcing=c.forcing, abrasion=False, scheme=scheme, **options
    )
    assert ad.scheme_nose_factor(rigid) == pytest.approx(c.projectile.nose_factor, rel=2e-3)
    assert ad.mean_nose_factor(rigid) == pytest.approx(c.projectile.nose_factor, rel=2e-3)
    worn = rp.simulate(c.projectile, c.target, 1000.0, forcing=c.forcing, scheme=scheme, **options)
    if worn.inputs.get("junction") == "printed":
        # the printed junction moves in: its static load A pi r_J(t)^2 is not recorded
        assert worn.nose.r[-1] < c.projectile.radius
        with pytest.raises(ValueError, match="junction 'printed'"):
            ad.nose_factor_history(worn)
        assert np.isnan(ad.mean_nose_factor(worn))
        return
    hist = ad.nose_factor_history(worn)
    # the deceleration's N at the last moving instant is the scheme's own N of the final nose
    assert hist["nose_factor"].iloc[-1] == pytest.approx(ad.scheme_nose_factor(worn), rel=1e-4)
    assert ad.mean_nose_factor(worn) > c.projectile.nose_factor
    with pytest.raises(ValueError, match="frictionless"):
        ad.scheme_nose_factor(rp.simulate(c.projectile, c.target, 500.0, friction=0.1))


def test_bad_law_is_refused():
    with pytest.raises(ValueError, match="law must be one of"):
        ad.hamiltonian(1.0, 500.0, C3.projectile, C3.target, C3.forcing, law="archard")
