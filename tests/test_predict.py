"""Predictions for a table of the user's own shots, the closed forms behind them, to_dict and the
nose plot. The shots of tests/fixtures/own_shots.csv are made-up inputs, not data."""

import json
import math
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import replicate as rp
from replicate import data
from replicate.closed_form import crater_exit_velocity, forrestal_depth, li_chen_depth
from replicate.predict import (
    MASS_TESTED_MAX,
    MODELS,
    PRESETS,
    S_FIT_FC_MPA,
    V_TESTED_MAX,
    RangeWarning,
    error_summary,
    predict,
)

SHOTS = Path(__file__).parent / "fixtures" / "own_shots.csv"

# One made-up shot for the closed forms: 0.5 kg, 20 mm, CRH 3, into 40 MPa, 2300 kg/m^3.
M, D, PSI, FC, RHO = 0.5, 0.020, 3.0, 40e6, 2300.0
SHOT = {"mass": M, "diameter": D, "crh": PSI, "strength": FC, "density": RHO}


def li_chen_by_hand(v):
    """Li and Chen (2003), typed out from the paper's formulae, with S f_c = 82.6 f_c^-0.544 f_c."""
    s_fc = 82.6 * (FC / 1e6) ** -0.544 * FC
    n_star = (8 * PSI - 1) / (24 * PSI**2)
    k = 0.707 + math.sqrt(4 * PSI - 1) / 2  # h/d = sqrt(4 psi - 1) / 2 for the sharp ogive
    big_i, big_n = M * v**2 / (s_fc * D**3), M / (n_star * RHO * D**3)
    if big_i <= k * math.pi / 4:
        return D * math.sqrt(
            (1 + k * math.pi / (4 * big_n)) / (1 + big_i / big_n) * 4 * k * big_i / math.pi
        )
    return D * (
        2 * big_n / math.pi * math.log((1 + big_i / big_n) / (1 + k * math.pi / (4 * big_n))) + k
    )


@pytest.mark.parametrize("v", [80.0, 800.0])  # the crater branch and the tunnel branch
def test_li_chen_matches_the_formula_worked_by_hand(v):
    assert li_chen_depth(velocity=v, **SHOT) == pytest.approx(li_chen_by_hand(v), rel=1e-12)


def test_li_chen_branches_meet_at_x_over_d_equal_k():
    s_fc = rp.Forcing.forrestal(rp.Target(RHO, FC)).A
    k = 0.707 + math.sqrt(4 * PSI - 1) / 2
    v_k = math.sqrt(k * math.pi / 4 * s_fc * D**3 / M)  # I = k pi / 4
    below, above = li_chen_depth(velocity=[v_k * (1 - 1e-9), v_k * (1 + 1e-9)], **SHOT)
    assert below == pytest.approx(k * D, rel=1e-7) and above == pytest.approx(k * D, rel=1e-7)
    assert below < above


def test_forrestal_depth_from_its_quantities_equals_from_a_projectile_and_the_formula():
    c = rp.case(3)
    p, t = c.projectile, c.target
    v = np.array([150.0, 800.0])
    by_quantities = forrestal_depth(
        velocity=v,
        mass=p.mass,
        diameter=p.diameter,
        crh=p.crh,
        strength=t.strength,
        density=t.density,
    )
    np.testing.assert_allclose(by_quantities, forrestal_depth(p, t, v), rtol=1e-14)
    a, n, s_fc = p.radius, (8 * 3 - 1) / (24 * 9), 82.6 * 63**-0.544 * 63e6
    v1sq = (p.mass * 800**2 - 4 * math.pi * a**3 * s_fc) / (p.mass + 4 * math.pi * a**3 * n * 2300)
    by_hand = p.mass / (2 * math.pi * a**2 * 2300 * n) * math.log1p(n * 2300 * v1sq / s_fc) + 4 * a
    assert by_quantities[1] == pytest.approx(by_hand, rel=1e-12)


def test_crater_exit_velocity_balances_the_crater_energy():
    m, depth, f0, f1, f2, vs = 0.5, 0.04, 1.0e5, 30.0, 0.5, 900.0
    v1 = crater_exit_velocity(m, depth, f0, f1, f2, vs)
    assert v1 > 0
    assert m * (vs**2 - v1**2) == pytest.approx(depth * (f0 + f1 * v1 + f2 * v1**2), rel=1e-12)
    assert crater_exit_velocity(m, depth, f0, f1, f2, 10.0) == 0.0  # stops in the crater


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"forcing": rp.Forcing(A=5e8, B=10.0, C=2300.0)}, r"forcing.B must be 0"),
        ({"mass": 1.0}, r"either as a Projectile or as mass, diameter, crh"),
    ],
)
def test_forrestal_depth_refuses_what_it_cannot_use(kwargs, error):
    c = rp.case(3)
    with pytest.raises(ValueError, match=error):
        forrestal_depth(c.projectile, c.target, 800.0, **kwargs)


