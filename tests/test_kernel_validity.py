"""No silent wrong answers (issue 11): breakdowns of the paper scheme are reported, every run that
says it is valid is physical, and the time step and time limit are respected."""

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import replicate as rp
from replicate import stepping
from replicate.cases import case
from replicate.procedure import MASS_ROUNDING, REASONS
from replicate.schemes import paper as lg

BREAKDOWNS = ("folded contour", "thrust", "mass gain", "collapsed while moving")
# The reproducers of issue 11 (exact inputs); the before/after behaviour is in the docstrings.
T_82 = {"density": 2300.0, "strength": 82.5e6, "mohs": 8.0}
P_RA = {
    "mass": 1.2716079506631481,
    "diameter": 0.03083024777546446,
    "crh": 1.0,
    "length": 0.30115798440833075,
    "density": 7850.0,
    "yield_strength": 1.2e9,
}
P_RA2 = {
    "mass": 0.31609616364927484,
    "diameter": 0.017268636366325574,
    "crh": 1.0,
    "length": 0.1932227035721633,
    "density": 7850.0,
    "yield_strength": 1.2e9,
}
P_C3 = {
    "mass": 0.478,
    "diameter": 0.0203,
    "crh": 1.0,
    "length": 0.203,
    "density": 7810.0,
    "yield_strength": 1481e6,
}
P_RC = {
    "mass": 3.986,
    "diameter": 0.03927,
    "crh": 5.914,
    "length": 0.4679,
    "density": 7839.0,
    "yield_strength": 1.056e9,
}
T_RC = {"density": 2301.0, "strength": 104.07e6, "mohs": 7.317}
R_A = {"projectile": P_RA, "target": T_82, "velocity": 1236.0, "friction": 0.1, "numerics": None}
R_A2 = {**R_A, "projectile": P_RA2}
R_B = {
    "projectile": P_C3,
    "target": {"density": 2300.0, "strength": 20e6, "mohs": 7.0},
    "velocity": 1599.0,
    "friction": 0.1,
    "numerics": {"dt": 2e-6, "nodes": 32},
}
R_C = {"projectile": P_RC, "target": T_RC, "velocity": 1340.5, "friction": 0.174, "numerics": None}


def run(inputs, scheme="paper", **kw):
    numerics = inputs["numerics"]
    return rp.simulate(
        rp.Projectile(**inputs["projectile"]),
        rp.Target(**inputs["target"]),
        inputs["velocity"],
        friction=inputs["friction"],
        scheme=scheme,
        numerics=None if numerics is None else rp.Numerics(**numerics),
        **kw,
    )


def assert_physical(res):
    """What ``valid`` promises: a run that stopped, with a physical history and nose."""
    assert res.reason == "stopped" and res.v[-1] == 0.0
    for x in (res.t, res.z, res.v, res.a, res.m, res.nose.r, res.nose.h):
        assert np.all(np.isfinite(x))
    assert np.all(np.diff(res.t) > 0) and res.t[-1] <= res.numerics.t_max
    assert np.all(np.diff(res.z) >= 0) and np.all(np.diff(res.v) <= 0)
    assert np.all(np.diff(res.m) <= MASS_ROUNDING * res.m[0])
    assert 0 <= res.mass_loss < 1 and res.nose.valid
    assert res.nose.r.max() <= res.nose_initial.r[-1]
    if res.inputs.get("junction") == "pinned":
        assert res.nose.r[-1] == res.nose_initial.r[-1]
    assert res.tip_depth == res.depth - res.tip_recession and res.tip_recession >= 0


# ---------------------------------------------------------------- the reproducers
def test_R_A_folds_instead_of_accelerating():
    """Before: 16.05 m, "stopped", peak velocity 1418 m/s (struck at 1236). Now: the contour
    folds after 0.35 m and the run says so."""
    res = run(R_A)
    assert res.reason == "folded contour" and not res.valid
    assert res.v.max() == 1236.0 and res.depth < 1.0


def test_R_A2_folds_instead_of_exhausting_at_11_km_s():
    """Before: 5.40 m, "nose exhausted" at 11,177 m/s. Now: "folded contour" after 0.19 m."""
    res = run(R_A2)
    assert res.reason == "folded contour" and not res.valid
    assert res.v.max() == 1236.0 and res.depth < 1.0


def test_R_B_folds_instead_of_gaining_mass():
    """Before: 8.62 m, mass loss -0.52 (the projectile gained half its mass), "stopped"."""
    res = run(R_B)
    assert res.reason == "folded contour" and not res.valid
    assert np.all(np.diff(res.m) <= MASS_ROUNDING * res.m[0]) and res.mass_loss > 0


