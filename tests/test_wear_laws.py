"""A second local wear law (issue 13, item 3): simulate(..., law="sliding")."""

import dataclasses
import math

import numpy as np
import pytest
from scipy import integrate

import replicate as rp
from replicate.abrasion import PAPER, SLIDING, sliding_ratio, wear_speed
from replicate.cases import case
from replicate.forcing import intact_integrals
from replicate.procedure import LAWS
from replicate.schemes import godunov as hj

C3, C5 = case(3), case(5)
TEST_SHOTS = [(C3, 1024.0), (C5, 1162.0)]


def surface_integrals(projectile, v, forcing, mu):
    """Independent quadrature in h along the sharp ogive r(h) = sqrt(s^2 - (l - h)^2) - (s - a):
    the axial force int sigma_n (sin + mu cos) dS and int sigma_n cos dS."""
    p = projectile
    s, a, l = p.ogive_radius, p.radius, p.sharp_nose_length

    def integrand(h, weight):
        root = math.sqrt(s * s - (l - h) ** 2)
        slope = (l - h) / root  # dr/dh = tan(theta)
        sin, cos = slope / math.hypot(1.0, slope), 1.0 / math.hypot(1.0, slope)
        sigma = forcing.A + forcing.B * v * sin + forcing.C * (v * sin) ** 2
        ds = 2 * math.pi * (root - (s - a)) * math.hypot(1.0, slope)  # dS per dh
        return sigma * weight(sin, cos) * ds

    force = integrate.quad(integrand, 0, l, args=(lambda sn, cs: sn + mu * cs,), limit=200)[0]
    sliding = integrate.quad(integrand, 0, l, args=(lambda sn, cs: cs,), limit=200)[0]
    return force, sliding


def test_laws_and_codes():
    assert LAWS == ("paper", "sliding")
    assert (LAWS.index("paper"), LAWS.index("sliding")) == (PAPER, SLIDING)
    with pytest.raises(ValueError, match="law"):
        rp.simulate(C3.projectile, C3.target, 500.0, forcing=C3.forcing, law="archard")


def test_paper_law_is_the_default_and_bit_identical():
    for scheme in ("godunov", "paper"):
        a = rp.simulate(C3.projectile, C3.target, 800.0, forcing=C3.forcing, scheme=scheme)
        b = rp.simulate(
            C3.projectile, C3.target, 800.0, forcing=C3.forcing, scheme=scheme, law="paper"
        )
        assert np.array_equal(a.m, b.m) and np.array_equal(a.nose.h, b.nose.h)


@pytest.mark.parametrize("tip_radius", [0.0, 1e-3])
def test_intact_integrals_give_the_nose_factor(tip_radius):
    p = dataclasses.replace(C3.projectile, tip_radius=tip_radius)
    j0, j1, j2, k0, k1, k2 = intact_integrals(p)
    area = math.pi * p.radius**2
    assert j0 == pytest.approx(area, rel=1e-12)
    assert j2 == pytest.approx(area * p.nose_factor, rel=1e-12)
    assert 0 < k2 < k1 < k0 and 0 < j2 < j1 < j0


@pytest.mark.parametrize("mu", [0.0, 0.1])
@pytest.mark.parametrize("c", [C3, C5])
def test_sliding_constant_matches_eq4_rate_on_the_intact_nose(c, mu):
    """c(V) int sigma_n cos(theta) dS = the axial force (Eq. (4)'s rate) at every V: the sliding
    law removes mass from the intact nose exactly as fast as Eq. (7) does."""
    forcing = rp.Forcing(c.forcing.A, 2e4, c.forcing.C)  # a linear term too
    integrals = intact_integrals(c.projectile, mu)
    for v in (50.0, 400.0, 1024.0, 1500.0, 3000.0):
        force, sliding = surface_integrals(c.projectile, v, forcing, mu)
        ratio = sliding_ratio(v, forcing.A, forcing.B, forcing.C, integrals)
        assert ratio * sliding == pytest.approx(force, rel=1e-6)


@pytest.mark.parametrize("c,v", TEST_SHOTS)
def test_discrete_initial_rate_converges_to_eq4(c, v):
    """The default scheme's initial rate of mass loss under the sliding law against Eq. (7)'s
    (which is Eq. (4)'s exactly). The sliding load s sigma_n has an integrable singularity where
    the ogive meets the shank (s -> infinity), so the grid converges to it as N^-1/2: measured
    2.3 % low at 128 cells, 1.1 % at 512."""
    errors = []
    for nodes in (128, 512):
        rates = []
        for law in LAWS:
            res = rp.simulate(
                c.projectile,
                c.target,
                v,
                forcing=c.forcing,
                law=law,
                numerics=rp.Numerics(nodes=nodes, t_max=2e-7),
            )
            rates.append((res.m[0] - res.m[-1]) / res.t[-1])
        errors.append(abs(rates[1] / rates[0] - 1))
    assert errors[0] < 0.03 and errors[1] < 0.015
    assert errors[1] < 0.6 * errors[0]


