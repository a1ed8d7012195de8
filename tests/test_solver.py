"""The solver against the paper's equations and exact results (issue 3)."""

import math

import numpy as np
import pytest
from scipy import integrate

import replicate as rp
from replicate.abrasion import PAPER
from replicate.cases import case
from replicate.procedure import DEFAULT_DT
from replicate.schemes import godunov as hj
from replicate.schemes import paper as lg

C3, C5 = case(3), case(5)
CASES = [C3, C5]
V_RANGE = np.linspace(200.0, 1500.0, 7)


# ---------------------------------------------------------------- geometry, forcing, laws
def test_nose_geometry_matches_the_tangent_ogive():
    p = C3.projectile
    assert p.nose_length == pytest.approx(0.01015 * math.sqrt(11))
    assert p.nose_radius(0.0) == pytest.approx(0.0, abs=1e-15)
    assert p.nose_radius(p.nose_length) == pytest.approx(p.radius)
    h = np.linspace(0, p.nose_length, 50)
    assert np.allclose(p.nose_height(p.nose_radius(h)), h, atol=1e-12)
    volume, _ = integrate.quad(lambda x: math.pi * float(p.nose_radius(x)) ** 2, 0, p.nose_length)
    assert p.nose_volume == pytest.approx(volume, rel=1e-10)


def test_nose_factor_is_the_integral_of_sin2_over_the_nose():
    for crh in (0.5, 1.5, 3.0, 6.0):
        p = rp.Projectile(
            mass=1.0, diameter=0.02, crh=crh, length=0.2, density=7800, yield_strength=1e9
        )
        r = np.linspace(0, p.radius, 20001)
        slope = np.gradient(p.nose_height(r), r)
        integrand = 2 * r / (1 + slope**2)
        assert integrate.trapezoid(integrand, r) / p.radius**2 == pytest.approx(
            p.nose_factor, rel=2e-3
        )


def test_forrestal_recipe_gives_the_paper_A_within_its_rounding():
    assert rp.Forcing.forrestal(C3.target).A == pytest.approx(540e6, rel=0.015)
    assert rp.Forcing.forrestal(C5.target).A == pytest.approx(530e6, rel=0.015)
    assert rp.Forcing.forrestal(C3.target).C == C3.target.density


def test_mass_loss_laws():
    p, t = C3.projectile, C3.target
    assert rp.mass_loss_eq1(1000.0, c0=0.13e-6) == pytest.approx(0.065)
    x = 7 * 2300 * 1000.0**2 / (2 * 1481e6)
    assert rp.mass_loss_eq2(1000.0, p, t) == pytest.approx(0.0162 * x**0.805)
    assert rp.mass_loss_exact(1000.0, p, t) == pytest.approx(1 - math.exp(-0.0162 * x**0.805))
    v = np.array([100.0, 500.0])
    assert rp.mass_loss_eq2(v, p, t).shape == (2,)


def test_abrasion_velocity_is_eq7():
    p, t = C3.projectile, C3.target
    k = 2 * 0.0162 * 0.805 / 7810 * (7 * 2300 / (2 * 1481e6)) ** 0.805
    va = rp.abrasion_velocity(900.0, 1e9, 0.4, p, t, friction=0.1)
    assert va == pytest.approx(
        k * 900.0 ** (2 * 0.805 - 1) * 1e9 * (math.sin(0.4) + 0.1 * math.cos(0.4))
    )


def test_godunov_weights_integrate_exactly():
    grid = hj.RadialGrid(C3.projectile, 16)
    assert grid.weights.sum() == pytest.approx(math.pi * C3.projectile.radius**2)
    assert grid.weights @ grid.r == pytest.approx(2 * math.pi * C3.projectile.radius**3 / 3)