def read_shots():
    return pd.read_csv(SHOTS)


def run_predict(shots, **kwargs):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = predict(shots, **kwargs)
    return out, [str(w.message) for w in caught if w.category is RangeWarning]


def test_predict_columns_values_and_carried_columns():
    shots = read_shots()
    out, _ = run_predict(shots, models=list(MODELS))
    assert list(out.columns[: len(shots.columns)]) == list(shots.columns)
    assert list(out["note"]) == list(shots["note"])  # an unknown column is carried through
    first = shots.iloc[1]  # 1.2 kg, 30 mm, CRH 4, 90 MPa, Moh 5, yield and density defaulted
    p = rp.Projectile(1.2, 0.030, 4.0, 0.280, 7850.0, 1481e6)
    t = rp.Target(2400.0, 90e6, 5.0)
    row = out.iloc[1]
    assert row["forrestal_depth_mm"] == pytest.approx(1e3 * forrestal_depth(p, t, 900.0), rel=1e-12)
    assert row["li_chen_depth_mm"] == pytest.approx(1e3 * li_chen_depth(p, t, 900.0), rel=1e-12)
    tunnel = rp.rigid_depth(p, rp.Forcing.forrestal(t), 900.0)
    assert row["tunnel_depth_mm"] == pytest.approx(1e3 * tunnel, rel=1e-12)
    assert row["abrasion_depth_mm"] == pytest.approx(
        1e3 * rp.simulate(p, t, float(first["velocity_m_s"])).tip_depth, rel=1e-12
    )
    assert row["abrasion_depth_low_mm"] == row["abrasion_depth_high_mm"] == row["abrasion_depth_mm"]
    crater = rp.simulate(p, t, 900.0, crater=True).tip_depth
    assert row["abrasion_crater_depth_mm"] == pytest.approx(1e3 * crater, rel=1e-12)
    assert out["abrasion_valid"].all() and set(out["abrasion_reason"]) == {"stopped"}


def test_unknown_moh_gives_the_band_and_the_design_preset_takes_the_deepest():
    out, _ = run_predict(read_shots())
    row = out.iloc[0]  # Moh missing
    assert math.isnan(row["abrasion_depth_mm"])
    p = rp.Projectile(0.5, 0.020, 3.0, 0.200, 7850.0, 1400e6)
    ends = [rp.simulate(p, rp.Target(2300.0, 40e6, moh), 600.0).tip_depth for moh in (7.0, 3.0)]
    assert [row["abrasion_depth_low_mm"], row["abrasion_depth_high_mm"]] == pytest.approx(
        [1e3 * e for e in ends], rel=1e-12
    )
    cols = ["tunnel_depth_mm", "forrestal_depth_mm", "abrasion_depth_high_mm"]
    assert PRESETS["design"] == ("tunnel", "forrestal", "abrasion")
    np.testing.assert_array_equal(out["recommended_depth_mm"], out[cols].max(axis=1))
    names = [c.removesuffix("_depth_high_mm").removesuffix("_depth_mm") for c in cols]
    assert list(out["recommended_model"]) == [names[i] for i in np.argmax(out[cols].to_numpy(), 1)]
    assert "recommended_depth_mm" not in run_predict(read_shots(), preset=None)[0]


def test_range_warnings_once_each_and_per_row_codes():
    out, caught = run_predict(read_shots())
    assert list(out["warnings"]) == ["density;moh", "yield;density;fc", "density;velocity"]
    for start in ("f_c outside 13.5-62.8 MPa", "Mohs hardness unknown", "striking velocity above"):
        assert sum(m.startswith(start) for m in caught) == 1, caught
    assert any(
        m.startswith("projectile_density_kg_m3 missing") and "(rows 1, 2, 3)" in m for m in caught
    )


def test_heavy_projectiles_are_warned_about():
    heavy = read_shots().iloc[:1].assign(mass_kg=13.0, diameter_mm=76.2, length_mm=530)
    out, caught = run_predict(heavy, models=["forrestal"], preset=None)
    assert out["warnings"].iloc[0] == "density;mass"
    assert any(m.startswith("projectile mass above 5 kg") for m in caught)


