"""Tests of analysis.studies (validation, peer_laws, friction, sensitivity) and analysis.figures.beyond.

Every expected value comes from an independent package function (simulate, sweep, rigid_depth,
forrestal_depth, mass_loss_eq1/eq2) or from an analytic formula, never from a stored run.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from analysis.figures import beyond
from analysis.studies import friction, peer_laws, sensitivity, validation
from figure_helpers import book_png_width

import replicate as rp
from replicate import data
from replicate.cases import case

# the figures of the book are at most 7 in wide as the page shows them (1400 px at 200 dpi),
# else the page shrinks them and their text below the body text
MAX_PNG_PX = 1400


@pytest.fixture(scope="module")
def shots():
    return data.load("shots")


@pytest.fixture(scope="module")
def pred(shots):
    return validation.predict_shots(shots, paper_scheme=False)


def _solver_inputs(row, mohs=None):
    proj = rp.Projectile(
        mass=row["projectile_mass_kg"],
        diameter=row["projectile_diameter_m"],
        crh=row["crh"],
        length=row["projectile_length_m"],
        density=row["projectile_density_kg_m3"],
        yield_strength=row["projectile_yield_strength_Pa"],
    )
    targ = rp.Target(
        density=row["target_density_kg_m3"], strength=row["target_strength_Pa"], mohs=mohs
    )
    return proj, targ, rp.Forcing.forrestal(targ)


# ---------------------------------------------------------------------------------------------
# 1. predictive validation


def test_every_shot_has_a_row_and_every_flag_is_marked(shots, pred):
    assert len(pred) == len(shots) == 96
    assert list(pred["shot_id"]) == list(shots["shot_id"])
    assert (pred["model_input"] == "ok").all()
    decode = {v: k for k, v in validation.FLAG_CODES.items()}
    for flags, codes, mark in zip(shots["flags"].fillna(""), pred["flag_codes"], pred["mark"]):
        listed = [f for f in flags.split(";") if f]
        assert [decode[c] for c in codes] == listed
        assert (mark == "*") == any(f in listed for f in ("suspicious", "depth_saturation"))
    assert set(pred.loc[pred["mark"] == "*", "shot_id"]) == {"shot-246", "shot-247", "shot-261"}
    table = validation.shot_table(pred)
    assert len(table) == 96 and list(table["*"]) == list(pred["mark"])
    assert list(table["flags"]) == list(pred["flag_codes"])


def test_known_mohs_come_from_the_cases(shots, pred):
    for number in (3, 5):
        own = pred["paper_case"].eq(number).fillna(False).astype(bool)
        assert own.sum() == len(case(number).shots())
        assert (pred.loc[own, "mohs"] == case(number).target.mohs).all()
    same = pred["mohs_source"] == "same concrete as case 5"
    assert (pred.loc[same, "reference_key"] == "frew1998").all()
    assert pred.loc[pred["mohs_source"] == "unknown", "mohs"].isna().all()
    assert pred.loc[pred["mohs"].isna(), "depth_known_m"].isna().all()


@pytest.mark.parametrize("shot_id", ["shot-246", "shot-089", "shot-058", "shot-266"])
def test_predictions_equal_the_solver(shots, pred, shot_id):
    row = shots.set_index("shot_id").loc[shot_id]
    got = pred.set_index("shot_id").loc[shot_id]
    v = float(row["striking_velocity_m_s"])
    proj, targ, forcing = _solver_inputs(row)
    rigid = rp.simulate(proj, targ, v, forcing=forcing, abrasion=False).depth
    assert got["depth_rigid_m"] == pytest.approx(rigid, rel=1e-12)
    assert got["depth_rigid_m"] == pytest.approx(rp.rigid_depth(proj, forcing, v), rel=2e-3)
    assert got["depth_forrestal_m"] == pytest.approx(rp.forrestal_depth(proj, targ, v), rel=1e-12)
    for m in (3.0, 7.0):
        p2, t2, f2 = _solver_inputs(row, m)
        res = rp.simulate(p2, t2, v, forcing=f2)
        # a measured depth is the nose tip's: predictions are tip depths
        assert res.valid
        assert got[f"depth_moh{m:.0f}_m"] == pytest.approx(res.tip_depth, rel=1e-12)
        assert got[f"mass_loss_moh{m:.0f}"] == pytest.approx(res.mass_loss, rel=1e-12)
    assert got["err_rigid_pct"] == pytest.approx(100 * (rigid / row["depth_m"] - 1), rel=1e-12)
    if not math.isnan(got["mohs"]):
        assert got["depth_known_m"] == got[f"depth_moh{got['mohs']:.0f}_m"]


def test_band_error_and_intermediate_hardness(shots, pred):
    lo, hi, d = pred["band_low_m"], pred["band_high_m"], pred["depth_m"]
    inside = (d >= lo) & (d <= hi)
    assert (pred["in_band"] == inside).all()
    assert (pred.loc[inside, "err_band_pct"] == 0).all()
    out = ~inside
    nearest = np.where(d[out] > hi[out], hi[out], lo[out])
    assert np.allclose(pred.loc[out, "err_band_pct"], 100 * (nearest / d[out] - 1))
    row = shots.set_index("shot_id").loc["shot-239"]
    proj, targ, forcing = _solver_inputs(row, 5.0)
    mid = rp.simulate(proj, targ, float(row["striking_velocity_m_s"]), forcing=forcing).depth
    got = pred.set_index("shot_id").loc["shot-239"]
    assert got["depth_moh7_m"] < mid < got["depth_moh3_m"]


def test_paper_scheme_and_subset(shots):
    sub = shots[shots["set"] == "forrestal1996_62.8MPa_0.478kg"]
    res = validation.predict_shots(sub)
    assert len(res) == len(sub)
    row = sub.iloc[0]
    proj, targ, forcing = _solver_inputs(row, 7.0)
    paper = rp.simulate(
        proj, targ, float(row["striking_velocity_m_s"]), forcing=forcing, scheme="paper"
    )
    assert res["depth_paper_scheme_m"].iloc[0] == pytest.approx(paper.tip_depth, rel=1e-12)


def test_unbuildable_projectiles_are_kept_and_reported(shots):
    sub = shots.iloc[:3].copy()
    sub.loc[sub.index[0], "projectile_mass_kg"] = 0.01  # below the solid nose (0.087 kg)
    sub.loc[sub.index[1], "projectile_length_m"] = np.nan
    res = validation.predict_shots(sub, paper_scheme=False)
    assert len(res) == 3
    assert "mass must exceed" in res["model_input"].iloc[0]
    assert "missing" in res["model_input"].iloc[1]
    assert res["model_input"].iloc[2] == "ok"
    assert res[["depth_rigid_m", "depth_moh3_m", "depth_forrestal_m"]].iloc[:2].isna().all().all()
    summary = validation.error_summary(res, heavy_kg=None)
    assert (summary.loc[summary["group"] == "all", "n"] == 1).all()


def test_error_summary_matches_the_errors(pred):
    summary = validation.error_summary(pred)
    everything = summary[summary["group"] == "all"].set_index("model")
    for tag, name in validation.MODELS.items():
        err = pred[f"err_{tag}_pct"].dropna()
        if err.empty:
            assert name not in everything.index
            continue
        assert everything.loc[name, "n"] == len(err)
        assert everything.loc[name, "mean_abs_err_pct"] == pytest.approx(err.abs().mean())
        assert everything.loc[name, "max_abs_err_pct"] == pytest.approx(err.abs().max())
        assert everything.loc[name, "bias_pct"] == pytest.approx(err.mean())
    light = summary[summary["group"] == "all below 5 kg"]
    assert (light["n"] <= (pred["projectile_mass_kg"] < 5).sum()).all()
    per_series = summary[summary["model"] == validation.MODELS["rigid"]]
    assert per_series.loc[per_series["group"].isin(validation.SERIES.values()), "n"].sum() == 96
    sets = validation.set_table(pred)
    assert sets["n"].sum() == 96


def test_needed_resistance_reproduces_the_measured_depth(shots, pred):
    row = shots.set_index("shot_id").loc["shot-085"]
    got = pred.set_index("shot_id").loc["shot-085"]
    proj, _targ, forcing = _solver_inputs(row)
    scaled = rp.Forcing(A=forcing.A * got["A_needed_over_recipe"], B=0.0, C=forcing.C)
    assert rp.rigid_depth(proj, scaled, float(row["striking_velocity_m_s"])) == pytest.approx(
        row["depth_m"], rel=1e-9
    )


# ---------------------------------------------------------------------------------------------
# 2. peer laws


@pytest.mark.parametrize("number", [3, 5])
def test_q1_mapping_reproduces_eq1(number):
    c = case(number)
    p = peer_laws.eq1_p(c.c0, c.projectile, c.target)
    v = np.array([300.0, 800.0, 1300.0])
    res = rp.sweep(c.projectile, c.target, v, forcing=c.forcing, p=p, q=1.0)
    eq1 = rp.mass_loss_eq1(v, c0=c.c0)
    assert np.allclose(res["mass_loss"], -np.expm1(-eq1), rtol=1e-4)
    assert np.allclose(rp.mass_loss_eq2(v, c.projectile, c.target, p=p, q=1.0), eq1, rtol=1e-12)
    peer = peer_laws.peer_mass_loss((number,), v)
    eq1_rows = peer[peer["q"] == 1.0]
    assert np.allclose(eq1_rows["mass_loss"], res["mass_loss"], rtol=1e-12)
    assert np.allclose(eq1_rows["mass_loss_first_order"], eq1, rtol=1e-12)


@pytest.mark.parametrize("number", [3, 5])
def test_crossing_and_equal_mass_loss_velocities(number):
    c = case(number)
    vc = peer_laws.law_crossing_velocity(number)
    assert rp.mass_loss_eq1(vc, c0=c.c0) == pytest.approx(
        rp.mass_loss_eq2(vc, c.projectile, c.target), rel=1e-9
    )
    target = 0.03
    g = c.target.mohs * c.target.density / (2 * c.projectile.yield_strength)
    for p, q in ((rp.P_PAPER, rp.Q_PAPER), (peer_laws.eq1_p(c.c0, c.projectile, c.target), 1.0)):
        v = peer_laws.equal_mass_loss_velocity(number, p, q, target)
        analytic = math.sqrt((-math.log1p(-target) / p) ** (1 / q) / g)
        assert v == pytest.approx(analytic, rel=1e-4)


def test_equal_mass_loss_noses():
    out = peer_laws.equal_mass_loss_noses((5,), (0.02,))
    s = out["summary"]
    assert len(s) == 2 and np.allclose(s["mass_loss"], 0.02, rtol=1e-6)
    prof = out["profiles"]
    laws = [law for law in prof["law"].unique() if law != "intact"]
    h = [prof.loc[prof["law"] == law, "h_m"].to_numpy() for law in laws]
    assert s["max_profile_gap_m"].iloc[0] == pytest.approx(np.max(np.abs(h[0] - h[1])))
    c = case(5)
    row = s.iloc[0]
    res = rp.simulate(c.projectile, c.target, row["striking_velocity_m_s"], forcing=c.forcing)
    assert np.allclose(h[0], res.nose.h)
    peer = peer_laws.peer_mass_loss((5,), [400.0, 800.0])
    fig, fdata = beyond.fig_peer_laws(peer, out)
    plt.close(fig)
    assert np.allclose(fdata["profiles"]["h_m"], prof["h_m"])
    assert book_png_width(lambda: beyond.fig_peer_laws(peer, out)) <= MAX_PNG_PX


# ---------------------------------------------------------------------------------------------
# 3. friction


def test_friction_study():
    study = friction.friction_study((3,), (0.0, 0.1), (500.0, 1000.0), 1000.0)
    s = study["summary"]
    c = case(3)
    god = s[s["scheme"] == "godunov"]
    assert np.allclose(god["mass_loss"], god["mass_loss_exact"], rtol=1e-4)
    assert np.allclose(s.loc[s["friction"] == 0, ["depth_ratio", "depth_rigid_ratio"]], 1.0)
    paper = s[(s["scheme"] == "paper") & (s["friction"] == 0.1)]
    assert (paper["depth_ratio"] < 1).all() and (paper["depth_rigid_ratio"] < 1).all()
    one = paper[paper["striking_velocity_m_s"] == 1000.0].iloc[0]
    ref = rp.simulate(
        c.projectile, c.target, 1000.0, forcing=c.forcing, friction=0.1, scheme="paper"
    )
    assert one["depth_m"] == pytest.approx(ref.depth, rel=1e-12)
    rigid = rp.simulate(
        c.projectile,
        c.target,
        1000.0,
        forcing=c.forcing,
        friction=0.1,
        scheme="paper",
        abrasion=False,
    )
    assert one["depth_rigid_m"] == pytest.approx(rigid.depth, rel=1e-12)
    conv = friction.friction_convergence(3, 1000.0, (0.1,), (64,), ("paper",))
    ref64 = rp.simulate(
        c.projectile,
        c.target,
        1000.0,
        forcing=c.forcing,
        friction=0.1,
        scheme="paper",
        numerics=rp.Numerics(nodes=64),
    )
    assert conv["depth_m"].iloc[0] == pytest.approx(ref64.depth, rel=1e-12)
    fig, fdata = beyond.fig_friction(study, conv)
    plt.close(fig)
    assert fdata["summary"].equals(s)
    assert book_png_width(lambda: beyond.fig_friction(study, conv)) <= MAX_PNG_PX


# ---------------------------------------------------------------------------------------------
# 4. sensitivity


def test_elasticities_against_analytic_values():
    v = 300.0
    el = sensitivity.elasticities((5,), v, steps=(0.01, 0.02), schemes=("godunov",))
    one = el[el["step"] == 0.01].set_index("input")
    c = case(5)
    u = rp.mass_loss_eq2(v, c.projectile, c.target)
    e_p = u * math.exp(-u) / -math.expm1(-u)  # d ln(1 - exp(-p X^q)) / d ln p
    assert 0.99 < e_p < 1.0  # small mass loss: ~1
    assert one.loc["p", "elasticity_mass_loss"] == pytest.approx(e_p, abs=1e-3)
    assert one.loc["Moh", "elasticity_mass_loss"] == pytest.approx(rp.Q_PAPER * e_p, abs=1e-3)
    x = u / rp.P_PAPER
    assert one.loc["q", "elasticity_mass_loss"] == pytest.approx(
        rp.Q_PAPER * math.log(x ** (1 / rp.Q_PAPER)) * e_p, abs=1e-3
    )
    for name in ("A", "C", "CRH", "d", "m", "mu"):
        assert abs(one.loc[name, "elasticity_mass_loss"]) < 1e-3
    # at 300 m/s the abrasion barely touches the depth: the rigid closed form's elasticities hold
    y = c.projectile.nose_factor * c.forcing.C * v**2 / c.forcing.A
    assert one.loc["A", "elasticity_depth"] == pytest.approx(
        -y / ((1 + y) * math.log1p(y)), abs=0.01
    )
    assert one.loc["m", "elasticity_depth"] == pytest.approx(1.0, abs=0.01)
    two = el[el["step"] == 0.02].set_index("input")
    assert np.allclose(one["elasticity_depth"], two["elasticity_depth"], atol=5e-3)
    assert one.loc["mu", "base_value"] == 0.1 and one.loc["p", "base_value"] == rp.P_PAPER
    fig, fdata = beyond.fig_sensitivity(el)
    plt.close(fig)
    plotted = fdata[fdata["panel"].str.contains("mass loss")].set_index("input")["elasticity"]
    assert np.allclose(plotted.loc[one.index], one["elasticity_mass_loss"])
    assert book_png_width(lambda: beyond.fig_sensitivity(el)) <= MAX_PNG_PX


def test_mass_loss_elasticity_exact_is_the_derivative():
    c = case(3)
    v, h = 1000.0, 1e-5
    values = sensitivity.base_inputs(3)

    def ml(p):
        return rp.mass_loss_exact(v, c.projectile, c.target, p=p)

    numeric = (math.log(ml(values["p"] * (1 + h))) - math.log(ml(values["p"] * (1 - h)))) / (
        math.log1p(h) - math.log1p(-h)
    )
    assert sensitivity.mass_loss_elasticity_exact("p", 3, v, values) == pytest.approx(
        numeric, rel=1e-6
    )
    assert sensitivity.mass_loss_elasticity_exact("A", 3, v, values) == 0.0


# ---------------------------------------------------------------------------------------------
# figures of part 1


def test_parity_figure_data(pred):
    fig, fdata = beyond.fig_parity(pred)
    plt.close(fig)
    assert len(fdata) == 3 * 96
    a = fdata[fdata["panel"].str.startswith("(a)")].set_index("shot_id")
    assert np.allclose(a.loc[pred["shot_id"], "predicted_depth_m"], pred["depth_rigid_m"])
    b = fdata[fdata["panel"].str.startswith("(b)")].set_index("shot_id").loc[pred["shot_id"]]
    known = pred["mohs"].notna().to_numpy()
    assert np.allclose(
        b["predicted_depth_m"].to_numpy()[known], pred["depth_known_m"].to_numpy()[known]
    )
    assert np.allclose(b["band_low_m"].to_numpy()[~known], pred["band_low_m"].to_numpy()[~known])
    assert (
        b["band_low_m"].to_numpy()[known].size == 0
        or np.isnan(b["band_low_m"].to_numpy()[known]).all()
    )
    assert int(fdata["marked"].sum()) == 3 * 3
    assert book_png_width(lambda: beyond.fig_parity(pred)) <= MAX_PNG_PX


def test_depth_curves_figure_data(pred):
    name = "forrestal1996_62.8MPa_0.478kg"
    curves = validation.velocity_curves({name: (400.0, 1000.0)}, points=3)
    fig, fdata = beyond.fig_depth_curves(pred, curves)
    plt.close(fig)
    assert fdata["curves"] is curves
    row = data.load("shots").set_index("set").loc[name].iloc[0]
    proj, targ, forcing = _solver_inputs(row, 7.0)
    v = np.linspace(400.0, 1000.0, 3)
    ref = rp.sweep(proj, targ, v, forcing=forcing)
    got = curves[curves["model"] == "procedure, abrasion, Moh 7"]["depth_m"].to_numpy()
    assert np.allclose(got, ref["tip_depth_m"])
    paper = curves[curves["model"].str.startswith("paper scheme")]
    ref = rp.sweep(proj, targ, v, forcing=forcing, scheme="paper")
    assert np.allclose(paper["depth_m"], ref["tip_depth_m"].where(ref["valid"]), equal_nan=True)
    assert len(fdata["shots"]) == (pred["set"] == name).sum()
    # the book's four sets, drawn from these curves (only the layout is checked here)
    more = pd.concat([curves.assign(set=s) for s in validation.CURVE_SETS], ignore_index=True)
    assert book_png_width(lambda: beyond.fig_depth_curves(pred, more)) <= MAX_PNG_PX
