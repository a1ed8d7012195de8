"""The scheme contract, the Case form of simulate, bounded work and warnings (issues 19, 21)."""

import doctest

import numpy as np
import pytest

import replicate as rp
from replicate import procedure
from replicate.cases import case
from replicate.schemes import SCHEMES, Scheme, godunov, paper
from replicate.stepping import MESSAGES

C3, C5 = case(3), case(5)


def test_case_form_is_the_unpacked_call_with_the_case_forcing():
    a = rp.simulate(C3, 900.0)
    b = rp.simulate(C3.projectile, C3.target, 900.0, forcing=C3.forcing)
    assert (a.depth, a.mass_loss, a.steps) == (b.depth, b.mass_loss, b.steps)
    assert a.inputs["forcing"] == C3.forcing != rp.Forcing.forrestal(C3.target)
    t = rp.sweep(C5, [500.0, 900.0], scheme="paper")
    u = rp.sweep(C5.projectile, C5.target, [500.0, 900.0], forcing=C5.forcing, scheme="paper")
    assert t.equals(u)
    with pytest.raises(ValueError, match="forcing must not be given with a Case"):
        rp.simulate(C3, 900.0, forcing=C3.forcing)
    with pytest.raises(TypeError, match="simulate\\(case, velocity\\)"):
        rp.simulate(C3, C3.target, 900.0)


def test_schemes_subclass_the_contract_and_can_be_passed_as_classes():
    for name, cls in SCHEMES.items():
        assert issubclass(cls, Scheme) and cls.name == name
        assert cls.default_dt > 0 and 0 < cls.dt_fraction < 1 and cls.options
    a = rp.simulate(C3, 900.0, scheme=paper.Scheme, junction="loaded")
    b = rp.simulate(C3, 900.0, scheme="paper", junction="loaded")
    assert a.depth == b.depth and a.scheme == "paper"
    assert a.inputs["junction"] == "loaded" and a.inputs["tip"] == "mirror"
    assert rp.simulate(C3, 900.0).inputs["cfl"] == godunov.Scheme.options["cfl"].default


@pytest.mark.parametrize(
    "scheme, option", [("godunov", "tip"), ("godunov", "junction"), ("paper", "integrator")]
)
def test_an_option_the_scheme_does_not_use_is_refused_naming_both(scheme, option):
    with pytest.raises(TypeError, match=rf"scheme='{scheme}' takes no option '{option}'"):
        rp.simulate(C3, 900.0, scheme=scheme, **{option: "x"})
    with pytest.raises(TypeError, match=rf"scheme='{scheme}' takes no option '{option}'"):
        rp.sweep(C3, [900.0], scheme=scheme, **{option: "x"})


def test_one_table_of_reasons():
    assert procedure.REASONS == tuple(MESSAGES[k][0] for k in range(len(MESSAGES)))
    assert all(isinstance(m, str) and m for _, m in MESSAGES.values())


def test_simulate_examples_run():
    # the Examples section of simulate's docstring (help(replicate.simulate)) is a doctest
    finder = doctest.DocTestFinder()
    tests = [t for t in finder.find(procedure) if t.examples]
    assert {t.name.rsplit(".", 1)[-1] for t in tests} >= {"simulate"}
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for t in tests:
        runner.run(t)
    assert runner.summarize(verbose=False).failed == 0


# ---------------------------------------------------------------- bounded work (issue 21 item 4)
def test_too_many_nodes_is_refused_up_front():
    with pytest.raises(ValueError, match="nodes must be at most 4096, got 20000"):
        rp.Numerics(nodes=20000)
    with pytest.raises(ValueError, match="nodes must be at most 4096"):
        rp.Numerics(nodes=10**12)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"numerics": rp.Numerics(dt=1e-300, max_steps=10**15)},
        {"cfl": 1e-300, "numerics": rp.Numerics(max_steps=10**15)},
        {"scheme": "paper", "numerics": rp.Numerics(nodes=4096, dt=1e-9, max_steps=10**9)},
    ],
    ids=["dt", "cfl", "nodes-and-dt"],
)
def test_a_run_of_unbounded_work_is_refused_with_its_cost(kwargs):
    with pytest.raises(ValueError, match=r"would take about .* steps of \d+ nodes .* node-steps"):
        rp.simulate(C3, 1000.0, **kwargs)


def test_the_step_limit_bounds_a_tiny_step():
    res = rp.simulate(C3, 1000.0, numerics=rp.Numerics(dt=1e-300, max_steps=50))
    assert res.reason == "step limit" and not res.valid


