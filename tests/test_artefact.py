"""The "is it an artefact?" study and its figures (issue 13 items 1-5)."""

import matplotlib

matplotlib.use("Agg")


import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from analysis import headline
from analysis.figures.artefact import (
    hamiltonian_figure,
    html_table,
    noses_figure,
    rounded_noses_figure,
    rounded_tip_figure,
)
from analysis.studies import artefact as art
from figure_helpers import book_png_width

from replicate import procedure
from replicate.cases import case


@pytest.fixture(scope="module")
def variants():
    return art.variant_runs(case_numbers=(3,), nodes=(32, 64, 128))


def test_variants_follow_what_the_solver_offers():
    v = art.variants()
    rules, laws = procedure.TIP_RULES, procedure.LAWS
    assert list(v["scheme"]) == ["godunov"] * len(laws) + ["paper"] * len(rules)
    assert set(v.loc[v["scheme"] == "paper", "tip"]) == set(rules)
    assert set(v.loc[v["scheme"] == "godunov", "law"]) == set(laws)
    assert v["variant"].is_unique


def test_variant_runs_are_the_solver_runs(variants):
    runs = variants["runs"]
    assert len(runs) == 3 * len(art.variants())
    default = runs[(runs["variant"] == "default, Eq. (7)") & (runs["nodes"] == 64)].iloc[0]
    c = case(3)
    res = procedure.simulate(
        c.projectile, c.target, 1024.0, forcing=c.forcing, numerics=procedure.Numerics(nodes=64)
    )
    assert default["depth_m"] == res.depth and default["mass_loss"] == res.mass_loss
    assert default["abrasion_effect"] == pytest.approx(1 - res.depth / default["rigid_depth_m"])
    # the Godunov scheme removes Eq. (4)'s mass exactly and blunts the tip
    assert default["mass_loss"] == pytest.approx(default["mass_loss_exact"], rel=1e-3)
    assert default["nose_factor"] > 0.3 and default["tip_recession_m"] > 0.01
    noses = variants["noses"]
    sel = noses[(noses["variant"] == "default, Eq. (7)") & (noses["nodes"] == 64)]
    assert np.array_equal(sel["h_m"].to_numpy(), res.nose.h)


def test_settled_accepts_small_last_changes_only():
    assert art.settled([1.0, 1.5, 1.004], "erratic") is False
    assert art.settled([1.0, 1.5, 1.5 * (1 + 0.5 * art.TOLERANCE)], "erratic") is True
    assert art.settled([1.0, 1.1, 1.15], "converged") is True
    assert art.settled([1.0, 1.0, 1.0], "invalid") is False


def test_refinement_status():
    assert art.refinement_status([1.0, 1.1, 1.15], [True] * 3) == "converged"
    assert art.refinement_status([1.0, 1.1, 1.15], [True, False, True]) == "invalid"
    assert art.refinement_status([1.0, 1.5, 0.7], [True] * 3) == "erratic"
    # below the noise floor a trendless sequence has converged
    assert art.refinement_status([1.0, 1.0 + 1e-6, 1.0 - 1e-6], [True] * 3) == "converged"
    assert art.refinement_status([1.0, 1.0 + 1e-3, 1.0 - 1e-3], [True] * 3) == "erratic"


def test_summary_and_verdict(variants):
    s = art.summarize_refinement(variants["runs"], ["case", "variant"])
    assert len(s) == len(art.variants()) and s["converged"].dtype == bool
    # the reference is the extrapolation of the depths over the node counts
    g = variants["runs"][variants["runs"]["variant"] == "default, Eq. (7)"].sort_values("nodes")
    row = s[s["variant"] == "default, Eq. (7)"].iloc[0]
    assert row["depth_reference_m"] == pytest.approx(art.extrapolate(g["depth_m"].to_numpy()).value)
    assert row["effect_reference"] == pytest.approx(
        1 - row["depth_reference_m"] / row["rigid_depth_m"]
    )
    text = art.verdict(s)
    few = f"{100 * art.FEW_PERCENT:.0f} %"
    assert f"Converged variants whose depth stays within {few}" in text and "case 3" in text
    # the verdict counts only converged variants within FEW_PERCENT of the rigid depth
    fake = s.assign(converged=True, effect_reference=-0.01)
    assert f"rigid depth: {len(fake)} of {len(fake)}" in art.verdict(fake)
    fake = s.assign(converged=False)
    assert "rigid depth: 0 of 0" in art.verdict(fake) and "Not converged" in art.verdict(fake)