def test_godunov_load_is_the_extreme_over_the_slope_interval():
    A, B, C, mu, v = 5e8, 1e5, 2300.0, 0.1, 900.0
    _, s_max, s_min = hj.load_extrema(v, rp.Forcing(A, B, C), mu, samples=2)
    s = np.linspace(-40, 40, 800001)
    g = hj.surface_load(np.abs(s), v, A, B, C, mu)
    for pm, pp in [
        (-1.0, 1.0),
        (0.2, 3.0),
        (3.0, 0.2),
        (2.5, -0.5),
        (0.5, 0.6),
        (0.1, 30.0),
        (30.0, 0.1),
        (-0.3, 0.2),
        (1.5, 2.0),
        (2.0, 1.5),
    ]:
        lo, hi = min(pm, pp), max(pm, pp)
        inside = (s >= lo) & (s <= hi)
        expected = g[inside].max() if pm <= pp else g[inside].min()
        got = hj.godunov_flux(pm, pp, v, A, B, C, mu, PAPER, 1.0, s_max[-1], s_min[-1])
        assert got == pytest.approx(expected, rel=1e-6)


def test_paper_node_angles_average_neighbouring_segments():
    r, h = np.array([0.0, 1.0, 1.5, 2.0]), np.array([0.0, 1.0, 2.0, 3.0])
    phi = lg.node_angles(r, h)
    th = np.arctan(np.diff(r) / np.diff(h))
    assert np.allclose(phi, [0.0, (th[0] + th[1]) / 2, (th[1] + th[2]) / 2, th[2] / 2])


# ---------------------------------------------------------------- rigid limit and the mass oracle
@pytest.mark.parametrize("c", CASES, ids=["case3", "case5"])
def test_rigid_limit_matches_the_closed_form(c):
    for scheme in ("godunov", "paper"):
        table = rp.sweep(
            c.projectile, c.target, V_RANGE, forcing=c.forcing, abrasion=False, scheme=scheme
        )
        exact = rp.rigid_depth(c.projectile, c.forcing, V_RANGE)
        assert np.max(np.abs(table["depth_m"] / exact - 1)) < 2e-3, scheme


@pytest.mark.parametrize("c", CASES, ids=["case3", "case5"])
def test_default_scheme_obeys_the_exact_mass_law(c):
    table = rp.sweep(c.projectile, c.target, V_RANGE, forcing=c.forcing)
    exact = rp.mass_loss_exact(V_RANGE, c.projectile, c.target)
    assert np.max(np.abs(table["mass_loss"] / exact - 1)) < 1e-2
    assert (table["reason"] == "stopped").all()


def test_mass_oracle_holds_with_friction_and_a_linear_term():
    forcing = rp.Forcing(A=5e8, B=2e5, C=2300.0)
    res = rp.simulate(C3.projectile, C3.target, 1100.0, forcing=forcing, friction=0.1)
    assert res.mass_loss == pytest.approx(
        rp.mass_loss_exact(1100.0, C3.projectile, C3.target), rel=1e-2
    )


def test_paper_scheme_departs_from_the_oracle_at_high_velocity():
    # The needle and the folding contour of the literal scheme lose track of mass; the run
    # now ends where the contour folds (tests/test_kernel_validity.py).
    res = rp.simulate(C3.projectile, C3.target, 1500.0, forcing=C3.forcing, scheme="paper")
    exact = rp.mass_loss_exact(1500.0, C3.projectile, C3.target)
    assert abs(res.mass_loss / exact - 1) > 0.05


# ---------------------------------------------------------------- convergence
@pytest.mark.parametrize("velocity", [600.0, 1500.0])
def test_default_numerics_are_converged(velocity):
    """Halving dt and doubling the nodes changes depth and mass loss by less than 0.1 %."""
    base = rp.Numerics()
    fine = rp.Numerics(dt=DEFAULT_DT["godunov"] / 2, nodes=2 * base.nodes)
    for c in CASES:
        a = rp.simulate(c.projectile, c.target, velocity, forcing=c.forcing, numerics=base)
        b = rp.simulate(c.projectile, c.target, velocity, forcing=c.forcing, numerics=fine)
        assert abs(a.depth / b.depth - 1) < 1e-3
        assert abs(a.mass_loss / b.mass_loss - 1) < 1e-3