def test_sliding_hamiltonian_rises_with_the_slope_below_sqrt_8A_over_C():
    """g = c s sigma_n(V / sqrt(1 + s^2)) has dg/ds >= c (A - C V^2 / 8) (B = 0): it rises with
    |f_r| below V = sqrt(8 A / C) (about 1370 m/s for case 3) and falls somewhere above."""
    A, C = C3.forcing.A, C3.forcing.C
    s = np.tan(np.linspace(0, 0.5 * np.pi, 20001, endpoint=False))
    v_turn = math.sqrt(8 * A / C)
    for v in (200.0, 1000.0, 0.99 * v_turn):
        assert np.all(np.diff(hj.wear_load(s, v, A, 0.0, C, 0.0, SLIDING, 1.0)) > 0)
    for v in (1.05 * v_turn, 2000.0):
        assert np.any(np.diff(hj.wear_load(s, v, A, 0.0, C, 0.0, SLIDING, 1.0)) < 0)
    # Eq. (7) without friction falls with the slope at every velocity
    for v in (200.0, 2000.0):
        assert np.all(np.diff(hj.wear_load(s, v, A, 0.0, C, 0.0, PAPER, 1.0)) < 0)


@pytest.mark.parametrize("v", [900.0, 2000.0])
def test_godunov_flux_is_the_extreme_over_the_slope_interval_for_sliding(v):
    A, B, C, mu, ratio = 5e8, 1e5, 2300.0, 0.1, 1.7
    _, s_max, s_min = hj.load_extrema(v, rp.Forcing(A, B, C), mu, samples=2, law=SLIDING)
    s = np.linspace(-40, 40, 800001)
    g = hj.wear_load(np.abs(s), v, A, B, C, mu, SLIDING, ratio)
    for pm, pp in [(-1.0, 1.0), (0.2, 3.0), (3.0, 0.2), (2.5, -0.5), (0.1, 30.0), (30.0, 0.1)]:
        lo, hi = min(pm, pp), max(pm, pp)
        inside = (s >= lo) & (s <= hi)
        expected = g[inside].max() if pm <= pp else g[inside].min()
        got = hj.godunov_flux(pm, pp, v, A, B, C, mu, SLIDING, ratio, s_max[-1], s_min[-1])
        assert got == pytest.approx(expected, rel=1e-6, abs=1e-6 * g.max())


def test_sliding_speed_is_zero_on_a_face_normal_to_the_axis():
    assert wear_speed(1.0, 1e9, 1.0, 0.0, 0.1, SLIDING, 2.0) == 0.0
    assert wear_speed(1.0, 1e9, 0.0, 1.0, 0.1, SLIDING, 2.0) == pytest.approx(2e9)


@pytest.mark.parametrize("scheme", ["godunov", "paper"])
@pytest.mark.parametrize("c,v", TEST_SHOTS)
def test_sliding_runs_are_valid_and_keep_the_tip_sharp(c, v, scheme):
    df = rp.sweep(
        c.projectile,
        c.target,
        [200.0, 800.0, v, 1500.0],
        forcing=c.forcing,
        law="sliding",
        scheme=scheme,
    )
    assert df[["tip_depth_m", "mass_loss"]].notna().all().all()
    # the default scheme stays valid throughout; the paper scheme as printed collapses onto the
    # axis at 1500 m/s for case 3 (measured: from 1350 m/s) and says so, and stays valid for
    # case 5; pinned, its contour folds near the junction (from 1050 and 1320 m/s)
    assert df.valid[:3].all()
    assert df.valid[3] == (scheme == "godunov" or c.number == 5)
    assert set(df.reason[~df.valid]) <= {"folded contour", "collapsed while moving"}
    sliding = rp.simulate(
        c.projectile, c.target, v, forcing=c.forcing, law="sliding", scheme=scheme
    )
    paper = rp.simulate(c.projectile, c.target, v, forcing=c.forcing, scheme=scheme)
    assert sliding.nose.front_face_radius < 1e-4  # no blunt face at the tip
    if scheme == "godunov":  # Eq. (7) blunts the tip under the viscosity solution
        assert paper.nose.front_face_radius > 3e-3
        assert sliding.tip_depth > paper.tip_depth
    else:  # refined, the pinned contour folds near the junction: flagged, not converged;
        # the printed one (free junction) stays valid and changes by less than 0.1 %
        fine = {
            j: rp.simulate(
                c,
                v,
                law="sliding",
                scheme=scheme,
                junction=j,
                numerics=rp.Numerics(nodes=256, dt=1.25e-7),
            )
            for j in ("pinned", "printed")
        }
        assert not fine["pinned"].valid and fine["pinned"].reason == "folded contour"
        assert fine["printed"].valid
        assert fine["printed"].depth == pytest.approx(sliding.depth, rel=1e-3)


@pytest.mark.parametrize("c,v", TEST_SHOTS)
def test_sliding_law_under_refinement_of_the_default_scheme(c, v):
    """The depth converges slowly (observed order about 0.6: the sliding load is singular where
    the ogive meets the shank) and from above; the mass loss changes by less than 2 %."""
    runs = [
        rp.simulate(
            c.projectile,
            c.target,
            v,
            forcing=c.forcing,
            law="sliding",
            numerics=rp.Numerics(nodes=n),
        )
        for n in (128, 256, 512)
    ]
    d = [r.depth for r in runs]
    assert all(r.valid for r in runs)
    assert d[0] > d[1] > d[2]
    assert 0.5 < (d[1] - d[2]) / (d[0] - d[1]) < 0.8  # order between 0.3 and 1
    assert runs[2].mass_loss == pytest.approx(runs[0].mass_loss, rel=0.02)
