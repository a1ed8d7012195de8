"""Figs. 3, 5, 6, 7 and the procedure chapter's helper figures: the plotted data against the solver;
and every figure of the book: its schemes and models in the style table's colours and line styles,
its text legible on a phone."""

import matplotlib

matplotlib.use("Agg")


import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from analysis.figures import artefact as figart
from analysis.figures import beyond as figbey
from analysis.figures import calibration as figcal
from analysis.figures import depth as figdepth
from analysis.figures import mass_loss as fm
from analysis.figures import noses as fignoses
from analysis.figures import procedure as figproc
from analysis.figures._common import STYLES
from figure_helpers import (
    PHONE_COLUMN_PX,
    PHONE_MIN_FONT_PX,
    book_png,
    phone_font_px,
    rc_min_font_pt,
)
from matplotlib.colors import to_rgb
from matplotlib.lines import Line2D
from matplotlib.text import Text

import replicate as rp
from replicate.cases import case


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def curves():
    """Fig. 5's curves of both cases at three velocities (the book's grid has 57)."""
    return {n: figdepth.depth_curves(n, [400.0, 800.0, 1500.0]) for n in (3, 5)}


@pytest.fixture(scope="module", params=[3, 5])
def fig5_data(request, curves):
    fig, data = figdepth.fig5(request.param, curves[request.param])
    plt.close(fig)
    return request.param, data


@pytest.fixture(scope="module")
def nose_figures():
    """Figs. 6 and 7 as the book computes them: {case: (fig, data)}."""
    out = {3: fignoses.fig6(), 5: fignoses.fig7()}
    plt.close("all")
    return out


def test_fig3_geometry_is_the_projectile():
    c = case(3)
    p = c.projectile
    _fig, data = figproc.fig3()
    nose = data["contour"][data["contour"]["part"] == "nose"]
    upper = nose[nose["side"] == 1]
    assert upper["h_m"].min() == 0.0
    assert upper["h_m"].max() == pytest.approx(p.nose_length, rel=1e-12)
    assert upper["r_m"].max() == pytest.approx(p.radius, rel=1e-12)
    assert np.allclose(upper["r_m"], p.nose_radius(upper["h_m"]), atol=1e-9)
    assert np.allclose(nose[nose["side"] == -1]["X_m"], -upper["X_m"].to_numpy())
    shank = data["contour"][data["contour"]["part"] == "shank"]
    assert np.allclose(shank["r_m"], p.radius)
    # global and local frames: Z = Z_tip - h, X = r on the upper side
    z_tip = upper["Z_m"].iloc[0]
    assert np.allclose(upper["Z_m"], z_tip - upper["h_m"])
    nodes = data["nodes"]
    assert nodes["h_m"].iloc[-1] == pytest.approx(p.nose_length)
    assert np.allclose(nodes["r_m"], p.nose_radius(nodes["h_m"]), atol=1e-12)
    theta = np.arctan2(np.diff(nodes["r_m"]), np.diff(nodes["h_m"]))
    assert np.allclose(nodes["segment_angle_rad"].iloc[:-1], theta)
    assert nodes["node_angle_rad"].iloc[0] == 0.0  # the tip does not move with mu = 0
    assert np.allclose(nodes["node_angle_rad"].iloc[1:-1], 0.5 * (theta[:-1] + theta[1:]))
    # the v_a arrow points along the inward normal of node j+1: into the body, normal to the mean tangent
    arrow = data["vectors"].set_index("name").loc["inward normal, v_a"]
    phi = nodes["node_angle_rad"].iloc[3]
    assert (arrow["dX_m"] < 0) and (arrow["dZ_m"] < 0)
    assert np.isclose(arrow["dX_m"] * np.sin(phi) - arrow["dZ_m"] * np.cos(phi), 0.0, atol=1e-15)


def test_fig3_rejects_a_bad_node():
    with pytest.raises(ValueError, match="node must be"):
        figproc.fig3(nodes=6, node=5)