def test_default_scheme_converges_with_friction():
    """The junction with the unloaded shank must not recede at a rate set by the last cell."""
    depths = [
        rp.simulate(
            C3.projectile,
            C3.target,
            1000.0,
            forcing=C3.forcing,
            friction=0.2,
            numerics=rp.Numerics(nodes=n),
        ).depth
        for n in (128, 256, 512)
    ]
    assert abs(depths[1] / depths[2] - 1) < 1e-3 and abs(depths[0] / depths[1] - 1) < 2e-3


def test_observed_order_in_nodes_is_positive():
    c = C5
    depths = [
        rp.simulate(
            c.projectile,
            c.target,
            1000.0,
            forcing=c.forcing,
            numerics=rp.Numerics(dt=2e-6, nodes=n),
        ).depth
        for n in (32, 64, 128)
    ]
    order = math.log2(abs(depths[1] - depths[0]) / abs(depths[2] - depths[1]))
    assert 0.8 < order < 3


# ---------------------------------------------------------------- qualitative properties
def test_abrasion_lowers_depth_more_at_higher_velocity():
    v = np.array([300.0, 700.0, 1100.0, 1500.0])
    for scheme in ("godunov", "paper"):
        rigid = rp.sweep(
            C3.projectile, C3.target, v, forcing=C3.forcing, abrasion=False, scheme=scheme
        )
        worn = rp.sweep(C3.projectile, C3.target, v, forcing=C3.forcing, scheme=scheme)
        reduction = 1 - worn["depth_m"] / rigid["depth_m"]
        assert (reduction > 0).all() and np.all(np.diff(reduction) > 0), scheme


def test_default_scheme_blunts_the_tip_and_the_paper_scheme_keeps_it():
    godunov = rp.simulate(C3.projectile, C3.target, 1000.0, forcing=C3.forcing)
    paper = rp.simulate(C3.projectile, C3.target, 1000.0, forcing=C3.forcing, scheme="paper")
    assert godunov.nose.h[0] > 1e-3  # the tip recedes by millimetres
    assert paper.nose.h[0] == 0.0  # the paper's tip node never moves with mu = 0
    assert godunov.nose.valid


def test_nose_exhausted_is_a_stated_reason_not_nan():
    res = rp.simulate(C3.projectile, C3.target, 1500.0, forcing=C3.forcing, p=5.0, q=0.805)
    assert res.reason == "nose exhausted"
    assert np.isfinite(res.depth) and np.isfinite(res.mass_loss)


def test_time_limit_is_a_stated_reason():
    res = rp.simulate(
        C3.projectile, C3.target, 1000.0, forcing=C3.forcing, numerics=rp.Numerics(t_max=1e-4)
    )
    assert res.reason == "time limit" and res.v[-1] > 0


# ---------------------------------------------------------------- bad input
P = {
    "mass": 0.478,
    "diameter": 0.0203,
    "crh": 3.0,
    "length": 0.203,
    "density": 7810.0,
    "yield_strength": 1481e6,
}


@pytest.mark.parametrize(
    "field,value,words",
    [
        ("mass", 0.0, "mass must be"),
        ("mass", float("nan"), "mass must be"),
        ("diameter", -1.0, "diameter"),
        ("length", 0.0, "length"),
        ("density", -5.0, "density"),
        ("yield_strength", 0.0, "yield_strength"),
        ("crh", 0.4, "crh must be"),
        ("length", 0.02, "nose length"),
        ("mass", 0.01, "solid nose"),
        ("mass", "heavy", "mass must be"),
    ],
)
def test_bad_projectile(field, value, words):
    with pytest.raises(ValueError, match=words):
        rp.Projectile(**{**P, field: value})


@pytest.mark.parametrize(
    "kwargs,words",
    [
        ({"density": 0.0, "strength": 63e6}, "density"),
        ({"density": 2300.0, "strength": -1.0}, "strength"),
        ({"density": 2300.0, "strength": 63e6, "mohs": 11}, "mohs"),
        ({"density": 2300.0, "strength": 63e6, "mohs": 0.5}, "mohs"),
    ],
)
def test_bad_target(kwargs, words):
    with pytest.raises(ValueError, match=words):
        rp.Target(**kwargs)


