"""Tests of analysis.studies.verdict: the depth verdict of the paper's cases.

Expected values come from independent package functions (rigid_depth, forrestal_depth, sweep) or
from the definitions of the statistics, never from a stored run.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from analysis.studies import verdict as vd

import replicate as rp
from replicate.adapters import depth_flagged
from replicate.cases import all_cases, case

CLOSED = {"rigid": {"abrasion": False}, "Forrestal (crater)": None}


@pytest.fixture(scope="module")
def result():
    return vd.verdict((3,), models=CLOSED)


def test_predict_matches_the_closed_forms():
    c = case(3)
    v = np.array([400.0, 800.0, 1200.0])
    forr = vd.predict(None, c.projectile, c.target, v, c.forcing)
    assert np.allclose(
        forr["tip_depth_m"], rp.forrestal_depth(c.projectile, c.target, v, forcing=c.forcing)
    )
    assert forr["valid"].all()
    rigid = vd.predict({"abrasion": False}, c.projectile, c.target, v, c.forcing)
    assert np.allclose(rigid["tip_depth_m"], rp.rigid_depth(c.projectile, c.forcing, v), rtol=1e-3)


def test_predict_uses_the_tip_depth_not_the_body_displacement():
    c = case(3)
    v = [1024.0]
    worn = vd.predict({"scheme": "godunov"}, c.projectile, c.target, v, c.forcing)
    runs = rp.sweep(c.projectile, c.target, v, forcing=c.forcing)
    assert worn["tip_depth_m"].iloc[0] == runs["tip_depth_m"].iloc[0]
    assert worn["tip_depth_m"].iloc[0] < runs["depth_m"].iloc[0]


@pytest.mark.parametrize("model", [None, {"abrasion": False}])
def test_fit_A_recovers_the_A_that_made_the_depths(model):
    c = case(5)
    v = np.array([450.0, 650.0, 820.0])
    truth = rp.Forcing(A=610e6, C=c.forcing.C)
    depths = vd.predict(model, c.projectile, c.target, v, truth)["tip_depth_m"].to_numpy()
    fitted = vd.fit_A(model, c.projectile, c.target, v, depths, c.forcing)
    assert fitted == pytest.approx(610e6, rel=2e-3)


def test_fit_A_rejects_mismatched_data():
    c = case(5)
    with pytest.raises(ValueError, match="depths_m"):
        vd.fit_A(None, c.projectile, c.target, [400.0, 500.0], [0.3], c.forcing)


def test_summary_is_the_statistics_of_the_errors(result):
    c = case(3)
    shots = c.shots()
    v, depth = shots["striking_velocity_m_s"].to_numpy(), shots["depth_m"].to_numpy()
    masks = {
        "all shots": np.ones(len(shots), bool),
        "unflagged shots": ~depth_flagged(shots).to_numpy(),
        f"Vs > {vd.FAST:.0f} m/s": v > vd.FAST,
    }
    assert set(result["model"]) == set(CLOSED) and set(result["forcing"]) == set(vd.FORCINGS)
    assert set(result["subset"]) == set(masks) == set(vd.SUBSETS)
    for _, row in result.iterrows():
        forcing = rp.Forcing(A=row["A_Pa"], B=c.forcing.B, C=c.forcing.C)
        pred = vd.predict(CLOSED[row["model"]], c.projectile, c.target, v, forcing)
        err = 100 * (pred["tip_depth_m"].to_numpy() / depth - 1)[masks[row["subset"]]]
        assert row["n"] == err.size and row["n_invalid"] == 0
        assert row["mean_abs_err_pct"] == pytest.approx(np.abs(err).mean(), rel=1e-12)
        assert row["bias_pct"] == pytest.approx(err.mean(), rel=1e-12)


def test_refit_improves_the_fit_on_the_slow_shots(result):
    c = case(3)
    slow = c.shots()[c.shots()["striking_velocity_m_s"] <= vd.FIT_MAX_VELOCITY]
    v, depth = slow["striking_velocity_m_s"].to_numpy(), slow["depth_m"].to_numpy()
    for model, options in CLOSED.items():
        a = result[result["model"] == model].groupby("forcing")["A_Pa"].unique()
        assert a[vd.FORCINGS[0]][0] == c.forcing.A
        sq = {}
        for f in vd.FORCINGS:
            forcing = rp.Forcing(A=a[f][0], B=c.forcing.B, C=c.forcing.C)
            tip = vd.predict(options, c.projectile, c.target, v, forcing)["tip_depth_m"]
            sq[f] = float(np.sum((tip.to_numpy() / depth - 1) ** 2))
        assert sq[vd.FORCINGS[1]] <= sq[vd.FORCINGS[0]]


def test_invalid_runs_are_left_out(monkeypatch):
    real = vd.predict

    def one_invalid(model, *args, **kw):
        out = real(model, *args, **kw).copy()
        out.loc[out.index[-1], "valid"] = False
        return out

    monkeypatch.setattr(vd, "predict", one_invalid)
    res = vd.verdict((3,), models={"rigid": {"abrasion": False}})
    allrow = res[res["subset"] == "all shots"]
    assert (allrow["n"] == len(case(3).shots()) - 1).all() and (allrow["n_invalid"] == 1).all()
    assert (
        vd.table(res).iloc[0, 0].endswith(f"({len(case(3).shots()) - 1} of {len(case(3).shots())})")
    )


def test_table_has_one_row_per_model_and_one_column_per_case_and_subset(result):
    t = vd.table(result)
    assert list(t.index) == list(CLOSED)
    assert len(t.columns) == len(vd.SUBSETS)  # case 3 has flagged shots: no subset is dropped
    s = result
    row = s[
        (s["subset"] == "all shots") & (s["forcing"] == vd.FORCINGS[0]) & (s["model"] == "rigid")
    ]
    assert t.iloc[0, 0] == f"{row['mean_abs_err_pct'].iloc[0]:.1f} / {row['bias_pct'].iloc[0]:+.1f}"
    five = vd.table(vd.verdict((5,), models={"rigid": {"abrasion": False}}))
    assert len(five.columns) == len(vd.SUBSETS) - 1  # case 5 has no flagged shot


def test_variants_are_solver_options():
    # sweep takes each scheme's options as keywords: a tiny sweep per variant proves each is
    # accepted (an unknown option is refused with a TypeError) and gives a valid run
    c = case(3)
    for label, options in {**vd.MODELS, **vd.VARIANTS}.items():
        if options is None:
            continue
        runs = rp.sweep(c.projectile, c.target, [300.0], forcing=c.forcing, **options)
        assert runs["valid"].all(), label


def synthetic_summary(best: dict) -> pd.DataFrame:
    """A verdict summary (the columns :func:`vd.verdict` gives) with made-up errors: in each case,
    forcing and subset the model ``best[case]`` has the smallest error of the runs that are
    valid, and a model without a valid run (n = 0) the smallest of all."""
    rows = []
    for n in (3, 5):
        for forcing in vd.FORCINGS:
            for subset in vd.SUBSETS:
                for i, model in enumerate([*vd.MODELS, "no valid run"]):
                    err = 1.0 if model == best[n] else 0.5 if model == "no valid run" else 5.0 + i
                    valid = 0 if model == "no valid run" else 3
                    rows.append(
                        {"case": n, "forcing": forcing, "model": model, "A_Pa": 5e8}
                        | {"subset": subset, "n_invalid": 3 - valid, "n": valid}
                        | {"mean_abs_err_pct": err, "bias_pct": -err}
                    )
    return pd.DataFrame(rows)


def test_best_models_and_the_glance_table():
    from analysis import summary as sm

    s = synthetic_summary({3: "paper scheme", 5: "rigid"})
    best = sm.best_models(s, vd.FORCINGS[0])
    assert best.to_dict() == {3: "paper scheme", 5: "rigid"}
    # a convergence map in which the paper scheme does not converge above 800 m/s for case 3
    v = np.array([200.0, 500.0, 800.0, 1100.0])
    cmap = pd.DataFrame(
        [
            {
                "case": n,
                "scheme": s,
                "striking_velocity_m_s": x,
                "converged": not (n == 3 and s == "paper" and x > 800),
            }
            for n in (3, 5)
            for s in ("godunov", "paper")
            for x in v
        ]
    )
    numbers = {c.number: sm.case_numbers(c, cmap) for c in all_cases()}
    glance = sm.at_a_glance(s, numbers)
    assert list(glance["key"]) == list(sm.CLAIMS)
    assert list(glance.columns) == ["key", "claim", "paper", "replicated", "verdict"]
    row = glance.set_index("key")
    assert "paper's scheme" in row.loc["mass_law", "replicated"]
    assert "(to 800 m/s)" in row.loc["mass_law", "replicated"].split("case 5")[0]
    assert "(to " not in row.loc["mass_law", "replicated"].split("case 5")[1]
    assert row.loc["eq2_data", "verdict"] == "not testable"
    assert row.loc["one_model", "verdict"] == "does not hold"
    assert "case 3: paper's scheme (1 %); case 5: rigid (1 %)" in row.loc["one_model", "replicated"]
    same = synthetic_summary({3: "rigid", 5: "rigid"})
    assert sm.at_a_glance(same, numbers).set_index("key").loc["one_model", "verdict"] == "holds"
    # "good agreement": the paper scheme's mean |error| within the criterion in both cases
    assert row.loc["depth", "verdict"] == "holds"  # case 5: 7 %
    far = s.assign(mean_abs_err_pct=s["mean_abs_err_pct"] + sm.GOOD_AGREEMENT)
    assert sm.at_a_glance(far, numbers).set_index("key").loc["depth", "verdict"] == "does not hold"
    # "a few percent": the verdict follows the criterion, scheme by scheme
    for paper, default, expected in (
        (
            0.5 * sm.artefact.FEW_PERCENT,
            2 * sm.artefact.FEW_PERCENT,
            "holds for the paper's scheme only",
        ),
        (0.5 * sm.artefact.FEW_PERCENT, 0.5 * sm.artefact.FEW_PERCENT, "holds"),
        (1.5 * sm.artefact.FEW_PERCENT, 2 * sm.artefact.FEW_PERCENT, "does not hold"),
        (np.nan, 0.5 * sm.artefact.FEW_PERCENT, "not testable"),
    ):
        for v in numbers.values():
            v["abrasion_effect"] = {"paper": paper, "godunov": default}
        row = sm.at_a_glance(s, numbers).set_index("key")
        assert row.loc["abrasion_effect", "verdict"] == expected, (paper, default)


def test_stable_rounds_floats_only():
    from analysis.headline import stable

    assert stable(8.078999336875443) == stable(8.078999336875441) == 8.079
    assert stable(np.float64(1.23456789e-7)) == 1.23457e-7
    assert stable(7) == 7 and isinstance(stable(7), int)
    assert stable("x") == "x" and stable(True) is True
