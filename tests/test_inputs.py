"""Input guards (issue 11, item 4): unit slips and absurd values are refused with a message that
names the parameter, the value, the range and the likely slip; wrong types are TypeErrors."""

import math
import re

import pytest

import replicate as rp
from replicate.cases import case

C3 = case(3)
P, T, F = C3.projectile, C3.target, C3.forcing


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"density": 2300.0, "strength": 63.0},
            "strength 63 Pa: values are in Pa, allowed 1e+06 to 1e+09 Pa; did you mean 63e6 (MPa)?",
        ),
        ({"density": 2300.0, "strength": 5e5}, "strength 500000 Pa: values are in Pa, allowed"),
        ({"density": 2300.0, "strength": 2e9}, "strength 2e+09 Pa: values are in Pa, allowed"),
        (
            {"density": 2.3, "strength": 63e6},
            (
                "density 2.3 kg/m^3: values are in kg/m^3, allowed 500 to 30000 kg/m^3; "
                "did you mean 2.3e3 (g/cm^3)?"
            ),
        ),
        (
            {"density": 40_000.0, "strength": 63e6},
            "density 40000 kg/m^3: values are in kg/m^3, allowed",
        ),
    ],
)
def test_target_unit_slips(kwargs, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        rp.Target(**kwargs)


def test_target_ranges_are_inclusive():
    assert rp.Target(density=500.0, strength=1e6).strength == 1e6
    assert rp.Target(density=30_000.0, strength=1e9).density == 30_000.0


@pytest.mark.parametrize(
    "call",
    [
        lambda v: rp.simulate(P, T, v),
        lambda v: rp.sweep(P, T, [800.0, v]),
        lambda v: rp.mass_loss_eq1(v, 0.13e-6),
        lambda v: rp.mass_loss_eq2(v, P, T),
        lambda v: rp.mass_loss_exact(v, P, T),
        lambda v: rp.rigid_depth(P, F, v),
        lambda v: rp.rigid_duration(P, F, v),
        lambda v: rp.forrestal_depth(P, T, v),
        lambda v: rp.abrasion_velocity(v, 5e8, 0.3, P, T),
    ],
)
def test_velocities_above_5_km_s_are_refused_everywhere(call):
    with pytest.raises(ValueError, match="5000 m/s"):
        call(5001.0)
    call(5000.0)  # the bound itself is accepted


def test_a_velocity_in_mm_per_s_is_named():
    with pytest.raises(ValueError, match="got 800000; did you mean 800"):
        rp.simulate(P, T, 800_000.0)


def test_simulate_takes_one_velocity():
    with pytest.raises(ValueError, match="use sweep for many"):
        rp.simulate(P, T, [800.0, 900.0])


@pytest.mark.parametrize(
    "call",
    [
        lambda: rp.simulate(P, T, 800.0, friction=1.5),
        lambda: rp.sweep(P, T, [800.0], friction=2.0),
        lambda: rp.abrasion_velocity(800.0, 5e8, 0.3, P, T, friction=1.01),
    ],
)
def test_friction_above_1_is_refused(call):
    with pytest.raises(ValueError, match="friction must be a finite number >= 0 and <= 1"):
        call()


def test_forcing_unit_slips_and_overflow():
    with pytest.raises(
        ValueError, match=r"A 540 Pa: values are in Pa, .* did you mean 540e6 \(MPa\)"
    ):
        rp.Forcing(A=540.0)
    with pytest.raises(ValueError, match="stress of .* Pa at 5000 m/s"):
        rp.Forcing(A=5e8, C=2.3e9)
    with pytest.raises(ValueError, match="stress of"):
        rp.Forcing(A=5e8, B=1e300)
    assert rp.Forcing(A=5e8, B=1e5, C=2300.0).C == 2300.0


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: rp.simulate(None, T, 800.0), "projectile"),
        (lambda: rp.simulate(P, "concrete", 800.0), "target"),
        (lambda: rp.simulate(P, T, 800.0, forcing=5e8), "forcing"),
        (lambda: rp.simulate(P, T, 800.0, numerics="fine"), "numerics"),
        (lambda: rp.sweep(P, None, [800.0]), "target"),
        (lambda: rp.mass_loss_eq2(800.0, None, T), "projectile"),
        (lambda: rp.mass_loss_eq2(800.0, P, None), "target"),
        (lambda: rp.mass_loss_exact(800.0, P, object()), "target"),
        (lambda: rp.abrasion_coefficient(P, None), "target"),
        (lambda: rp.abrasion_velocity(800.0, 5e8, 0.3, None, T), "projectile"),
        (lambda: rp.forrestal_depth("x", T, 800.0), "projectile"),
        (lambda: rp.forrestal_depth(P, T, 800.0, forcing="A"), "forcing"),
        (lambda: rp.rigid_depth(P, None, 800.0), "forcing"),
        (lambda: rp.rigid_duration(None, F, 800.0), "projectile"),
        (lambda: rp.Forcing.forrestal(None), "target"),
        (lambda: rp.simulate(P, T, "fast"), "velocity"),
        (lambda: rp.sweep(P, T, None), "velocities"),
    ],
)
def test_wrong_types_are_type_errors_naming_the_parameter(call, name):
    with pytest.raises(TypeError, match=f"^{name} must be"):
        call()


