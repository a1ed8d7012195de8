"""The symbolic rederivation (analysis.derivation): every step reduces to 0, the derived
expressions agree numerically with the package's laws, and a wrong step is caught."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from analysis import derivation as dv

import replicate as rp
from replicate.cases import case

S = dv.S


def _values(n=5):
    """Numbers for the symbols of case n."""
    c = case(n)
    return c, {
        S.p: rp.P_PAPER,
        S.q: rp.Q_PAPER,
        S.Moh: c.target.mohs,
        S.rho_t: c.target.density,
        S.Y_p: c.projectile.yield_strength,
        S.rho_p: c.projectile.density,
    }


@pytest.mark.parametrize("step", dv.all_steps(), ids=lambda s: s.name)
def test_every_step_holds(step):
    assert step.holds, step.report()
    assert step.report() == f"{step.name}: lhs - rhs simplifies to 0"


def test_a_wrong_step_is_caught():
    first, _ = dv.eq4_steps()
    wrong = dv.Step("wrong Eq. (4)", first.derived, first.paper.subs(2 * S.q, S.q))
    assert not wrong.holds
    assert not wrong.report().endswith("simplifies to 0")
    # Eq. (13) with the exponent of Eq. (7) is not Eq. (13)
    e13 = dv.eq13_step()
    assert not dv.Step("x", e13.derived, e13.paper * S.V_z).holds


def test_ogive_identity_for_any_crh():
    assert dv.ogive_projected_area_step().holds
    assert dv.ogive_projected_area_step(4.5).holds
    assert dv.ogive_projected_area_step(3.0).derived == sp.pi * sp.Symbol("a", positive=True) ** 2


def test_eq7_and_eq13_agree_with_the_package():
    c, vals = _values(3)
    vz, sigma, theta, mu = 850.0, 7.3e8, 0.31, 0.12
    eq7 = float(
        dv.eq7_step()
        .derived.subs(vals)
        .subs({S.V_z: vz, S.sigma_n: sigma, S.theta: theta, S.mu: mu})
    )
    ref = rp.abrasion_velocity(vz, sigma, theta, c.projectile, c.target, friction=mu)
    assert eq7 == pytest.approx(ref, rel=1e-12)
    eq13 = float(
        dv.eq13_step()
        .paper.subs(vals)
        .subs(
            {
                S.V_z: vz,
                S.sigma_n: sigma,
                S.mu: mu,
                S.V_n: vz * np.sin(theta),
                S.V_t: vz * np.cos(theta),
            }
        )
    )
    assert eq13 == pytest.approx(ref, rel=1e-12)


@pytest.mark.parametrize("n", [3, 5])
def test_exact_integral_is_the_packages_exact_law(n):
    c, vals = _values(n)
    ratio = sp.lambdify(S.V_s, dv.exact_integral().subs(vals), "numpy")
    v = np.array([200.0, 900.0, 1500.0])
    np.testing.assert_allclose(
        1 - ratio(v), rp.mass_loss_exact(v, c.projectile, c.target), rtol=1e-12
    )
    # and Eq. (2) is the first term of its series
    assert dv.expansion_terms(3) == S.x - S.x**2 / 2
    eq2 = rp.mass_loss_eq2(v, c.projectile, c.target)
    np.testing.assert_allclose(
        rp.mass_loss_exact(v, c.projectile, c.target), eq2 - eq2**2 / 2, rtol=1e-2
    )


def test_hardness_group_symbol():
    c, vals = _values(3)
    assert float(S.K.subs(vals)) == pytest.approx(
        c.target.mohs * c.target.density / (2 * c.projectile.yield_strength)
    )


@pytest.mark.parametrize("n", [3, 5])
def test_units_check(n):
    c = case(n)
    c0_paper = c.c0 * 1e6
    out = dv.units_check(
        c0_paper, 800.0, c.target.mohs, c.target.density, c.projectile.yield_strength
    )
    assert out["c0_dimension"] == "length^-2 time^2"
    assert out["group_dimension"] == "1" and out["group_dimensionless"] is True
    assert out["c0_si"] == pytest.approx(c.c0, rel=1e-14)
    assert out["eq1"] == pytest.approx(rp.mass_loss_eq1(800.0, c.c0), rel=1e-14)
    assert out["eq1_misread"] == pytest.approx(1e6 * out["eq1"], rel=1e-14)
    assert out["group"] == pytest.approx(
        c.target.mohs * c.target.density * 800.0**2 / (2 * c.projectile.yield_strength), rel=1e-14
    )
    assert out["leftover_units"] == "none"


def test_dimension_text():
    from sympy.physics.units.definitions.dimension_definitions import length, time

    assert dv.dimension_text(length / time) == "length^1 time^-1"
    assert dv.dimension_text(length / length) == "1"
