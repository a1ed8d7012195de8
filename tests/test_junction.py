"""The paper scheme's junction options (issue 18): the scheme as printed and its two repairs."""

import itertools

import numpy as np
import pytest

import replicate as rp
from replicate.cases import case
from replicate.procedure import REASONS, TIP_RULES
from replicate.schemes import paper

C3, C5 = case(3), case(5)
V_RANGE = np.linspace(200.0, 1500.0, 7)
# Recorded from the code before the junction options existed (commit 891b8c4, which pinned the
# junction at r = a): depth and mass loss as float.hex, steps, per (case, velocity, tip rule).
PINNED = {
    (3, 800.0, "mirror"): ("0x1.7db96ac66bad8p-1", "0x1.5aa8a1940f9a0p-5", 7747),
    (3, 800.0, "one-sided"): ("0x1.7db58078979b2p-1", "0x1.5aa8ca8ee4ee0p-5", 7747),
    (3, 800.0, "remesh"): ("0x1.7c45b9e7fa9fbp-1", "0x1.5f0ca3182d3c0p-5", 7717),
    (3, 1024.0, "mirror"): ("0x1.19e5c3c505125p+0", "0x1.f7079ba4d0930p-5", 9169),
    (3, 1024.0, "one-sided"): ("0x1.19dcb353780d5p+0", "0x1.f70931f751680p-5", 9168),
    (3, 1024.0, "remesh"): ("0x1.1532a512418c9p+0", "0x1.021380d09c8c8p-4", 9032),
    (5, 1162.0, "mirror"): ("0x1.639b9b25533a1p+0", "0x1.44edb474025f0p-5", 10419),
    (5, 1162.0, "one-sided"): ("0x1.638fb57b7a497p+0", "0x1.44ee086d0ad50p-5", 10418),
    (5, 1162.0, "remesh"): ("0x1.5ffb74e427ac2p+0", "0x1.479372bbf2920p-5", 10323),
}


@pytest.mark.parametrize("key", PINNED, ids=lambda k: f"case{k[0]}-{k[1]:.0f}-{k[2]}")
def test_pinned_junction_is_bit_identical_to_the_code_before_the_options(key):
    c, v, tip = key
    res = rp.simulate(case(c), v, scheme="paper", tip=tip, junction="pinned")
    assert (res.depth.hex(), res.mass_loss.hex(), res.steps) == PINNED[key]


def test_pinned_with_the_sliding_law_and_the_crater_is_bit_identical_too():
    res = rp.simulate(C3, 1024.0, scheme="paper", law="sliding", crater=True, junction="pinned")
    assert (res.depth.hex(), res.mass_loss.hex(), res.steps) == (
        "0x1.1e0f9ae414330p+0",
        "0x1.adb2997b769e0p-5",
        9218,
    )


@pytest.mark.parametrize("c", [C3, C5], ids=["case3", "case5"])
def test_printed_scheme_reaches_the_exact_rigid_depth(c):
    table = rp.sweep(c, V_RANGE, abrasion=False, scheme="paper")
    exact = rp.rigid_depth(c.projectile, c.forcing, V_RANGE)
    assert np.max(np.abs(table["depth_m"] / exact - 1)) < 2e-3


@pytest.mark.parametrize("junction", paper.JUNCTIONS)
def test_final_mass_is_the_shank_and_the_contour(junction):
    # printed: the shank keeps its mass; pinned and loaded: the shank starts at the junction
    c, nodes = C3, 128
    res = rp.simulate(c, 1024.0, scheme="paper", junction=junction)
    contour = paper.Contour(c.projectile, nodes)
    rho, a = c.projectile.density, c.projectile.radius
    shank = contour.shank_mass
    if junction != "printed":
        shank -= rho * np.pi * a**2 * (res.nose.h[-1] - contour.h[-1])
    assert res.m[-1] == pytest.approx(shank + rho * res.nose.volume, rel=1e-12, abs=0)
    assert res.valid