def test_R_C_junction_on_the_shank_carries_the_load():
    """The scheme as printed: the junction node moves inward and the shank face it exposes
    carries no load; the nose collapses onto the axis while the projectile still moves at
    237 m/s (3.56 m), and the run says so. With the junction kept on the shank ("pinned") the
    run stops (2.05 m) with a physical history and nose, and so it does with the annulus
    loaded ("loaded", 1.79 m). With this friction (0.174) the pinned paper scheme still goes
    deeper than the rigid projectile (1.82 m); the default scheme does not."""
    printed = run(R_C)
    assert printed.reason == "collapsed while moving" and not printed.valid
    res = run(R_C, junction="pinned")
    assert res.valid
    assert_physical(res)
    assert_physical(run(R_C, junction="loaded"))
    rigid = run(R_C, abrasion=False)
    godunov = run(R_C, scheme="godunov")
    assert godunov.valid and godunov.depth < rigid.depth < res.depth


def test_coarse_step_collapse_is_gone_with_the_junction_on_the_shank():
    """At dt = 2e-6 s the printed scheme erodes the junction onto the axis and folds (before
    the breakdown rules: "nose exhausted"); pinned or loaded, the run stops physically."""
    inputs = {
        "projectile": {**P_C3, "crh": 3.0},
        "target": {"density": 2300.0, "strength": 20e6, "mohs": 10.0},
        "velocity": 1175.0,
        "friction": 0.0,
        "numerics": {"dt": 2e-6, "nodes": 32},
    }
    assert run(inputs).reason == "folded contour"
    assert_physical(run(inputs, junction="pinned"))
    assert_physical(run(inputs, junction="loaded"))


# ---------------------------------------------------------------- the breakdown rules one by one
A = 0.01
R_OK = np.array([0.0, 0.004, 0.008, A])
H_OK = np.array([0.0, 0.01, 0.02, 0.03])


@pytest.mark.parametrize(
    ("r", "h", "v", "force", "mass", "reason"),
    [
        (R_OK, H_OK, 500.0, 1e5, 1.0, stepping.RUNNING),
        (R_OK, np.array([0.0, 0.02, 0.01, 0.03]), 500.0, 1e5, 1.0, stepping.FOLDED),
        (np.array([0.0, 0.004, 1.2 * A, A]), H_OK, 500.0, 1e5, 1.0, stepping.FOLDED),
        (R_OK, H_OK, 500.0, -1.0, 1.0, stepping.THRUST),
        (R_OK, H_OK, 500.0, 0.0, 1.0, stepping.THRUST),
        (R_OK, H_OK, 0.0, 0.0, 1.0, stepping.RUNNING),  # at rest: no force needed
        (R_OK, H_OK, 500.0, 1e5, 1.0 + 1e-9, stepping.MASS_GAIN),
        (R_OK, H_OK, 500.0, 1e5, 1.0 + 1e-13, stepping.RUNNING),  # rounding
        (np.array([0.0, 0.0, 0.5 * lg.COLLAPSED * A, A]), H_OK, 500.0, 1e5, 1.0, 7),
        (np.array([0.0, 0.0, 0.5 * lg.COLLAPSED * A, A]), H_OK, 0.0, 1e5, 1.0, stepping.RUNNING),
    ],
)
def test_breakdown_rules(r, h, v, force, mass, reason):
    assert lg.breakdown(r, h, A, v, force, mass, 1.0, MASS_ROUNDING * 1.0) == reason


def test_every_reason_has_a_name():
    codes = [stepping.STOPPED, stepping.EXHAUSTED, stepping.TIME_LIMIT, stepping.STEP_LIMIT]
    codes += [stepping.FOLDED, stepping.THRUST, stepping.MASS_GAIN, stepping.COLLAPSED_MOVING]
    assert [REASONS[c] for c in codes[4:]] == list(BREAKDOWNS)
    assert sorted(codes) == list(range(len(REASONS)))


# ---------------------------------------------------------------- the paper's own inputs
V_PAPER = np.arange(200.0, 1501.0, 100.0)


@pytest.mark.parametrize("n", [3, 5])
@pytest.mark.parametrize("scheme", ["godunov", "paper"])
def test_paper_inputs_give_valid_runs(n, scheme):
    """Default numerics, 200-1500 m/s. The paper scheme as printed folds its contour next to
    the junction for case 3 above 1335-1340 m/s, and says so."""
    c = case(n)
    table = rp.sweep(c.projectile, c.target, V_PAPER, forcing=c.forcing, scheme=scheme)
    folds = (scheme == "paper") & (n == 3) & (V_PAPER > 1320.0)
    assert table["valid"].to_numpy().tolist() == (~folds).tolist()
    assert (table["reason"][folds] == "folded contour").all()


