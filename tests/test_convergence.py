"""replicate.convergence: Richardson extrapolation and observed order, and the study's bookkeeping."""

import math

import numpy as np
import pandas as pd
import pytest

from replicate import convergence as cv
from replicate.procedure import DEFAULT_DT, Numerics


@pytest.mark.parametrize("order", [0.7, 1.0, 2.0, 3.3])
@pytest.mark.parametrize("ratio", [2.0, 3.0])
def test_richardson_is_exact_on_a_sequence_of_known_order(order, ratio):
    exact, c, h0 = 1.2345, -0.37, 0.1
    h = h0 / ratio ** np.arange(4)
    f = exact + c * h**order
    assert cv.observed_order(*f[-3:], ratio=ratio) == pytest.approx(order, rel=1e-9)
    ex = cv.extrapolate(f, ratio, rtol=0.0)
    assert ex.status == "asymptotic"
    assert ex.order == pytest.approx(order, rel=1e-9)
    assert ex.value == pytest.approx(exact, rel=1e-12)
    # the coarsest value's error against the reference is the known C h0^p
    assert abs(f[0] - ex.value) == pytest.approx(abs(c) * h0**order, rel=1e-8)


def test_extrapolate_uses_the_three_finest_levels():
    # a first level far from the asymptotic range must not change the estimate
    exact, h = 2.0, 0.2 / 2.0 ** np.arange(4)
    f = exact + 0.5 * h**2
    f[0] += 10.0
    ex = cv.extrapolate(f, 2.0)
    assert ex.order == pytest.approx(2.0, rel=1e-9)
    assert ex.value == pytest.approx(exact, rel=1e-12)


def test_non_monotone_and_flat_sequences_have_no_order():
    assert math.isnan(cv.observed_order(1.0, 1.1, 1.05))  # differences change sign
    assert math.isnan(cv.observed_order(1.0, 1.1, 1.3))  # differences grow
    assert math.isnan(cv.observed_order(1.0, 1.0, 1.0))
    erratic = cv.extrapolate([1.0, 1.1, 1.05])
    assert erratic.status == "erratic" and erratic.value == 1.05 and math.isnan(erratic.order)
    flat = cv.extrapolate([1.0, 1.0 + 1e-3, 1.0 + 1e-3 + 1e-9])
    assert flat.status == "converged" and flat.value == 1.0 + 1e-3 + 1e-9


@pytest.mark.parametrize("bad", [[1.0, 2.0], [1.0, np.nan, 2.0], [[1.0, 2.0, 3.0]]])
def test_extrapolate_rejects_bad_sequences(bad):
    with pytest.raises(ValueError, match="values must be"):
        cv.extrapolate(bad)


def test_order_rejects_a_bad_ratio():
    with pytest.raises(ValueError, match="ratio"):
        cv.observed_order(1, 2, 3, ratio=1.0)


def test_refined_numerics():
    n, opts = cv.refined_numerics("nodes", 2)
    assert n.nodes == 4 * Numerics().nodes and n.dt is None and opts == {}
    n, opts = cv.refined_numerics("dt", 3, scheme="paper")
    assert n.dt == pytest.approx(DEFAULT_DT["paper"] / 8) and opts == {}
    assert n.nodes == Numerics().nodes
    g, opts = cv.refined_numerics("dt", 1, scheme="godunov")
    assert g.dt == pytest.approx(DEFAULT_DT["godunov"] / 2)
    assert opts == {"cfl": pytest.approx(0.25)}  # the scheme option, halved with dt
    assert cv.refined_numerics("dt", 2, scheme="godunov", options={"cfl": 0.4})[1]["cfl"] == 0.1
    assert cv.refined_numerics("dt", 0, scheme="godunov")[0].dt == DEFAULT_DT["godunov"]
    with pytest.raises(ValueError, match="parameter"):
        cv.refined_numerics("cells", 1)