def test_printed_junction_moves_inward_and_the_pinned_one_stays():
    runs = {j: rp.simulate(C3, 1024.0, scheme="paper", junction=j) for j in paper.JUNCTIONS}
    a = C3.projectile.radius
    assert runs["pinned"].nose.r[-1] == a
    assert 0.85 * a < runs["printed"].nose.r[-1] < 0.95 * a
    assert runs["printed"].nose.r[-1] < runs["loaded"].nose.r[-1] < a


@pytest.mark.parametrize("c, v", [(C3, 1024.0), (C5, 1162.0)], ids=["case3", "case5"])
def test_pinned_and_loaded_give_a_larger_abrasion_effect_than_printed(c, v):
    rigid = rp.rigid_depth(c.projectile, c.forcing, v)
    effect = {
        j: rp.simulate(c, v, scheme="paper", junction=j).depth / rigid - 1 for j in paper.JUNCTIONS
    }
    assert effect["printed"] < 0
    assert effect["pinned"] < effect["printed"] and effect["loaded"] < effect["printed"]


@pytest.mark.parametrize(
    "junction, zigzag", [("printed", 0), ("pinned", 19), ("loaded", 0)], ids=str
)
def test_sawtooth_count_per_junction_option(junction, zigzag):
    # pinned: the radii zigzag next to the junction (odd-even sign changes of the increments);
    # every option: a staircase of alternately long and short increments (second differences)
    nose = rp.simulate(C3, 1024.0, scheme="paper", junction=junction).nose
    assert nose.sawtooth(20) == zigzag
    assert nose.sawtooth(20, order=2) == 18
    assert rp.simulate(C3, 1024.0, scheme="godunov").nose.sawtooth(20) == 0


def test_sawtooth_counts_odd_even_patterns():
    nose = rp.Nose(np.r_[0.0, np.tile([1.0, 0.5], 10), 1.0], np.arange(22.0))
    assert nose.sawtooth(20) == 19
    assert rp.Nose(np.linspace(0, 1, 30), np.arange(30.0)).sawtooth(20) == 0


COMBOS = list(
    itertools.product(
        paper.JUNCTIONS, TIP_RULES, rp.procedure.LAWS, (False, True), rp.procedure.LOADS
    )
)


@pytest.mark.parametrize("junction, tip, law, crater, load", COMBOS, ids=str)
def test_every_combination_reports_a_reason_and_valid_runs_are_physical(
    junction, tip, law, crater, load
):
    table = rp.sweep(
        C3,
        [600.0, 1500.0, 2500.0],
        scheme="paper",
        junction=junction,
        tip=tip,
        law=law,
        crater=crater,
        load=load,
        numerics=rp.Numerics(nodes=16, dt=2e-6),
    )
    assert set(table["reason"]) <= set(REASONS)
    ok = table[table["valid"]]
    assert (ok["reason"] == "stopped").all() and (ok["mass_loss"] >= 0).all()
    assert table["valid"].iloc[0]  # 600 m/s is well inside every variant's range


def test_junction_is_a_paper_scheme_option():
    with pytest.raises(TypeError, match=r"scheme='godunov' takes no option 'junction'"):
        rp.simulate(C3, 800.0, junction="printed")
    with pytest.raises(ValueError, match=r"junction must be one of 'printed', 'pinned', 'loaded'"):
        rp.simulate(C3, 800.0, scheme="paper", junction="free")


def test_printed_run_warns_of_the_unloaded_shank_face():
    res = rp.simulate(C3, 1024.0, scheme="paper")
    exposed = 1 - (res.nose.r[-1] / C3.projectile.radius) ** 2
    assert res.valid and exposed > paper.EXPOSED_FACE
    assert (
        len(res.warnings) == 1
        and f"exposed {100 * exposed:.1f} % of the shank face" in (res.warnings[0])
    )
    for junction in ("pinned", "loaded"):
        assert rp.simulate(C3, 1024.0, scheme="paper", junction=junction).warnings == ()
    slow = rp.simulate(C3, 300.0, scheme="paper")  # r_J = 10.13 mm: 0.4 % of the face exposed
    assert slow.valid and slow.warnings == ()