def test_eq1_and_eq2_exceed_1_where_their_docstrings_say():
    """Eq. (1) reaches 1 at sqrt(2 / c0) (3.92 and 5.46 km/s for the paper's c0), Eq. (2) at
    sqrt(p^(-1/q) 2 Y_p / (Moh rho_t)) (5.55 and 8.44 km/s for cases 3 and 5)."""
    for c0, km_s in ((0.13e-6, 3.92), (0.067e-6, 5.46)):
        v = math.sqrt(2 / c0)
        assert round(v / 1e3, 2) == km_s
        if v < 5000.0:
            assert rp.mass_loss_eq1(v * 0.999, c0) < 1 < rp.mass_loss_eq1(v * 1.001, c0)
    for n, km_s in ((3, 5.55), (5, 8.44)):
        c = case(n)
        x = 0.0162 ** (-1 / 0.805) * 2 * c.projectile.yield_strength
        v = math.sqrt(x / (c.target.mohs * c.target.density))
        assert math.floor(v / 10) / 100 == km_s
        assert rp.mass_loss_eq2(5000.0, c.projectile, c.target) < 1  # refused beyond 5 km/s


# ---------------------------------------------------------------- issue 21: the last silent inputs
@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: rp.simulate(P, T, True), "velocity"),
        (lambda: rp.simulate(P, T, b"800"), "velocity"),
        (lambda: rp.simulate(P, T, 800j), "velocity"),
        (lambda: rp.sweep(P, T, ["800"]), "velocities"),
        (lambda: rp.sweep(P, T, [True, 800.0]), "velocities"),
        (lambda: rp.sweep(P, T, {800.0}), "velocities"),
        (lambda: rp.sweep(P, T, {"v": 800.0}), "velocities"),
        (lambda: rp.sweep(P, T, [[800.0], [800.0, 900.0]]), "velocities"),
        (lambda: rp.mass_loss_eq1(b"800", 0.13e-6), "velocity"),
        (lambda: rp.rigid_depth(P, F, True), "velocity"),
        (lambda: rp.abrasion_velocity(800.0, "5e8", 0.3, P, T), "sigma_n"),
        (lambda: rp.abrasion_velocity(800.0, 5e8, None, P, T), "theta"),
        (lambda: rp.Numerics(nodes=64.0), "nodes"),
        (lambda: rp.simulate(P, T, 800.0, scheme=None), "scheme"),
        (lambda: rp.simulate(P, T, 800.0, scheme="paper", tip=None), "tip"),
        (lambda: rp.simulate(P, T, 800.0, law=None), "law"),
        (lambda: case("3"), "case"),
        (lambda: case([3]), "case"),
        (lambda: case(True), "case"),
    ],
)
def test_booleans_bytes_and_strings_are_no_numbers(call, name):
    with pytest.raises(TypeError, match=f"^{name} must be"):
        call()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"p": 1e308}, r"^p must be a finite number > 0 and <= 100, got 1e\+308$"),
        ({"q": 100.0}, r"^q must be a finite number > 0 and <= 2, got 100$"),
    ],
)
def test_p_and_q_out_of_their_range_are_refused(kwargs, message):
    """They filled the run with NaN, reported as 'time limit'."""
    for call in (
        lambda: rp.simulate(P, T, 800.0, forcing=F, **kwargs),
        lambda: rp.mass_loss_eq2(800.0, P, T, **kwargs),
        lambda: rp.abrasion_coefficient(P, T, **kwargs),
    ):
        with pytest.raises(ValueError, match=message):
            call()


def test_p_and_q_at_their_bounds_give_finite_runs():
    for kw in ({"p": 100.0}, {"q": 2.0}):
        for scheme in ("paper", "godunov"):
            res = rp.simulate(P, T, 5000.0, forcing=F, scheme=scheme, **kw)
            assert math.isfinite(res.depth) and math.isfinite(res.mass_loss), (kw, scheme)


@pytest.mark.parametrize(
    ("sigma_n", "theta", "message"),
    [
        (math.nan, 0.3, r"^sigma_n must be finite numbers >= 0 and <= 1e\+14 Pa, got nan$"),
        (-5e8, 0.3, r"^sigma_n must be finite numbers >= 0 .*, got -5e\+08$"),
        (5e8, math.nan, r"^theta must be finite numbers >= 0 and <= 1.5708 rad, got nan$"),
        (5e8, [0.3, 2.0], r"^theta must be .*, got 2$"),
    ],
)
def test_abrasion_velocity_refuses_nan_and_tension(sigma_n, theta, message):
    with pytest.raises(ValueError, match=message):
        rp.abrasion_velocity(800.0, sigma_n, theta, P, T)


def test_forrestal_s_names_a_strength_in_mpa():
    with pytest.raises(
        ValueError, match=r"^strength 63 Pa: values are in Pa, .* did you mean 63e6 \(MPa\)\?$"
    ):
        rp.forrestal_s(63)
    assert rp.forrestal_s(63e6) == pytest.approx(82.6 * 63**-0.544)


@pytest.mark.parametrize("data_dir", [123, 3.5])
def test_case_data_dir_of_the_wrong_type(data_dir):
    with pytest.raises(TypeError, match="^data_dir must be a folder path"):
        case(3, data_dir)