def test_a_sweep_of_too_many_runs_is_refused_before_running():
    with pytest.raises(ValueError, match="20,000 values, more than 10,000 runs"):
        rp.sweep(C3, np.linspace(100.0, 1000.0, 20_000))


def test_max_steps_beyond_int64_is_refused():
    with pytest.raises(
        ValueError, match=r"max_steps must be an integer >= 1 and <= 9,223,372,036,854,775,807, got"
    ):
        rp.Numerics(max_steps=2**63)
    rp.Numerics(max_steps=2**63 - 1)


# ---------------------------------------------------------------- too coarse to trust (item 8)
def test_a_valid_first_order_run_with_few_steps_warns():
    euler = rp.simulate(C3, 1000.0, abrasion=False, integrator="euler")
    exact = rp.rigid_depth(C3.projectile, C3.forcing, 1000.0)
    assert euler.valid and euler.steps < procedure.FIRST_ORDER_MIN_STEPS
    assert abs(euler.depth / exact - 1) > 1e-3  # what the warning is about
    assert len(euler.warnings) == 1 and "first order" in euler.warnings[0]
    fine = rp.simulate(
        C3, 1000.0, abrasion=False, integrator="euler", numerics=rp.Numerics(dt=1e-6)
    )
    assert fine.steps >= procedure.FIRST_ORDER_MIN_STEPS and fine.warnings == ()
    assert abs(fine.depth / exact - 1) < 1e-3
    midpoint = rp.simulate(C3, 1000.0, abrasion=False)  # second order: few steps are enough
    assert midpoint.warnings == () and abs(midpoint.depth / exact - 1) < 1e-3
    assert rp.simulate(C3, 1000.0, scheme="paper", junction="pinned").warnings == ()
    slow = rp.simulate(C3, 100.0, scheme="paper")  # 1094 steps
    assert slow.valid and any("first order" in w for w in slow.warnings)


# ---------------------------------------------------------------- the false-nose bound (issue 18.5)
def test_false_nose_bound_is_the_intact_ogive_tip():
    assert procedure.false_nose_sin(C3.projectile) == pytest.approx(np.sqrt(11) / 6)
    hemisphere = rp.Projectile(0.478, 0.0203, 0.5, 0.203, 7810.0, 1481e6)
    assert procedure.false_nose_sin(hemisphere) == pytest.approx(1.0)


@pytest.mark.parametrize("c, v", [(C3, 1024.0), (C5, 1162.0)], ids=["case3", "case5"])
def test_false_nose_bounds_the_default_scheme_abrasion_effect(c, v):
    rigid = rp.rigid_depth(c.projectile, c.forcing, v)
    eq17 = rp.simulate(c, v).depth / rigid - 1
    bound = rp.simulate(c, v, load="false-nose").depth / rigid - 1
    assert eq17 < bound < 0  # the blunted nose is loaded less, but abrasion still costs depth
    rigid_fn = rp.simulate(c, v, abrasion=False, load="false-nose")
    assert rigid_fn.depth == pytest.approx(rigid, rel=1e-3)  # the intact nose is not capped
    for junction in paper.JUNCTIONS:  # the paper scheme takes it too
        assert rp.simulate(c, v, scheme="paper", junction=junction, load="false-nose").valid


@pytest.mark.parametrize(
    "kwargs",
    [{"scheme": None}, {"law": None}, {"load": 1}, {"scheme": "paper", "tip": None}],
    ids=["scheme", "law", "load", "tip"],
)
def test_a_name_of_the_wrong_type_is_a_type_error(kwargs):
    key = next(k for k in kwargs if kwargs[k] != "paper")
    with pytest.raises(TypeError, match=rf"{key} must be one of"):
        rp.simulate(C3, 800.0, **kwargs)


def test_an_under_resolved_rounded_tip_warns():
    # the paper scheme's nodes, equally spaced in h, resolve a rounded tip's cap poorly
    import dataclasses

    rounded = dataclasses.replace(C3.projectile, tip_radius=0.004)
    exact = rp.rigid_depth(rounded, C3.forcing, 1000.0)
    res = rp.simulate(
        rounded, C3.target, 1000.0, forcing=C3.forcing, abrasion=False, scheme="paper"
    )
    assert res.valid and abs(res.depth / exact - 1) > 5e-3  # what the warning is about
    assert any("nose factor" in w and "raise nodes" in w for w in res.warnings)
    sharp = rp.simulate(C3, 1000.0, abrasion=False, scheme="paper")
    assert (
        sharp.warnings == ()
        and abs(sharp.depth / rp.rigid_depth(C3.projectile, C3.forcing, 1000.0) - 1) < 1e-3
    )
