"""The projectile's geometry: the sharp and the rounded (blunted) ogive, and its input checks."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

import replicate as rp
from replicate.schemes import godunov as hj
from replicate.schemes import paper as lg

P = {
    "mass": 0.478,
    "diameter": 0.0203,
    "crh": 3.0,
    "length": 0.203,
    "density": 7810.0,
    "yield_strength": 1481e6,
}
SHARP = rp.Projectile(**P)


def rounded(b, **kw):
    return rp.Projectile(**{**P, **kw}, tip_radius=b)


@settings(max_examples=30, deadline=None)
@given(crh=st.floats(0.6, 8.0), fraction=st.floats(0.005, 0.9))
def test_rounded_tip_is_tangent_to_the_ogive(crh, fraction):
    p = rounded(fraction * 0.5 * P["diameter"], crh=crh, length=1.0)
    b, (h_c, r_t, h_t) = p.tip_radius, p.cap
    s, a = p.ogive_radius, p.radius
    # the tangent point lies on the cap and on the ogive, and the two centres are s - b apart
    assert math.hypot(r_t, h_t - h_c) == pytest.approx(b, rel=1e-9)
    assert math.hypot(r_t + s - a, h_t - p.sharp_nose_length) == pytest.approx(s, rel=1e-9)
    assert math.hypot(s - a, p.sharp_nose_length - h_c) == pytest.approx(s - b, rel=1e-9)
    # so the profile and its slope are continuous there: one-sided slopes of r(h) agree
    x = h_t - p.tip_offset
    eps = 1e-5 * b  # well below the radius of curvature of the cap
    r_x = float(p.nose_radius(x))
    left = (r_x - float(p.nose_radius(x - eps))) / eps
    right = (float(p.nose_radius(x + eps)) - r_x) / eps
    assert right == pytest.approx(left, rel=1e-3)
    assert r_x == pytest.approx(r_t, rel=1e-9)
    # tip at h = 0 on the axis, junction at (a, nose length); nose_height inverts nose_radius
    assert p.nose_radius(0.0) == 0.0 and p.nose_height(0.0) == pytest.approx(0.0, abs=1e-15)
    assert p.nose_radius(p.nose_length) == pytest.approx(a)
    assert p.nose_height(a) == pytest.approx(p.nose_length)
    h = np.linspace(0.0, p.nose_length, 301)
    assert np.allclose(p.nose_height(p.nose_radius(h)), h, atol=1e-9 * p.nose_length + 1e-12)
    assert p.nose_length < p.sharp_nose_length and p.tip_angle == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("b", [1e-4, 1e-3, 2e-3, 8e-3])
def test_rounded_volume_and_nose_factor_are_the_integrals_of_the_profile(b):
    p = rounded(b)
    knee = p.cap[2] - p.tip_offset
    volume = sum(
        integrate.quad(lambda x: math.pi * float(p.nose_radius(x)) ** 2, lo, hi, limit=200)[0]
        for lo, hi in ((0.0, knee), (knee, p.nose_length))
    )
    assert p.nose_volume == pytest.approx(volume, rel=1e-10)
    r = np.linspace(0.0, p.radius, 200001)
    slope = np.gradient(p.nose_height(r), r)
    n = integrate.trapezoid(2 * r / (1 + slope**2), r) / p.radius**2
    assert p.nose_factor == pytest.approx(n, rel=1e-6)
    assert p.nose_factor > SHARP.nose_factor  # a blunter nose resists more


def test_zero_tip_radius_is_the_sharp_ogive():
    p = rp.Projectile(**P, tip_radius=0.0)
    assert p == SHARP and p.tip_offset == 0.0 and p.nose_length == SHARP.sharp_nose_length
    assert p.nose_factor == (8 * 3.0 - 1) / (24 * 9.0)
    # a vanishing rounding converges to the sharp nose
    tiny = rounded(1e-9)
    assert tiny.nose_volume == pytest.approx(SHARP.nose_volume, rel=1e-9)
    assert tiny.nose_factor == pytest.approx(SHARP.nose_factor, rel=1e-6)


def test_both_schemes_start_from_the_rounded_nose():
    p = rounded(2e-3)
    grid = hj.RadialGrid(p, 256)
    assert np.array_equal(grid.f0, p.nose_height(grid.r)) and grid.f0[0] == pytest.approx(0.0)
    # near the axis the cap is flat-ish: slope r / sqrt(b^2 - r^2), not the ogive's cot(theta0)
    assert grid.f0[1] / grid.dr < 0.1 < SHARP.nose_height(grid.dr) / grid.dr
    contour = lg.Contour(p, 512)
    assert contour.h[-1] == pytest.approx(p.nose_length)
    assert np.allclose(contour.r, p.nose_radius(contour.h), atol=1e-12)
    assert lg.frustum_volume(contour.r, contour.h) == pytest.approx(p.nose_volume, rel=1e-4)
    target = rp.Target(density=2300.0, strength=63e6, mohs=7.0)
    res = rp.simulate(p, target, 800.0, numerics=rp.Numerics(nodes=64))
    assert res.valid and res.nose_initial.h[0] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize(
    "field,value,words",
    [
        (
            "yield_strength",
            1481.0,
            r"yield_strength 1481 Pa: values are in Pa.*did you mean 1481e6 \(MPa\)\?",
        ),
        ("yield_strength", 1.481, r"did you mean 1.481e9 \(GPa\)"),
        ("yield_strength", 1e12, "allowed 5e\\+07 to 2e\\+10 Pa"),
        ("density", 7.81, r"density 7.81 kg/m\^3.*did you mean 7.81e3 \(g/cm\^3\)"),
        ("density", 1e5, "allowed 500 to 30000 kg/m"),
        ("diameter", 20.3, r"diameter 20.3 m.*did you mean 20.3e-3 \(mm\)"),
        ("diameter", 0.0, "diameter must be"),
        ("mass", -1.0, "mass must be"),
        ("length", -0.2, "length must be"),
        ("crh", 0.3, "crh must be"),
        ("length", 0.02, "nose length"),
        ("tip_radius", -1e-3, "tip_radius must be"),
        ("tip_radius", 0.02, "below the shank radius"),
    ],
)
def test_bad_projectile_names_parameter_value_range_and_unit(field, value, words):
    with pytest.raises(ValueError, match=words):
        rp.Projectile(**{**P, field: value})


@pytest.mark.parametrize("field", ["mass", "diameter", "crh", "tip_radius", "yield_strength"])
@pytest.mark.parametrize("value", ["1", None, [1.0], True])
def test_wrong_types_are_type_errors(field, value):
    with pytest.raises(TypeError, match=field):
        rp.Projectile(**{**P, field: value})


# ---------------------------------------------------------------- issue 21: no silent wrong value
def test_crh_half_with_a_tip_radius_is_refused():
    """A hemisphere is round already: the tip radius was ignored and the nose mass was NaN
    (arcsin of an argument just above 1), so a 1 mg projectile passed as valid."""
    kw = {"diameter": 0.0484, "length": 0.1, "density": 7800, "yield_strength": 1e9}
    with pytest.raises(ValueError, match=r"^tip_radius must be 0 for crh 0.5"):
        rp.Projectile(mass=1e-6, crh=0.5, tip_radius=0.0121, **kw)
    # just above 0.5 the rounding is real but tiny: the nose mass is finite and checked
    with pytest.raises(ValueError, match=r"^mass must exceed the mass of the solid nose, 0.23"):
        rp.Projectile(mass=1e-6, crh=0.5000001, tip_radius=0.0121, **kw)
    near = rp.Projectile(mass=1.0, crh=0.5000001, tip_radius=0.0121, **kw)
    hemisphere = rp.Projectile(mass=1.0, crh=0.5, **kw)
    assert near.nose_volume == pytest.approx(hemisphere.nose_volume, rel=1e-5)


@pytest.mark.parametrize(
    ("field", "value", "words"),
    [
        ("mass", 478.0, r"^mass 478 kg: values are in kg, .*; did you mean 478e-3 \(g\)\?$"),
        ("length", 203.0, r"^length 203 m: values are in m, .*; did you mean 203e-3 \(mm\)\?$"),
        ("crh", 1e7, r"^crh must be a finite number >= 0.5 and <= 100, got 1e\+07$"),
        ("crh", 101.0, r"^crh must be a finite number >= 0.5 and <= 100"),
    ],
)
def test_unit_slips_and_unbounded_crh_are_refused(field, value, words):
    with pytest.raises(ValueError, match=words):
        rp.Projectile(**{**P, field: value})


def test_bounds_leave_room_for_real_projectiles():
    """The largest accepted CRH keeps the nose volume's closed form accurate (its cancellation
    cost 17 % at CRH 1e7); a hollow or a dense projectile is far from the mass bound."""
    p = rp.Projectile(**{**P, "crh": rp.geometry.CRH_MAX, "length": 2.0})
    volume, _ = integrate.quad(lambda h: math.pi * float(p.nose_radius(h)) ** 2, 0, p.nose_length)
    assert p.nose_volume == pytest.approx(volume, rel=1e-9)
    assert rp.Projectile(**{**P, "mass": 0.478 * 3}).mass == 0.478 * 3  # a tungsten-like fill
    assert rp.Projectile(**{**P, "length": 0.0203 * 40}).length == pytest.approx(0.812)


@pytest.mark.parametrize("value", [b"0.478", np.bool_(True)])
def test_bytes_and_numpy_booleans_are_type_errors(value):
    with pytest.raises(TypeError, match="^mass must be"):
        rp.Projectile(**{**P, "mass": value})
