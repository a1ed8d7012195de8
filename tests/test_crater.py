"""Forrestal's crater (issue 14, item 2): simulate(..., crater=True)."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import replicate as rp
from replicate.cases import case
from replicate.forcing import intact_force, intact_integrals
from replicate.procedure import CRATER_RADII, crater_slope
from replicate.stepping import crater_step

C3, C5 = case(3), case(5)
V_RANGE = np.linspace(200.0, 1500.0, 14)
#: Rigid limit against forrestal_depth: the default scheme's error is its discrete nose factor
#: (O(dr^2); measured 2.1e-4 at 128 cells, the same as without the crater, 1.6e-5 at 512); the
#: paper scheme is first order in time with a_0 = 0 (measured 3.1e-4; its rigid runs without
#: the crater are within 9.2e-4 of the closed form).
TOLERANCE = {"godunov": 5e-4, "paper": 1.5e-3}


def test_crater_slope_is_forrestals():
    for c in (C3, C5):
        p, f = c.projectile, c.forcing
        a, m, n = p.radius, p.mass, p.nose_factor
        for v in (150.0, 700.0, 1500.0):
            slope, v1 = crater_slope(p, f, v)
            v1_forrestal = math.sqrt(
                (m * v**2 - 4 * math.pi * a**3 * f.A) / (m + 4 * math.pi * a**3 * n * f.C)
            )
            assert v1 == pytest.approx(v1_forrestal, rel=1e-12)
            assert slope == pytest.approx(math.pi * a * (f.A + n * f.C * v1**2) / 4, rel=1e-12)
        # stops in the crater: V1 = 0 and c = pi a A / 4
        slope, v1 = crater_slope(p, f, 100.0)
        assert v1 == 0.0 and slope == pytest.approx(math.pi * a * f.A / 4, rel=1e-12)


def test_crater_energy_balance_with_a_linear_term_and_friction():
    p, forcing, mu = C3.projectile, rp.Forcing(5e8, 3e4, 2300.0), 0.1
    depth = CRATER_RADII * p.radius
    for v in (300.0, 1200.0):
        slope, v1 = crater_slope(p, forcing, v, mu)
        assert slope * depth == pytest.approx(
            intact_force(forcing, intact_integrals(p, mu), v1), rel=1e-12
        )
        assert 0.5 * p.mass * (v**2 - v1**2) == pytest.approx(0.5 * slope * depth**2, rel=1e-12)


@pytest.mark.parametrize("scheme", ["godunov", "paper"])
@pytest.mark.parametrize("c", [C3, C5], ids=["case3", "case5"])
def test_rigid_limit_is_forrestal_depth(c, scheme):
    v = np.r_[60.0, 100.0, V_RANGE]  # the first two stop inside the crater
    table = rp.sweep(
        c.projectile, c.target, v, forcing=c.forcing, abrasion=False, crater=True, scheme=scheme
    )
    exact = rp.forrestal_depth(c.projectile, c.target, v, forcing=c.forcing)
    assert table.valid.all()
    assert np.max(np.abs(table["depth_m"] / exact - 1)) < TOLERANCE[scheme]
    assert np.array_equal(table["depth_m"], table["tip_depth_m"])


def test_rigid_limit_converges_to_forrestal_depth():
    c = C3
    errors = []
    for nodes in (128, 512):
        table = rp.sweep(
            c.projectile,
            c.target,
            V_RANGE,
            forcing=c.forcing,
            abrasion=False,
            crater=True,
            numerics=rp.Numerics(nodes=nodes),
        )
        exact = rp.forrestal_depth(c.projectile, c.target, V_RANGE, forcing=c.forcing)
        errors.append(np.max(np.abs(table["depth_m"] / exact - 1)))
    assert errors[1] < 5e-5 and errors[1] < errors[0] / 8  # second order in the cell width


@pytest.mark.parametrize("scheme", ["godunov", "paper"])
def test_crater_force_grows_linearly_then_meets_the_tunnel(scheme):
    c, v = C3, 900.0
    res = rp.simulate(
        c.projectile, c.target, v, forcing=c.forcing, abrasion=False, crater=True, scheme=scheme
    )
    slope, v1 = crater_slope(c.projectile, c.forcing, v)
    depth = CRATER_RADII * c.projectile.radius
    force = res.a * res.m
    inside = (res.z > 0) & (res.z < depth)
    assert inside.sum() >= 3
    assert force[inside] == pytest.approx(slope * res.z[inside], rel=1e-9)
    # the step ends at the crater's depth, at Forrestal's V1
    k = np.argmin(np.abs(res.z - depth))
    assert res.z[k] == pytest.approx(depth, rel=1e-9)
    assert res.v[k] == pytest.approx(v1, rel=2e-3)


def test_crater_step_lands_on_the_depth():
    z, v, acc, depth = 0.03, 800.0, -5e5, 0.0406
    dt = crater_step(1e-4, z, v, acc, depth)
    assert z + v * dt + 0.5 * acc * dt * dt == pytest.approx(depth, rel=1e-14)
    assert crater_step(1e-6, z, v, acc, depth) == 1e-6  # ends before the depth: unchanged
    assert crater_step(1e-4, depth, v, acc, depth) == 1e-4  # at the depth: unchanged
    assert crater_step(1e-2, z, 10.0, acc, depth) == 1e-2  # stops before the depth: unchanged


@pytest.mark.parametrize("scheme", ["godunov", "paper"])
@pytest.mark.parametrize("c,v", [(C3, 1024.0), (C5, 1162.0)], ids=["case3", "case5"])
def test_abrasion_in_the_crater(c, v, scheme):
    """The crater's load abrades like the tunnel's (scaled by c z / F): the mass loss is that of
    the tunnel-only run (Eq. (4) depends on Vs alone), the depth grows by about the rigid runs'
    difference, and the runs stay valid."""
    runs = {
        cr: [
            rp.simulate(
                c.projectile,
                c.target,
                v,
                forcing=c.forcing,
                crater=cr,
                abrasion=ab,
                scheme=scheme,
            )
            for ab in (True, False)
        ]
        for cr in (False, True)
    }
    (worn, rigid), (worn_cr, rigid_cr) = runs[False], runs[True]
    assert worn_cr.valid and rigid_cr.valid
    assert worn_cr.mass_loss == pytest.approx(worn.mass_loss, rel=2e-3)
    if scheme == "godunov":
        assert worn_cr.mass_loss == pytest.approx(
            rp.mass_loss_exact(v, c.projectile, c.target), rel=1e-3
        )
    gain, gain_rigid = worn_cr.depth - worn.depth, rigid_cr.depth - rigid.depth
    assert gain == pytest.approx(gain_rigid, rel=0.02)
    assert worn_cr.tip_recession == pytest.approx(worn.tip_recession, rel=1e-2)


def test_crater_must_be_a_bool():
    with pytest.raises(TypeError, match="crater must be True or False"):
        rp.simulate(C3.projectile, C3.target, 500.0, forcing=C3.forcing, crater="yes")


RUNS = """
import json, sys
import replicate as rp
c = rp.case(3)
out = {}
for name, kw in (
    ("godunov sliding crater", dict(law="sliding", crater=True)),
    ("paper remesh", dict(scheme="paper", tip="remesh", numerics=rp.Numerics(dt=2e-6, nodes=16))),
    ("paper sliding crater", dict(scheme="paper", law="sliding", crater=True,
                                  numerics=rp.Numerics(dt=2e-6, nodes=16))),
    ("godunov false-nose friction", dict(load="false-nose", friction=0.1)),
    ("paper loaded false-nose crater", dict(scheme="paper", junction="loaded", load="false-nose",
                                            crater=True, numerics=rp.Numerics(dt=2e-6, nodes=16))),
):
    kw.setdefault("numerics", rp.Numerics(nodes=16))
    res = rp.simulate(c.projectile, c.target, 300.0, forcing=c.forcing, **kw)
    out[name] = [res.depth, res.mass_loss, res.reason, res.steps, float(res.nose.h.sum())]
json.dump(out, sys.stdout)
"""


def test_new_options_run_as_plain_python_with_the_compiled_numbers():
    def runs(disable_jit):
        env = {**os.environ, "NUMBA_DISABLE_JIT": "1" if disable_jit else "0"}
        done = subprocess.run(
            [sys.executable, "-c", RUNS], env=env, capture_output=True, text=True, check=True
        )
        return json.loads(done.stdout)

    compiled, plain = runs(False), runs(True)
    assert compiled.keys() == plain.keys() and len(compiled) == 5
    for key, (depth, mass_loss, reason, steps, h) in compiled.items():
        assert mass_loss > 1e-3, key
        assert plain[key][2:4] == [reason, steps], key
        for a, b in zip((depth, mass_loss, h), (plain[key][0], plain[key][1], plain[key][4])):
            assert b == pytest.approx(a, rel=1e-12, abs=0), key
