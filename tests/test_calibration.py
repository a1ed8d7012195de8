"""Tests of analysis.studies.calibration and analysis.figures.calibration.

The likelihood is checked against its definition on a series whose depths the model itself
produced (so the maximum must sit at the generating grid point), the pool against a serial run,
and the interval and ratio against hand computations.
"""

from __future__ import annotations

import dataclasses
from concurrent.futures import ProcessPoolExecutor

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from analysis.figures import calibration as figs
from analysis.studies import calibration as cal
from figure_helpers import book_png_width

import replicate as rp

A_GRID = np.array([0.9, 1.0, 1.1])
K_GRID = np.array([0.0, 1.0, 2.0])


@pytest.fixture(scope="module")
def synthetic():
    """Case 5's projectile and target with depths the model gives at (1.0 A, kappa = 1)."""
    s = cal.series("case 5")
    a0 = s.forcing.A
    tip, valid = (x[0] for x in cal._row(s, a0, [1.0], cal.NUMERICS))
    assert valid.all()
    proj, v, _ = s.groups[0]
    # a scatter of +-0.5 %, small against what a 10 % step of A or a step of kappa changes
    scatter = 1.0 + 0.005 * (-1.0) ** np.arange(tip.size)
    return dataclasses.replace(s, groups=((proj, v, tip * scatter),))


@pytest.fixture(scope="module")
def grid(synthetic):
    with ProcessPoolExecutor(2) as pool:
        return cal.likelihood_grid(
            synthetic, A_GRID * synthetic.forcing.A, K_GRID, numerics=cal.NUMERICS, pool=pool
        )


def test_series_are_the_described_shots():
    assert len(cal.series("case 3").depths) == 6
    assert len(cal.series("case 3, unflagged shots").depths) == 4
    aermet = cal.series("AerMet 100 (58.7 MPa)")
    assert {g[0].yield_strength for g in aermet.groups} == {1689e6}
    assert sorted(g[0].mass for g in aermet.groups) == [0.478, 1.62]
    heavy = cal.series("1.62 kg, 4340 (58.7 MPa)")
    assert [g[0].mass for g in heavy.groups] == [1.62]
    assert heavy.target.mohs == 3
    with pytest.raises(ValueError, match="series must be one of"):
        cal.series("case 4")


def test_maximum_at_the_generating_point(grid):
    i, j = np.unravel_index(np.argmax(grid.log_likelihood), grid.log_likelihood.shape)
    assert (A_GRID[i], K_GRID[j]) == (1.0, 1.0)
    assert np.allclose(grid.tip_depth_m[1, 1], grid.series.depths, rtol=0.006)


def test_log_likelihood_is_its_definition(grid):
    r = grid.tip_depth_m / grid.series.depths - 1.0
    s = np.sum(r**2, axis=-1)
    n = grid.series.depths.size
    assert np.allclose(grid.log_likelihood, -0.5 * n * np.log(s))
    assert grid.posterior.sum() == pytest.approx(1.0)


def test_kappa_zero_is_the_rigid_projectile(grid):
    s = grid.series
    proj, v, _ = s.groups[0]
    for i, f in enumerate(A_GRID):
        forcing = rp.Forcing(A=f * s.forcing.A, C=s.forcing.C)
        assert np.allclose(grid.tip_depth_m[i, 0], rp.rigid_depth(proj, forcing, v), rtol=1e-3)


def test_pool_equals_serial(synthetic, grid):
    serial = cal.likelihood_grid(
        synthetic, A_GRID * synthetic.forcing.A, K_GRID, numerics=cal.NUMERICS
    )
    assert np.array_equal(serial.tip_depth_m, grid.tip_depth_m)
    assert np.array_equal(serial.valid, grid.valid)


def test_summary_ratio_and_interval(grid):
    row = cal.summary([grid]).iloc[0]
    prof = grid.log_likelihood.max(axis=0)
    assert row["lr_1_vs_0"] == pytest.approx(np.exp(prof[1] - prof[0]))
    assert row["lr_1_vs_0"] > 1.0
    assert row["kappa_best"] == 1.0 and row["invalid_points"] == 0
    assert 0.0 <= row["kappa_lo"] <= 1.0 <= row["kappa_hi"] <= 2.0
    with pytest.raises(ValueError, match="must contain 0 and 1"):
        cal.summary([dataclasses.replace(grid, kappa=np.array([0.0, 0.5, 2.0]))])


def test_credible_interval_of_uniform_weights():
    k = np.linspace(0.0, 2.0, 5)
    lo, hi = cal.credible_interval(k, np.ones(5), level=0.8)
    # one fifth of the weight per cell; cell edges 0, 0.25, 0.75, 1.25, 1.75, 2: the 10 % point
    # is half-way through the first cell (0.125), the 90 % point half-way through the last
    assert (lo, hi) == pytest.approx((0.125, 1.875))
    with pytest.raises(ValueError, match="level"):
        cal.credible_interval(k, np.ones(5), level=1.5)


def test_grid_numerics_within_a_tenth_of_a_percent():
    assert cal.numerics_check("case 5") < 1e-3


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"A_values_Pa": [-1.0]}, "A_values_Pa"),
        ({"kappas": [-0.5]}, "kappas"),
    ],
)
def test_bad_input(kw, match):
    args = {"A_values_Pa": [5e8], "kappas": [0.0]} | kw
    with pytest.raises(ValueError, match=match):
        cal.likelihood_grid("case 5", **args)


def test_figures_draw_the_grid(grid):
    fig, data = figs.fig_likelihood([grid, grid])
    assert len(data) == 2 * A_GRID.size * K_GRID.size
    assert data["relative_likelihood"].max() == pytest.approx(1.0)
    assert len(fig.axes) == 2
    fig, data = figs.fig_kappa([grid])
    step = np.gradient(K_GRID)
    assert np.sum(data["posterior_density"] * step) == pytest.approx(1.0)
    plt.close("all")
    # as the book shows them: at most 7 in (1400 px at 200 dpi)
    for draw in (lambda: figs.fig_likelihood([grid, grid]), lambda: figs.fig_kappa([grid])):
        assert book_png_width(draw) <= 1400