def test_fitted_and_tested_ranges_are_those_of_the_data():
    shots = data.load("shots")
    assert V_TESTED_MAX == shots["striking_velocity_m_s"].max()
    masses = shots["projectile_mass_kg"]
    assert masses[masses < MASS_TESTED_MAX].max() < MASS_TESTED_MAX < masses.max()
    fc = shots.loc[shots["reference_key"] == "forrestal1996", "target_strength_Pa"] / 1e6
    assert S_FIT_FC_MPA == pytest.approx((fc.min(), fc.max()), rel=1e-12)


def test_error_summary_by_hand():
    out, _ = run_predict(read_shots(), models=["tunnel"], preset=None)
    s = error_summary(out).set_index("column")
    errors = [100 * (out.loc[i, "tunnel_depth_mm"] / m - 1) for i, m in ((0, 500.0), (2, 1800.0))]
    assert s.loc["tunnel_depth_mm", "n"] == 2
    assert s.loc["tunnel_depth_mm", "mean_abs_error_pct"] == pytest.approx(np.mean(np.abs(errors)))
    assert s.loc["tunnel_depth_mm", "bias_pct"] == pytest.approx(np.mean(errors))


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda d: d.drop(columns=["crh", "fc_MPa"]), r"missing required column\(s\) crh, fc_MPa"),
        (lambda d: d.assign(crh=["3", "x", "3"]), r"column crh, row 2: 'x' is not a finite number"),
        (lambda d: d.assign(mass_kg=[0.5, None, 0.5]), r"column mass_kg, row 2: is missing"),
        (lambda d: d.assign(moh=[-1, 5, 7]), r"column moh, row 1: '-1' is not"),
        (lambda d: d.assign(diameter_mm=[20, 30, 2e4]), r"row 3: diameter 20 m"),
        (lambda d: d.assign(velocity_m_s=[600, 9000, 1500]), r"row 2: velocity_m_s 9000"),
    ],
)
def test_bad_tables_name_column_and_row(change, message):
    with pytest.raises(ValueError, match=message):
        predict(change(read_shots()), models=["tunnel"], preset=None)


def test_a_run_that_cannot_start_names_row_and_model():
    with pytest.raises(ValueError, match=r"row 1, model abrasion: dt 0.01 s is too large"):
        predict(read_shots(), models=["abrasion"], numerics=rp.Numerics(dt=0.01))
    with pytest.raises(ValueError, match=r"shots has no rows"):
        predict(read_shots().iloc[:0])


def test_bad_models_and_presets():
    with pytest.raises(ValueError, match=r"models must be among .* got 'magic'"):
        predict(read_shots(), models=["magic"])
    with pytest.raises(ValueError, match=r"preset must be one of design or None"):
        predict(read_shots(), preset="safe")
    with pytest.raises(TypeError, match=r"shots must be a pandas DataFrame"):
        predict(SHOTS)


def test_to_dict_is_json_with_units_in_the_keys():
    c = rp.case(3)
    res = rp.simulate(c.projectile, c.target, 800.0, forcing=c.forcing, crater=True)
    d = res.to_dict(history=True)
    assert json.loads(json.dumps(d)) == d
    assert d["depth_m"] == res.depth and d["valid"] is True and d["reason"] == "stopped"
    assert d["inputs"]["projectile"]["diameter_m"] == 0.0203
    assert d["inputs"]["forcing"]["A_Pa"] == 540e6 and d["inputs"]["crater"] is True
    assert d["inputs"]["target"]["density_kg_m3"] == 2300.0
    assert len(d["history"]["t_s"]) == len(res.t) and d["nose"]["r_m"] == res.nose.r.tolist()
    assert "history" not in res.to_dict()


def test_plot_nose_draws_both_contours_mirrored_in_mm():
    import matplotlib

    matplotlib.use("Agg")
    c = rp.case(3)
    res = rp.simulate(c.projectile, c.target, 1000.0, forcing=c.forcing)
    ax = rp.plot_nose(res)
    initial, final = ax.get_lines()[:2]
    assert np.max(initial.get_ydata()) == pytest.approx(1e3 * c.projectile.radius)
    assert np.min(initial.get_ydata()) == pytest.approx(-1e3 * c.projectile.radius)
    assert np.max(final.get_xdata()) == pytest.approx(1e3 * res.nose.h[-1])
    with pytest.raises(TypeError, match="result must be a replicate.Result"):
        rp.plot_nose(c)


def test_importing_replicate_does_not_import_matplotlib():
    code = "import sys, replicate; print('matplotlib' in sys.modules)"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "False"