def test_fig5_curve_at_800_m_s_is_the_solver(fig5_data):
    n, data = fig5_data
    c = case(n)
    row = data["curves"][data["curves"]["striking_velocity_m_s"] == 800.0]
    assert len(row) == 1
    row = row.iloc[0]
    for column, kwargs in (
        ("depth_rigid_m", {"abrasion": False}),
        ("depth_godunov_m", {}),
        ("depth_paper_m", {"scheme": "paper"}),
    ):
        res = rp.simulate(c, 800.0, **kwargs)
        assert row[column] == pytest.approx(res.depth, rel=1e-12), column
        tip = column.replace("depth_", "tip_depth_")
        if tip in row.index:  # the drawn line: the tip depth, for a valid run
            assert res.valid and row[tip] == pytest.approx(res.tip_depth, rel=1e-12), tip
    forrestal = rp.forrestal_depth(c.projectile, c.target, 800.0, forcing=c.forcing)
    assert row["depth_forrestal_m"] == pytest.approx(forrestal, rel=1e-12)
    # the rigid curve is the exact rigid depth of the model
    assert row["depth_rigid_m"] == pytest.approx(
        rp.rigid_depth(c.projectile, c.forcing, 800.0), rel=1e-3
    )


def test_fig5_draws_given_curves_and_leaves_invalid_runs_out(curves):
    given = curves[3].copy()
    given.loc[1, "tip_depth_paper_m"] = np.nan  # as an invalid run would be
    fig, data = figdepth.fig5(3, given)
    assert data["curves"] is given
    paper = [ln for ln in fig.axes[0].lines if ln.get_gid() == "paper"]
    assert len(paper) == 1 and np.isnan(paper[0].get_ydata()[1])


def test_fig5_has_every_test_shot_of_the_case(fig5_data):
    n, data = fig5_data
    shots = case(n).shots()
    plotted = data["shots"].set_index("shot_id")
    assert set(plotted.index) == set(shots["shot_id"])
    for _, s in shots.iterrows():
        assert plotted.loc[s["shot_id"], "striking_velocity_m_s"] == s["striking_velocity_m_s"]
        assert plotted.loc[s["shot_id"], "depth_m"] == s["depth_m"]


def test_fig5_marks_the_saturation_shots_of_case_3():
    shots = case(3).shots()
    marked = figdepth.marked_flags(shots)
    saturated = shots.loc[shots["flags"].str.contains("depth_saturation"), "shot_id"]
    assert set(shots.loc[marked != "", "shot_id"]) == set(saturated)
    assert set(saturated) and (marked[marked != ""] == "depth_saturation").all()
    assert (figdepth.marked_flags(case(5).shots()) == "").all()


def test_depth_comparison_is_the_solver():
    c = case(5)
    table = figdepth.depth_comparison(5)
    assert list(table["striking_velocity_m_s"]) == sorted(c.shots()["striking_velocity_m_s"])
    last = table.iloc[-1]
    res = rp.simulate(c, last["striking_velocity_m_s"], scheme="paper")
    # measured depths are compared with the tip depth
    assert res.valid and last["depth_paper_m"] == pytest.approx(res.tip_depth, rel=1e-12)
    assert last["error_paper_percent"] == pytest.approx(100 * (res.tip_depth / last["depth_m"] - 1))


@pytest.mark.parametrize("number", [3, 5])
def test_nose_contours_are_the_solver_noses(number, nose_figures):
    c = case(number)
    fig, data = nose_figures[number]
    contours, summary = data["contours"], data["summary"]
    shots = c.shots()
    assert set(summary["shot_id"]) == set(shots["shot_id"])
    assert NO_SILHOUETTES_IN(fig)
    for _, s in shots.iterrows():
        v = float(s["striking_velocity_m_s"])
        d = contours[(contours["shot_id"] == s["shot_id"]) & (contours["part"] == "nose")]
        for scheme in ("godunov", "paper"):
            res = rp.simulate(c, v, scheme=scheme)
            e = d[d["curve"] == scheme]
            assert np.array_equal(e["r_m"].to_numpy(), res.nose.r)
            assert np.array_equal(e["h_m"].to_numpy(), res.nose.h)
            row = summary[summary["shot_id"] == s["shot_id"]].iloc[0]
            assert row[f"nose_length_{scheme}_m"] == res.nose.length
            assert row[f"mass_loss_{scheme}"] == res.mass_loss
        original = d[d["curve"] == "original"]
        assert np.allclose(original["h_m"], c.projectile.nose_height(original["r_m"]), atol=1e-12)


