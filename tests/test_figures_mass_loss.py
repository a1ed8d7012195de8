"""The mass-loss figures (paper Figs. 1, 2, 4): plotted lines equal the package's laws and
procedure, and measured points appear once ``mass_loss.csv`` has rows (tested on a temporary copy
of data/, never on data/)."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from analysis.figures import mass_loss as fm
from analysis.figures._common import CASE_MARKER

import replicate as rp
from replicate import data

_SPEC = importlib.util.spec_from_file_location(
    "digitize", Path(__file__).parents[1] / "scripts" / "digitize.py"
)
digitize = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(digitize)
from replicate.cases import case

# Synthetic points (never real data): (set, case, [(Vs m/s, dm/m0 %)])
SYNTHETIC = [
    ("forrestal1996_62.8MPa_0.478kg", 3, [(450.0, 1.5), (800.0, 4.5), (1100.0, 7.0)]),
    ("frew1998_58.7MPa_0.478kg", 5, [(500.0, 1.2), (900.0, 2.9)]),
    ("forrestal1994_23MPa_13kg_crh3", None, [(400.0, 0.8), (700.0, 1.6)]),
]


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def synthetic_dir(tmp_path_factory):
    """A copy of data/ with synthetic mass-loss rows imported the way a user would (digitize)."""
    ddir = tmp_path_factory.mktemp("data")
    for f in data.DATA_DIR.iterdir():
        if f.is_file():
            shutil.copy(f, ddir / f.name)
    for k, (set_name, _, points) in enumerate(SYNTHETIC):
        wpd = ddir / f"synthetic{k}.csv"
        wpd.write_text("".join(f"{v},{y}\n" for v, y in points), encoding="utf-8")
        digitize.import_wpd(
            wpd,
            set_name,
            "synthetic test points, not data",
            x="velocity",
            x_unit="m/s",
            y_unit="percent",
            data_dir=ddir,
            figure="none",
        )
    return ddir


def _series(frame, name):
    d = frame[frame["series"] == name]
    assert len(d), f"no series {name!r} in {sorted(frame['series'].unique())}"
    return d


def _line(ax, label=None, gid=None, case=None):
    """The one line labelled ``label``, or of style key ``gid`` (with the marker of ``case``)."""
    lines = [
        ln
        for ln in ax.get_lines()
        if (label is None or ln.get_label() == label)
        and (gid is None or ln.get_gid() == gid)
        and (case is None or ln.get_marker() == CASE_MARKER[case])
    ]
    assert len(lines) == 1, f"expected one line labelled {label!r} of style {gid!r}, case {case}"
    return np.asarray(lines[0].get_xdata(), float), np.asarray(lines[0].get_ydata(), float)


def _texts(ax):
    return [t.get_text() for t in ax.texts]


def test_fig1_model_lines_are_eq1_and_eq2():
    v = np.array([100.0, 400.0, 800.0, 1234.0, 1500.0])
    fig, d = fm.fig1(velocities=v)
    ax = fig.axes[0]
    for n in (3, 5):
        c = case(n)
        eq1 = d[(d["case"] == n) & d["series"].str.startswith("Eq. (1)")]
        np.testing.assert_allclose(eq1["striking_velocity_m_s"], v)
        np.testing.assert_allclose(eq1["mass_loss"], rp.mass_loss_eq1(v, c.c0), rtol=1e-14)
        # c0 Vs^2/2 with Vs in km/s and c0 in s^2/km^2 (the paper's reading)
        np.testing.assert_allclose(eq1["mass_loss"], c.c0 * 1e6 * (v / 1e3) ** 2 / 2, rtol=1e-12)
        np.testing.assert_allclose(eq1["velocity_squared_km2_s2"], (v / 1e3) ** 2, rtol=1e-14)
        eq2 = d[(d["case"] == n) & d["series"].str.startswith("Eq. (2)")]
        np.testing.assert_allclose(
            eq2["mass_loss"], rp.mass_loss_eq2(v, c.projectile, c.target), rtol=1e-14
        )
        # what is drawn is what the data say
        x, y = _line(ax, gid="eq1", case=n)
        np.testing.assert_allclose(x, (v / 1e3) ** 2)
        np.testing.assert_allclose(y, 100 * rp.mass_loss_eq1(v, c.c0), rtol=1e-14)
        np.testing.assert_allclose(eq2["mass_loss_percent"], 100 * eq2["mass_loss"])
    assert set(d["kind"]) == {"law"}


def test_fig1_c0_values_are_the_papers():
    consts = data.load("paper_constants").set_index("name")
    _, d = fm.fig1(velocities=[1000.0])
    at_1km = d[d["series"].str.startswith("Eq. (1)")].set_index("case")["mass_loss"]
    assert at_1km[3] == pytest.approx(0.13 / 2, rel=1e-12)
    assert at_1km[5] == pytest.approx(0.067 / 2, rel=1e-12)
    assert consts.loc["c0_case3", "paper_value"] == 0.13


def test_fig1_says_there_are_no_points_when_the_table_is_empty():
    empty = data.load("mass_loss").iloc[0:0]
    fig, d = fm.fig1(mass_loss=empty)
    assert fm.NO_DATA_NOTE in _texts(fig.axes[0])
    assert "test" not in set(d["kind"])


def test_fig1_plots_points_of_a_table_with_rows(synthetic_dir):
    fig, d = fm.fig1(data_dir=synthetic_dir)
    ax = fig.axes[0]
    assert fm.NO_DATA_NOTE not in _texts(ax)
    tests = d[d["kind"] == "test"]
    assert len(tests) == sum(len(p) for _, _, p in SYNTHETIC)
    for set_name, n, points in SYNTHETIC:
        mine = tests[tests["set"] == set_name].sort_values("striking_velocity_m_s")
        vs, pct = map(np.array, zip(*points))
        np.testing.assert_allclose(mine["striking_velocity_m_s"], vs)
        np.testing.assert_allclose(mine["mass_loss_percent"], pct, rtol=1e-12)
        assert mine["case"].isna().all() if n is None else (mine["case"] == n).all()
        x, y = _line(ax, mine["series"].iloc[0])
        np.testing.assert_allclose(np.sort(x), (vs / 1e3) ** 2)
        np.testing.assert_allclose(np.sort(y), pct, rtol=1e-12)


def test_fig1_accepts_a_dataframe_argument(synthetic_dir):
    table = data.load("mass_loss", synthetic_dir)
    _, d = fm.fig1(mass_loss=table)
    assert (d["kind"] == "test").sum() == len(table) > 0


def test_figures_refuse_a_table_without_the_columns():
    with pytest.raises(ValueError, match="lacks the column"):
        fm.fig1(mass_loss=pd.DataFrame({"striking_velocity_m_s": [500.0]}))
    with pytest.raises(ValueError, match="DataFrame"):
        fm.fig2(mass_loss=[(500.0, 0.01)])


def test_fig2_model_lines_are_eq2_against_the_group():
    v = np.array([150.0, 600.0, 1000.0, 1500.0])
    fig, d = fm.fig2(velocities=v)
    for n in (3, 5):
        c = case(n)
        group = c.target.mohs * c.target.density * v**2 / (2 * c.projectile.yield_strength)
        eq2 = d[(d["case"] == n) & d["series"].str.startswith("Eq. (2)")]
        np.testing.assert_allclose(eq2["hardness_group_1"], group, rtol=1e-14)
        np.testing.assert_allclose(
            eq2["mass_loss"], rp.mass_loss_eq2(v, c.projectile, c.target), rtol=1e-14
        )
        np.testing.assert_allclose(eq2["mass_loss"], rp.P_PAPER * group**rp.Q_PAPER, rtol=1e-12)
        eq1 = d[(d["case"] == n) & d["series"].str.startswith("Eq. (1)")]
        np.testing.assert_allclose(eq1["mass_loss"], rp.mass_loss_eq1(v, c.c0), rtol=1e-14)
        x, y = _line(fig.axes[0], gid="eq2", case=n)
        np.testing.assert_allclose(x, group, rtol=1e-14)
        np.testing.assert_allclose(y, 100 * eq2["mass_loss"], rtol=1e-14)
    assert fm.NO_DATA_NOTE in _texts(fig.axes[0])


def test_fig2_places_points_of_cases_and_counts_the_others(synthetic_dir):
    fig, d = fm.fig2(data_dir=synthetic_dir)
    tests = d[d["kind"] == "test"]
    placed = [(s, n, p) for s, n, p in SYNTHETIC if n is not None]
    assert len(tests) == sum(len(p) for _, _, p in placed)
    for set_name, n, points in placed:
        c = case(n)
        mine = tests[tests["set"] == set_name].sort_values("striking_velocity_m_s")
        vs = np.array([v for v, _ in points])
        group = c.target.mohs * c.target.density * vs**2 / (2 * c.projectile.yield_strength)
        np.testing.assert_allclose(mine["hardness_group_1"], group)
        x, _ = _line(fig.axes[0], mine["series"].iloc[0])
        np.testing.assert_allclose(np.sort(x), mine["hardness_group_1"])
    unplaced = sum(len(p) for _, n, p in SYNTHETIC if n is None)
    assert any(t.startswith(f"{unplaced} measured point(s)") for t in _texts(fig.axes[0]))


@pytest.mark.parametrize("n", [3, 5])
def test_fig4_lines_equal_the_laws_and_the_procedure(n):
    v = np.array([300.0, 700.0, 1100.0])
    c = case(n)
    fig, d = fm.fig4(n, velocities=v)
    for series, law in (
        ("Eq. (2)", rp.mass_loss_eq2(v, c.projectile, c.target)),
        ("Eq. (1)", rp.mass_loss_eq1(v, c.c0)),
        ("exact integral of Eq. (4)", rp.mass_loss_exact(v, c.projectile, c.target)),
    ):
        np.testing.assert_allclose(_series(d, series)["mass_loss"], law, rtol=1e-14)
    for scheme in ("godunov", "paper"):
        num = d[(d["kind"] == "procedure") & (d["scheme"] == scheme)]
        np.testing.assert_allclose(num["striking_velocity_m_s"], v)
        k = 1
        res = rp.simulate(c, float(v[k]), abrasion=True, scheme=scheme)
        assert num["mass_loss"].iloc[k] == pytest.approx(res.mass_loss, rel=1e-12)
        _, y = _line(fig.axes[0], gid=scheme)
        np.testing.assert_allclose(y, 100 * num["mass_loss"], rtol=1e-14)
    assert "case" in fig.axes[0].get_title() and f"case {n}" in fig.axes[0].get_title()
    assert any("no measured mass-loss points" in t for t in _texts(fig.axes[0]))


def test_fig4_shows_only_the_cases_own_points(synthetic_dir):
    v = np.array([400.0, 800.0])
    _, d3 = fm.fig4(3, velocities=v, schemes=("godunov",), data_dir=synthetic_dir)
    fig5, d5 = fm.fig4(5, velocities=v, schemes=(), data_dir=synthetic_dir)
    t3, t5 = d3[d3["kind"] == "test"], d5[d5["kind"] == "test"]
    assert set(t3["set"]) == {"forrestal1996_62.8MPa_0.478kg"} and len(t3) == 3
    assert set(t5["set"]) == {"frew1998_58.7MPa_0.478kg"} and len(t5) == 2
    np.testing.assert_allclose(np.sort(t5["mass_loss"]), [0.012, 0.029], rtol=1e-12)
    assert not any("no measured" in t for t in _texts(fig5.axes[0]))
    assert "procedure" not in set(d5["kind"])


def test_fig4_refuses_an_unknown_scheme_and_case():
    with pytest.raises(ValueError, match="scheme"):
        fm.fig4(3, velocities=[500.0], schemes=("upwind",))
    with pytest.raises(ValueError, match="case"):
        fm.fig4(4, velocities=[500.0])


def test_fig4_summary_and_differences():
    v = np.array([400.0, 600.0, 800.0])
    frames = [fm.fig4(n, velocities=v)[1] for n in (3, 5)]
    d = pd.concat(frames, ignore_index=True)
    summary = fm.fig4_summary(d, at=(400.0, 800.0))
    assert list(summary["case"]) == [3, 3, 5, 5]
    row = summary[(summary["case"] == 5) & (summary["striking_velocity_m_s"] == 800.0)].iloc[0]
    c5 = case(5)
    eq2, paper = (
        rp.mass_loss_eq2(800.0, c5.projectile, c5.target),
        rp.simulate(c5, 800.0, scheme="paper"),
    )
    assert row["Eq. (2)"] == pytest.approx(eq2, rel=1e-14)
    assert row["numerical, scheme paper"] == pytest.approx(paper.mass_loss, rel=1e-12)
    with pytest.raises(ValueError, match="not a plotted velocity"):
        fm.fig4_summary(d, at=(500.0,))
    diff = fm.fig4_differences(d).set_index(["case", "scheme"])
    for n in (3, 5):
        c = case(n)
        num = rp.sweep(c, v, scheme="godunov")["mass_loss"].to_numpy()
        rel2 = np.abs(num / rp.mass_loss_eq2(v, c.projectile, c.target) - 1)
        relx = np.abs(num / rp.mass_loss_exact(v, c.projectile, c.target) - 1)
        row = diff.loc[(n, "godunov")]
        assert row["max_rel_diff_eq2"] == pytest.approx(rel2.max(), rel=1e-12)
        assert row["at_eq2_m_s"] == v[rel2.argmax()]
        assert row["max_rel_diff_exact"] == pytest.approx(relx.max(), rel=1e-12)
        # the default scheme follows the exact law far more closely than Eq. (2)
        assert row["max_rel_diff_exact"] < 1e-3 < row["max_rel_diff_eq2"]


def test_fig4_marks_invalid_runs_and_leaves_them_out_of_the_summaries():
    v = np.array([800.0, 1400.0])
    c = case(3)
    fig, d = fm.fig4(3, velocities=v, schemes=("paper",))
    sweep_valid = rp.sweep(c, v, scheme="paper")["valid"]
    runs = d[d["kind"] == "procedure"]
    np.testing.assert_array_equal(runs["valid"], sweep_valid)
    assert d.loc[d["kind"] == "law", "valid"].all()
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert any("invalid run" in t for t in labels) == (not sweep_valid.all())
    # the summaries on a frame with one run marked invalid (whatever the kernel gives today)
    d.loc[runs.index[1], "valid"] = False
    d.loc[runs.index[0], "valid"] = True
    diff = fm.fig4_differences(d).iloc[0]
    assert diff["invalid_runs"] == 1 and diff["at_exact_m_s"] == 800.0
    exact = rp.mass_loss_exact(800.0, c.projectile, c.target)
    expected = abs(runs["mass_loss"].iloc[0] / exact - 1)
    assert diff["max_rel_diff_exact"] == pytest.approx(expected, rel=1e-12)
    summary = fm.fig4_summary(d, at=(800.0, 1400.0)).set_index("striking_velocity_m_s")
    assert np.isnan(summary.loc[1400.0, "numerical, scheme paper"])
    assert summary.loc[800.0, "numerical, scheme paper"] == runs["mass_loss"].iloc[0]
    plt.close(fig)


def test_eq2_vs_exact_departure():
    v = np.array([250.0, 1000.0, 1500.0])
    fig, d = fm.eq2_vs_exact(velocities=v)
    assert len(fig.axes) == 2
    for n in (3, 5):
        c = case(n)
        mine = d[d["case"] == n]
        eq2 = rp.mass_loss_eq2(v, c.projectile, c.target)
        exact = rp.mass_loss_exact(v, c.projectile, c.target)
        np.testing.assert_allclose(mine["eq2"], eq2, rtol=1e-14)
        np.testing.assert_allclose(mine["exact"], 1 - np.exp(-eq2), rtol=1e-12)
        np.testing.assert_allclose(mine["departure_percent"], 100 * (eq2 / exact - 1), rtol=1e-10)
        # to first order the departure is x/2
        np.testing.assert_allclose(mine["departure_percent"], 100 * eq2 / 2, rtol=0.1)