def test_rounded_tip_runs_small_rounding_changes_the_default_scheme_little():
    runs = art.rounded_tip_runs(case_numbers=(3,), radii=(0.0, 1e-4), nodes=(64,))
    god = runs[runs["scheme"] == "godunov"].set_index("tip_radius_m")
    assert god["valid"].all()
    assert abs(god.loc[1e-4, "depth_m"] / god.loc[0.0, "depth_m"] - 1) < 0.01
    # the rounded projectile's rigid depth is slightly shorter (larger nose factor)
    assert god.loc[1e-4, "rigid_depth_m"] < god.loc[0.0, "rigid_depth_m"]


def test_convergence_map_and_range():
    cmap = art.convergence_map(case_numbers=(5,), velocities_m_s=(300.0, 600.0), levels=3)
    assert set(cmap["scheme"]) == set(procedure.SCHEMES) and cmap["converged"].all()
    assert (cmap["depth_error"] <= art.TOLERANCE).all()
    r = headline.converged_range(cmap)
    assert (r["converged_to_m_s"] == 600.0).all() and r["first_failure_m_s"].isna().all()
    fake = cmap.assign(converged=[True, False] * (len(cmap) // 2))
    r = headline.converged_range(fake)
    assert (r["converged_to_m_s"] == 300.0).all() and (r["first_failure_m_s"] == 600.0).all()
    fake = cmap.assign(converged=False)
    assert headline.converged_range(fake)["converged_to_m_s"].isna().all()


def test_figures_draw_what_they_return(variants):
    fig, data = noses_figure(variants["runs"], variants["noses"], nodes=64)
    assert (data["nodes"] == 64).all() and len(data) == len(art.variants())
    assert len(fig.axes) == 1 and fig.get_figwidth() <= 7.0
    plt.close(fig)
    runs = art.rounded_tip_runs(case_numbers=(3,), radii=(0.0, 1e-3), nodes=(64,))
    fig, data = rounded_tip_figure(runs)
    assert data is runs and len(fig.axes) == 1
    plt.close(fig)


def test_figures_fit_seven_inches(variants):
    # wider than 7 in at 200 dpi, the page shrinks the PNG and its text below the body text
    runs = art.rounded_tip_runs(case_numbers=(3, 5), radii=(0.0, 2e-3), nodes=(64,))
    noses = art.rounded_tip_noses(3, radii=(0.0, 2e-3), nodes=32)
    draws = {
        "noses": lambda: noses_figure(variants["runs"], variants["noses"], nodes=64),
        "rounded tip": lambda: rounded_tip_figure(runs),
        "rounded noses": lambda: rounded_noses_figure(noses),
        "hamiltonian": lambda: hamiltonian_figure(3, velocities=(200.0, 600.0, 1000.0)),
    }
    widths = {name: book_png_width(draw) for name, draw in draws.items()}
    assert all(w <= 1400 for w in widths.values()), widths


def test_html_table_formats_and_hides_the_index():
    table = pd.DataFrame({"a": [1.23456], "b": ["x"], "c": [0.5]})
    html = html_table(table, {"a": ("A", "{:.2f}"), "b": "b", "c": ("c (%)", "{:.0f}", 100)})
    assert "<td>1.23</td>" in html and "<td>x</td>" in html and "<td>50</td>" in html
    assert "<th>A</th>" in html and "<th></th>" not in html
    assert "<td>0.5</td>" in html_table(table)
    missing = pd.DataFrame({"x": [float("nan")]})
    assert "<td>n/a</td>" in html_table(missing, {"x": ("x", "{:.1f}")}, na_rep="n/a")


def test_hamiltonian_figure_shows_which_law_blunts():
    fig, data = hamiltonian_figure(3, velocities=(1000.0,))
    assert len(fig.axes) == 2
    plt.close(fig)
    face = data[np.isclose(data["theta_rad"], np.pi / 2)].set_index("law")["ratio"]
    assert face["paper"] > 1.0  # Eq. (7): the face outruns the flank
    assert face["sliding"] == 0.0  # sliding work: a face normal to the axis does not wear


def test_rounded_tip_noses_are_the_final_contours():
    noses = art.rounded_tip_noses(3, radii=(0.0, 1e-3), nodes=32)
    assert set(noses["scheme"]) == set(procedure.SCHEMES)
    c = case(3)
    res = procedure.simulate(
        c.projectile, c.target, 1024.0, forcing=c.forcing, numerics=procedure.Numerics(nodes=32)
    )
    sharp = noses[(noses["scheme"] == "godunov") & (noses["tip_radius_m"] == 0.0)]
    assert np.array_equal(sharp["h_m"].to_numpy(), res.nose.h)
    fig, data = rounded_noses_figure(noses)
    assert data is noses and len(fig.axes) == 2
    plt.close(fig)