def NO_SILHOUETTES_IN(fig):
    return fignoses.NO_SILHOUETTES_NOTE in fig.get_suptitle()


def test_verification_against_the_exact_results():
    v = [300.0, 900.0]
    _fig, data = figproc.verification_figure(v, case_numbers=(3,))
    c = case(3)
    g = data[data["scheme"] == "godunov"].set_index("striking_velocity_m_s")
    v = np.array(v)
    assert np.allclose(g["rigid_depth_exact_m"], rp.rigid_depth(c.projectile, c.forcing, v))
    assert np.allclose(g["mass_loss_exact"], rp.mass_loss_exact(v, c.projectile, c.target))
    # the default scheme meets both exact results within 0.1 %
    assert (g[["rigid_rel_error", "mass_loss_rel_error"]].abs() < 1e-3).all().all()
    res = rp.simulate(c, 900.0, scheme="paper")
    p = data[data["scheme"] == "paper"].set_index("striking_velocity_m_s")
    assert p.loc[900.0, "mass_loss"] == res.mass_loss
    expected = 100 * (res.depth / g.loc[900.0, "depth_m"] - 1)
    assert p.loc[900.0, "depth_vs_default_percent"] == pytest.approx(expected)
    diff = figproc.scheme_differences(data).set_index("striking_velocity_m_s")
    assert diff.loc[900.0, "depth_paper_m"] == res.depth


def test_tip_figure_shows_needle_and_face():
    _fig, data = figproc.tip_figure(velocities=(1000.0,), case_numbers=(3,))
    c = case(3)
    s = data["summary"].set_index("scheme")
    paper = rp.simulate(c, 1000.0, scheme="paper")
    godunov = rp.simulate(c, 1000.0)
    assert s.loc["paper", "tip_h_m"] == 0.0  # the tip node never moves
    assert s.loc["paper", "nodes_on_axis"] == int(np.sum(paper.nose.r[1:] == 0.0)) > 0
    assert s.loc["godunov", "tip_h_m"] == pytest.approx(godunov.nose.h[0]) and godunov.nose.h[0] > 0
    assert s.loc["godunov", "front_face_radius_m"] > 0.0 == s.loc["paper", "front_face_radius_m"]
    e = data["contours"]
    assert np.array_equal(e.loc[e["scheme"] == "paper", "r_m"].to_numpy(), paper.nose.r)


def test_convergence_figure_errors_are_against_the_reference():
    from replicate import convergence as cv

    runs = cv.refinement_runs(3, [500.0], parameter="dt", levels=3)
    study = {"runs": runs, "summary": cv.summarize(runs)}
    _fig, data = figproc.convergence_figure(study)
    d = data[data["quantity"] == "depth_m"].sort_values("level")
    ref = cv.extrapolate(runs.sort_values("level")["depth_m"].to_numpy()).value
    assert np.allclose(d["rel_error"], np.abs(d["value"] / ref - 1))


def test_nose_shapes_draw_given_data(nose_figures):
    data = nose_figures[5][1]
    fig, out = fignoses.fig7(data=data)
    assert out is data
    assert len([ax for ax in fig.axes if ax.has_data()]) == len(case(5).shots())