def test_converged_needs_every_level_valid_and_the_last_two_agreeing():
    assert cv.converged([1.0, 1.01, 1.0101], [True] * 3)
    assert not cv.converged([1.0, 1.01, 1.03], [True] * 3)  # the last two differ by 2 %
    # the finer level folds: the coarser levels agree perfectly, but that is no convergence
    assert not cv.converged([1.0, 1.0, 1.0], [True, True, False])
    with pytest.raises(ValueError, match="two or more levels"):
        cv.converged([1.0], [True])


def test_a_run_that_folds_at_the_finest_level_is_not_converged():
    # the pinned paper scheme under the sliding law, case 3 at 1024 m/s: valid at 64 and 128
    # nodes (1.3 % apart), folded at 256; the summary must not call it converged
    runs = cv.refinement_runs(
        3,
        [1024.0],
        parameter="nodes",
        levels=3,
        scheme="paper",
        base=Numerics(nodes=64, dt=1.25e-7),
        law="sliding",
        junction="pinned",
    )
    assert runs["valid"].tolist() == [True, True, False]
    assert runs["reason"].iloc[-1] == "folded contour"
    table = cv.summarize(runs, rtol=0.5)  # even a loose tolerance: the finest level is invalid
    assert not table["all_valid"].any() and not table["converged"].any()


def test_summarize_on_synthetic_runs():
    # two velocities, three levels of dt with a second-order error in depth and none in mass loss
    rows = []
    for level in range(3):
        for v, exact in ((500.0, 0.3), (900.0, 0.8)):
            rows.append(
                {
                    "case": 3,
                    "scheme": "godunov",
                    "parameter": "dt",
                    "level": level,
                    "striking_velocity_m_s": v,
                    "depth_m": exact * (1 + 1e-3 * 4.0**-level),
                    "mass_loss": 0.02,
                }
            )
    s = cv.summarize(pd.DataFrame(rows))
    depth = s[s["quantity"] == "depth_m"].set_index("striking_velocity_m_s")
    assert np.allclose(depth["observed_order"], 2.0)
    assert np.allclose(depth.loc[[500.0, 900.0], "reference_value"], [0.3, 0.8])
    assert np.allclose(depth["default_rel_error"], 1e-3)
    loss = s[s["quantity"] == "mass_loss"]
    assert (loss["status"] == "converged").all() and np.allclose(loss["default_rel_error"], 0.0)


def test_refinement_runs_level0_is_the_default_run():
    import replicate as rp
    from replicate.cases import case

    runs = cv.refinement_runs(5, [400.0], parameter="dt", levels=3)
    c = case(5)
    res = rp.simulate(c.projectile, c.target, 400.0, forcing=c.forcing)
    first = runs[runs["level"] == 0].iloc[0]
    assert first["depth_m"] == res.depth and first["mass_loss"] == res.mass_loss
    finer = runs[runs["level"] == 2].iloc[0]
    assert finer["steps"] > first["steps"]
    # the refined run converges towards the exact law of Eq. (4)
    exact = rp.mass_loss_exact(400.0, c.projectile, c.target)
    assert abs(finer["mass_loss"] - exact) < abs(first["mass_loss"] - exact)


def test_default_error_adds_both_parameters():
    summary = pd.DataFrame(
        [
            {
                "case": 3,
                "scheme": "godunov",
                "parameter": p,
                "striking_velocity_m_s": 600.0,
                "quantity": "depth_m",
                "default_rel_error": e,
                "status": st,
                "all_valid": True,
            }
            for p, e, st in (("dt", 1e-4, "asymptotic"), ("nodes", 3e-4, "converged"))
        ]
    )
    from analysis.convergence_study import default_error  # the procedure chapter's

    out = default_error(summary)
    assert out["rel_error_bound"].iloc[0] == pytest.approx(4e-4)
    assert bool(out["asymptotic"].iloc[0])