# ---------------------------------------------------------------- the property
@st.composite
def plausible_projectile(draw):
    """A steel ogive-nosed projectile: a shank of 3 to 12 calibers behind the nose, its mass 40 %
    (hollow) to 100 % (solid) of the solid body's."""
    diameter, crh = draw(st.floats(0.01, 0.05)), draw(st.floats(1.0, 6.0))
    density = draw(st.floats(7700.0, 8100.0))
    shape = rp.Projectile(10.0, diameter, crh, 1.0, density, 1e9)  # for the nose's size only
    length = shape.nose_length + diameter * draw(st.floats(3.0, 12.0))
    solid = density * (shape.nose_volume + np.pi * shape.radius**2 * (length - shape.nose_length))
    return {
        "mass": solid * draw(st.floats(0.4, 1.0)),
        "diameter": diameter,
        "crh": crh,
        "length": length,
        "density": density,
        "yield_strength": draw(st.floats(0.8e9, 2.0e9)),
    }


def plausible_inputs():
    """Random plausible penetrations of such projectiles into concrete."""
    return st.fixed_dictionaries(
        {
            "projectile": plausible_projectile(),
            "target": st.fixed_dictionaries(
                {
                    "density": st.floats(2000.0, 2600.0),
                    "strength": st.floats(20e6, 120e6),
                    "mohs": st.floats(1.0, 10.0),
                }
            ),
            "velocity": st.floats(100.0, 1600.0),
            "friction": st.one_of(st.just(0.0), st.floats(0.0, 0.3)),
            "numerics": st.sampled_from([None, {"nodes": 32}]),
        }
    )


@settings(suppress_health_check=[HealthCheck.too_slow])
@given(
    inputs=plausible_inputs(), variant=st.sampled_from(["godunov", "printed", "pinned", "loaded"])
)
@example(inputs=R_A, variant="pinned")
@example(inputs=R_A2, variant="pinned")
@example(inputs=R_B, variant="pinned")
@example(inputs=R_C, variant="pinned")
@example(inputs=R_C, variant="printed")
@example(inputs={**R_C, "friction": 0.0}, variant="pinned")
def test_valid_implies_physical(inputs, variant):
    scheme, kw = ("godunov", {}) if variant == "godunov" else ("paper", {"junction": variant})
    res = run(inputs, scheme, **kw)
    assert not res.valid or res.reason == "stopped"
    if scheme == "godunov":
        assert res.valid, res.reason  # the default scheme represents every plausible run
    if res.valid:
        assert_physical(res)
        if scheme == "godunov":
            assert np.all(res.nose.h >= res.nose_initial.h - 1e-15)
        if inputs["friction"] == 0.0:  # abrasion blunts the nose and sheds mass: never deeper,
            deeper = res.depth > run(inputs, scheme, abrasion=False, **kw).depth
            # unless the printed junction moved in and left the shank face without load
            assert not deeper or (variant == "printed" and res.nose.r[-1] < res.nose_initial.r[-1])
    else:
        assert res.reason != "stopped" or not res.nose.valid


# ---------------------------------------------------------------- the time step and the time limit
C3 = case(3)


@pytest.mark.parametrize("scheme", ["godunov", "paper"])
def test_a_step_too_large_for_the_run_is_refused(scheme):
    """Issue 11: dt = 1e-3 s gave 1.55 m for case 3 at 800 m/s (0.76 m at the default)."""
    with pytest.raises(ValueError, match=r"dt 0.001 s is too large .* rigid penetration time"):
        rp.simulate(C3.projectile, C3.target, 800.0, scheme=scheme, numerics=rp.Numerics(dt=1e-3))
    with pytest.raises(ValueError, match="dt 1 s is too large"):
        rp.sweep(C3.projectile, C3.target, [800.0], scheme=scheme, numerics=rp.Numerics(dt=1.0))


def test_default_step_is_capped_at_low_velocity():
    limit = 0.1 * rp.rigid_duration(C3.projectile, C3.forcing, 20.0)
    assert limit < rp.procedure.DEFAULT_DT["godunov"]
    res = rp.simulate(C3.projectile, C3.target, 20.0, forcing=C3.forcing, abrasion=False)
    assert res.valid and np.diff(res.t)[:-1].max() <= limit
    assert res.depth == pytest.approx(rp.rigid_depth(C3.projectile, C3.forcing, 20.0), rel=1e-3)


@pytest.mark.parametrize("scheme", ["godunov", "paper"])
def test_t_max_is_never_overrun(scheme):
    numerics = rp.Numerics(dt=3e-6, t_max=1.0e-4)  # 1e-4 is not a multiple of 3e-6
    res = rp.simulate(C3.projectile, C3.target, 1000.0, scheme=scheme, numerics=numerics)
    assert res.reason == "time limit" and not res.valid
    assert res.t[-1] == 1.0e-4 and np.all(res.t <= 1.0e-4)


def test_rigid_duration_is_the_time_to_stop():
    for v in (300.0, 1200.0):
        res = rp.simulate(C3.projectile, C3.target, v, forcing=C3.forcing, abrasion=False)
        exact = rp.rigid_duration(C3.projectile, C3.forcing, v)
        assert res.duration == pytest.approx(exact, rel=2e-3)