@pytest.fixture(scope="module")
def studies(curves, nose_figures):
    """Cheap inputs of every figure: what each draws is checked, not its numbers (one case, few
    velocities, nodes or grid points; synthetic elasticities)."""
    from analysis.convergence_study import study
    from analysis.studies import artefact, calibration, friction, peer_laws, validation
    from analysis.studies.sensitivity import SENSITIVITY_INPUTS

    from replicate import data

    shots = data.load("shots")
    el = pd.DataFrame(
        [
            {"scheme": s, "case": n, "input": x, "step": 0.01}
            | {"elasticity_depth": (k - 4) / 5, "elasticity_mass_loss": (k - n) / 7}
            for s in S
            for n in (3, 5)
            for k, x in enumerate(SENSITIVITY_INPUTS)
        ]
    )
    grids = [
        calibration.likelihood_grid(name, A * calibration.series(name).forcing.A, [0.0, 1.0, 2.5])
        for name, A in (("case 3", np.array([0.8, 1.0, 1.2])), ("case 5", np.array([0.9, 1.1])))
    ]
    return {
        "curves": curves,
        "noses": {n: fig_data[1] for n, fig_data in nose_figures.items()},
        "study": study(case_numbers=(3,), velocities_m_s=(500.0,)),
        "variants": artefact.variant_runs(case_numbers=(3,), nodes=(64,)),
        "rounded": artefact.rounded_tip_runs(case_numbers=(3,), radii=(0.0, 1e-3), nodes=(64,)),
        "rnoses": artefact.rounded_tip_noses(3, radii=(0.0, 1e-3), nodes=64),
        "pred": validation.predict_shots(shots[shots["set"].isin(validation.CURVE_SETS)]),
        "vcurves": validation.velocity_curves(points=3),
        "peer": peer_laws.peer_mass_loss((3,), [400.0, 1000.0]),
        "pnoses": peer_laws.equal_mass_loss_noses((3,), (0.02,)),
        "fric": friction.friction_study((3,), (0.0, 0.1), (500.0, 1000.0), 1000.0),
        "conv": friction.friction_convergence(3, 1000.0, (0.0, 0.1), (64, 128)),
        "el": el,
        "grids": grids,
    }


# Every figure function of the book (as the chapters call it, on the cheap inputs above) and the
# style keys it must draw.
S = ("godunov", "paper")
V = [800.0, 1500.0]  # the paper's scheme breaks down on case 3 at 1500 m/s
FIGURES = {
    "fig1": (lambda d: fm.fig1(), {"eq1", "eq2"}),
    "fig2": (lambda d: fm.fig2(), {"eq1", "eq2"}),
    "fig3": (lambda d: figproc.fig3(3, nodes=6, node=2), {"paper"}),
    "fig4": (lambda d: fm.fig4_panels(velocities=V), {"eq1", "eq2", "exact", *S, "invalid"}),
    "fig5a": (
        lambda d: figdepth.fig5(3, d["curves"][3]),
        {"rigid", "forrestal", "measured", "flagged", *S},
    ),
    "fig5b": (lambda d: figdepth.fig5(5, d["curves"][5]), {"rigid", "forrestal", "measured", *S}),
    "fig6": (lambda d: fignoses.fig6(d["noses"][3]), {"rigid", *S}),
    "fig7": (lambda d: fignoses.fig7(d["noses"][5]), {"rigid", *S}),
    "eq2_vs_exact": (lambda d: fm.eq2_vs_exact(), {"eq2", "exact"}),
    "verification": (lambda d: figproc.verification_figure(V), set(S)),
    "convergence": (lambda d: figproc.convergence_figure(d["study"]), set(S)),
    "tip": (lambda d: figproc.tip_figure(V[1:], case_numbers=(3,)), {"rigid", *S}),
    "artefact_noses": (
        lambda d: figart.noses_figure(d["variants"]["runs"], d["variants"]["noses"], 64),
        {"godunov", "sliding", "paper", "paper_one_sided", "paper_remesh"},
    ),
    "rounded_tip": (lambda d: figart.rounded_tip_figure(d["rounded"]), set(S)),
    "rounded_noses": (lambda d: figart.rounded_noses_figure(d["rnoses"]), set(S)),
    "hamiltonian": (lambda d: figart.hamiltonian_figure(3), {"eq7", "sliding"}),
    "parity": (lambda d: figbey.fig_parity(d["pred"]), {"flagged"}),
    "depth_curves": (
        lambda d: figbey.fig_depth_curves(d["pred"], d["vcurves"]),
        {"rigid", "forrestal", "measured", "flagged", *S},
    ),
    "peer_laws": (lambda d: figbey.fig_peer_laws(d["peer"], d["pnoses"]), {"eq1", "eq2", "rigid"}),
    "friction": (lambda d: figbey.fig_friction(d["fric"], d["conv"]), {"rigid", "exact", *S}),
    "sensitivity": (lambda d: figbey.fig_sensitivity(d["el"]), set(S)),
    "likelihood": (lambda d: figcal.fig_likelihood(d["grids"]), {"rigid", "eq7"}),
    "kappa": (lambda d: figcal.fig_kappa(d["grids"]), {"rigid", "eq7"}),
}


