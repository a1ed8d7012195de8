"""The decomposition from the printed scheme to the admissible solution (analysis.decomposition).

Synthetic inputs for the step logic (shares, overshoot, invalid and unconverged steps never
quoted), then one real check at cheap numerics: the junction repairs deepen the abrasion effect of
the scheme as printed at the case-3 shot (issue 18).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from analysis import decomposition as d
from analysis.figures._common import STYLES
from analysis.figures.decomposition import STEP_KEYS, ladder_figure, steps_html


def _table(effects: dict) -> pd.DataFrame:
    parents = [d.STEP[k].parent for k in effects]
    return pd.DataFrame({"step": list(effects), "parent": parents, "effect": [*effects.values()]})


def test_shares_are_fractions_of_the_way_and_increments_add_up():
    effects = {"printed": 0.02, "pinned": 0.06, "loaded": 0.10, "loaded_remesh": 0.12}
    t = d.shares(_table(effects | {"admissible": 0.22})).set_index("step")
    assert t.loc["printed", "share"] == 0.0 and not np.signbit(t.loc["printed", "share"])
    assert t.loc["admissible", "share"] == pytest.approx(1.0)
    assert t.loc["pinned", "share"] == pytest.approx(0.2)
    assert t.loc["loaded", "share"] == pytest.approx(0.4)
    # loaded_remesh modifies loaded, admissible modifies loaded_remesh
    assert t.loc["loaded_remesh", "increment"] == pytest.approx(0.1)
    assert t.loc["admissible", "increment"] == pytest.approx(0.5)
    assert np.isnan(t.loc["printed", "increment"])
    ladder = ["loaded", "loaded_remesh", "admissible"]  # loaded's increment is from printed
    assert t.loc[ladder, "increment"].sum() == pytest.approx(1.0)
    assert (t["overshoot"] == "").all()


def test_overshoot_is_kept_and_named():
    effects = {"printed": 0.02, "loaded": 0.0, "admissible": 0.22, "sliding": 0.30}
    t = d.shares(_table(effects)).set_index("step")
    assert t.loc["loaded", "share"] == pytest.approx(-0.1)  # not clipped
    assert t.loc["loaded", "overshoot"] == "backwards"
    assert t.loc["sliding", "share"] == pytest.approx(1.4)
    assert t.loc["sliding", "overshoot"] == "beyond"
    assert t.loc["sliding", "increment"] == pytest.approx(0.4)


def test_no_shares_without_both_ends():
    t = d.shares(_table({"printed": -0.02, "pinned": -0.06, "admissible": np.nan}))
    assert t["share"].isna().all() and t["increment"].isna().all()
    t = d.shares(_table({"printed": -0.02, "pinned": -0.06, "admissible": -0.02}))
    assert t["share"].isna().all()


def test_status_marks_invalid_and_unconverged_levels():
    rigid = [1.0, 1.0, 1.0]
    assert d.status([0.9, 0.95, 0.9504], rigid, [True] * 3) == "converged"
    assert d.status([0.9, 0.95, 0.96], rigid, [True] * 3) == "not converged"
    assert d.status([0.9, 0.95, 0.9504], [1.0, 1.0, 1.01], [True] * 3) == "not converged"
    # a coarse level that is not valid makes the step invalid however well the rest agree
    assert d.status([0.9, 0.95, 0.9504], rigid, [False, True, True]) == "not valid"


def _runs(step_values: dict) -> pd.DataFrame:
    """Synthetic rows of compute()['runs']: step -> (depths per level, valid per level)."""
    rows = []
    same = {"case": 3, "dt_s": np.nan, "striking_velocity_m_s": 1000.0, "rigid_depth_m": 1.0}
    same |= {"rigid_tip_depth_m": 1.0, "mass_loss": 0.05, "junction_radius_m": 0.01}
    same |= {"static_load_fraction": 1.0, "sawtooth": 0, "staircase": 0, "odd_even_load": 0.0}
    for s in d.STEPS:
        depths, valid = step_values.get(s.key, ([0.9, 0.95, 0.9502], [True] * 3))
        for level, (depth, ok) in enumerate(zip(depths, valid)):
            row = {"step": s.key, "level": level, "nodes": 128 * 2**level, "depth_m": depth}
            row |= {"tip_depth_m": depth, "valid": ok}
            rows.append(same | row | {"reason": "stopped" if ok else "folded contour"})
    return pd.DataFrame(rows)


def test_steps_table_never_quotes_a_step_that_is_not_valid_or_not_converged():
    runs = _runs(
        {
            "printed": ([0.97, 0.98, 0.9801], [True] * 3),
            "admissible": ([0.75, 0.78, 0.7801], [True] * 3),
            "pinned": ([0.9, 0.95, 0.9501], [True, False, True]),
            "sliding": ([0.8, 0.85, 0.87], [True] * 3),
        }
    )
    t = d.steps_table(runs).set_index("step")
    assert t.loc["pinned", "status"] == "not valid"
    assert t.loc["sliding", "status"] == "not converged"
    for key in ("pinned", "sliding"):
        assert np.isnan(
            t.loc[key, ["effect", "tip_effect", "share", "mass_loss"]].astype(float)
        ).all()
    assert t.loc["printed", "effect"] == pytest.approx(0.0199)
    assert t.loc["admissible", "share"] == pytest.approx(1.0)
    numbers = d.numbers(
        t.reset_index(), pd.DataFrame(columns=["case", "level"]), d.sawtooth_table(runs)
    )
    assert "decomp_c3_pinned_pct" not in numbers and "decomp_c3_sliding_pct" not in numbers
    assert numbers["decomp_c3_sliding_status"] == "not converged"
    html = steps_html(t.reset_index())
    assert "nan" not in html and "not valid" in html
    fig, drawn = ladder_figure(t.reset_index())
    drawn = drawn.set_index("step")
    assert np.isnan(drawn.loc["pinned", "to_pct"]) and np.isnan(drawn.loc["sliding", "to_pct"])
    for patch in fig.axes[0].patches:  # every bar carries its step's style key and colour
        assert patch.get_gid() in STYLES
    plt.close(fig)


def test_every_step_has_a_style():
    assert set(STEP_KEYS) == set(d.STEP) and set(STEP_KEYS.values()) <= set(STYLES)


def test_odd_even_load_sees_the_zigzag_only_in_the_dynamic_load():
    h = np.linspace(0.0, 0.03, 41)
    r = 0.01 * np.sqrt(h / h[-1])
    assert d.odd_even_load(d.Nose(r, h)) == pytest.approx(0.0, abs=0.02)
    zig = r.copy()
    zig[-21:-1] += 2e-4 * (-1.0) ** np.arange(20)
    assert abs(d.odd_even_load(d.Nose(zig, h))) > 0.02


def test_printed_scheme_has_the_smallest_effect_at_the_case3_shot():
    """Issue 18: pinned and loaded junctions take more depth off than the scheme as printed (at
    the coarsest level, 128 segments)."""
    v = d.fastest_shot(3)
    assert v == 1024.0  # the data's fastest shot of case 3
    rows = {k: d.run_step((3, v, k, 0)) for k in ("printed", "pinned", "loaded")}
    assert all(row["valid"] for row in rows.values())
    e = {k: d.effect(row["depth_m"], row["rigid_depth_m"]) for k, row in rows.items()}
    assert e["printed"] > 0.0  # shallower than rigid
    assert e["pinned"] > e["printed"] and e["loaded"] > e["printed"]
    assert rows["printed"]["junction_radius_m"] < 0.999 * rows["pinned"]["junction_radius_m"]


def test_ladder_is_legible_on_a_phone():
    """Every text of the ladder at the rc sizes or larger, and at least the phone minimum in CSS
    px once the PNG is shown in the phone's column."""
    from figure_helpers import PHONE_MIN_FONT_PX, book_png, phone_font_px, rc_min_font_pt

    t = d.steps_table(_runs({}))
    fig, width, dpi = book_png(lambda: ladder_figure(t))
    sizes = [x.get_fontsize() for x in fig.findobj(matplotlib.text.Text) if x.get_text()]
    plt.close(fig)
    assert min(sizes) >= rc_min_font_pt()
    assert phone_font_px(min(sizes), width, dpi) >= PHONE_MIN_FONT_PX


def test_breakdown_velocity_brackets_the_change_of_validity():
    """At the coarsest level the bisection ends with a valid run below and an invalid one above,
    within V_TOL, both above the fastest shot."""
    from replicate import procedure, simulate
    from replicate.cases import case

    cut = d.breakdown_velocity((3, 0))
    assert d.fastest_shot(3) <= cut["valid_to_m_s"] < cut["invalid_from_m_s"]
    assert cut["invalid_from_m_s"] - cut["valid_to_m_s"] <= d.V_TOL
    num, opts = d.level_numerics("paper", 0)
    below = simulate(case(3), cut["valid_to_m_s"], scheme="paper", numerics=num, **opts)
    above = simulate(case(3), cut["invalid_from_m_s"], scheme="paper", numerics=num, **opts)
    assert below.valid and not above.valid
    assert above.reason == cut["reason"] != "stopped" and cut["reason"] in procedure.REASONS