@pytest.mark.parametrize(
    "kwargs,words",
    [
        ({"velocity": 0.0}, "velocity"),
        ({"velocity": float("inf")}, "velocity"),
        ({"velocity": -3.0}, "-3"),
        ({"p": 0.0}, "p must be"),
        ({"q": -1.0}, "q must be"),
        ({"friction": -0.1}, "friction"),
        ({"scheme": "magic"}, "scheme"),
        ({"scheme": "paper", "tip": "pointed"}, "tip must be one of"),
        ({"tip": "remesh"}, "scheme='godunov' takes no option 'tip'"),
        ({"law": "archard"}, "law must be one of"),
        ({"load": "cap"}, "load must be one of"),
        ({"cfl": 2.0}, "cfl must be"),
        ({"integrator": "rk4"}, "integrator must be one of"),
        ({"scheme": "paper", "cfl": 0.5}, "scheme='paper' takes no option 'cfl'"),
    ],
)
def test_bad_simulate_arguments(kwargs, words):
    args = {"velocity": 800.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=words):
        rp.simulate(C3.projectile, C3.target, args.pop("velocity"), forcing=C3.forcing, **args)


@pytest.mark.parametrize(
    "kwargs,words",
    [
        ({"dt": 0.0}, "dt must be"),
        ({"dt": -1e-6}, "dt"),
        ({"nodes": 2}, "nodes"),
        ({"nodes": 10.5}, "nodes"),
        ({"nodes": 10**12}, "nodes must be at most 4096"),
        (
            {"max_steps": 2**63},
            "max_steps must be an integer >= 1 and <= 9,223,372,036,854,775,807",
        ),
    ],
)
def test_bad_numerics(kwargs, words):
    with pytest.raises(ValueError, match=words):
        rp.Numerics(**kwargs)


def test_wrong_types_are_type_errors():
    with pytest.raises(TypeError, match="numerics must be a replicate.Numerics"):
        rp.simulate(C3.projectile, C3.target, 800.0, numerics="fine")
    with pytest.raises(TypeError, match="projectile must be a replicate.Projectile"):
        rp.simulate(None, C3.target, 800.0)


def test_other_bad_inputs():
    with pytest.raises(ValueError, match="A 0 Pa: values are in Pa, allowed"):
        rp.Forcing(A=0.0)
    with pytest.raises(ValueError, match="C must be"):
        rp.Forcing(A=1e8, C=-1.0)
    with pytest.raises(ValueError, match="mohs"):
        rp.simulate(C3.projectile, rp.Target(density=2300, strength=63e6), 800.0)
    with pytest.raises(ValueError, match="velocities"):
        rp.sweep(C3.projectile, C3.target, [500.0, -1.0])
    with pytest.raises(ValueError, match="c0"):
        rp.mass_loss_eq1(500.0, c0=0.0)
    with pytest.raises(ValueError, match="case must be one of 3, 5"):
        case(4)


# ---------------------------------------------------------------- validity and the tip
def test_tip_depth_and_validity_columns():
    v = np.array([400.0, 1000.0])
    rigid = rp.sweep(C3.projectile, C3.target, v, forcing=C3.forcing, abrasion=False)
    assert (rigid["tip_depth_m"] == rigid["depth_m"]).all() and (
        rigid["tip_recession_m"] == 0
    ).all()
    for scheme in ("godunov", "paper"):
        worn = rp.sweep(C3.projectile, C3.target, v, forcing=C3.forcing, scheme=scheme)
        assert worn["valid"].dtype == bool and worn["valid"].all()
        assert (worn["tip_recession_m"] > 0).all()
        assert np.allclose(
            worn["tip_depth_m"], worn["depth_m"] - worn["tip_recession_m"], rtol=0, atol=0
        )
    res = rp.simulate(C3.projectile, C3.target, 1000.0, forcing=C3.forcing)
    assert res.tip_recession == pytest.approx(res.nose.h[0] - res.nose_initial.h[0], abs=0)