@pytest.fixture(scope="module")
def drawn(studies):
    """Each figure drawn with book/matplotlibrc and saved as the book saves it."""
    out = {}
    for name, (draw, _keys) in FIGURES.items():
        out[name] = book_png(lambda draw=draw: draw(studies))
    yield out
    plt.close("all")


def _tint_of(colour, key) -> bool:
    """colour is the table's colour of key, or a shade of it (mixed with white, the same hue)."""
    c, ref = np.array(to_rgb(colour)), np.array(to_rgb(STYLES[key]["color"]))
    if np.ptp(ref) == 0:  # a grey: its shades are greys
        return np.ptp(c) < 1e-9
    t = (1 - c) / (1 - ref)
    return bool(np.allclose(t, t[0], atol=1e-6) and 0 < t[0] <= 1 + 1e-9)


_LS = {"-": "-", "--": "--", "-.": "-.", ":": ":", "none": "None", "None": "None"}


@pytest.mark.parametrize("name", FIGURES)
def test_figure_draws_each_scheme_and_model_in_the_style_table(drawn, name):
    fig = drawn[name][0]
    seen = set()
    for artist in fig.findobj(lambda a: a.get_gid() in STYLES):
        key = artist.get_gid()
        seen.add(key)
        if isinstance(artist, Line2D):
            colours = [artist.get_color()]
            if artist.get_linestyle() != "None":
                assert artist.get_linestyle() == _LS[STYLES[key]["ls"]], (name, key)
        else:  # a patch or a collection (fills, bars)
            colours = [tuple(c[:3]) for c in np.atleast_2d(artist.get_facecolor())]
        assert all(_tint_of(c, key) for c in colours), (name, key, colours)
    assert FIGURES[name][1] <= seen, f"{name}: no artist styled as {FIGURES[name][1] - seen}"


@pytest.mark.parametrize("name", FIGURES)
def test_figure_text_is_legible_on_a_phone(drawn, name):
    fig, width, dpi = drawn[name]
    smallest = rc_min_font_pt()
    texts = [t for t in fig.findobj(Text) if t.get_text().strip() and t.get_visible()]
    assert texts and min(t.get_fontsize() for t in texts) >= smallest - 1e-9, name
    px = phone_font_px(smallest, width, dpi)
    assert px >= PHONE_MIN_FONT_PX, f"{name}: {width} px at {dpi:g} dpi, text {px:.1f} px"
    assert width >= 2 * PHONE_COLUMN_PX, f"{name}: below two image pixels per CSS px on a phone"


def test_legibility_check_fails_for_a_wide_figure():
    """Control: a 7-in figure at the rc font sizes is too small on a phone."""
    _fig, width, dpi = book_png(lambda: (plt.figure(figsize=(7.0, 3.0)), None))
    assert phone_font_px(rc_min_font_pt(), width, dpi) < PHONE_MIN_FONT_PX


def test_style_check_tells_a_scheme_from_another():
    assert _tint_of(STYLES["godunov"]["color"], "godunov")
    assert not _tint_of(STYLES["paper"]["color"], "godunov")
    assert not _tint_of("0.5", "paper") and _tint_of("0.5", "rigid")
