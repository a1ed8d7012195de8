"""The plain-Python transcription of Eqs. (8)-(22) (benchmarks/baseline.py) against scheme="paper".

The benchmark harness and the performance figures are tested in tests/test_benchmarks.py."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import replicate as rp
from replicate.cases import case

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import baseline

DT, NODES = 2e-6, 32
REL = 1e-9


def both(n, v, abrasion=True, mu=0.0, dt=DT, nodes=NODES, **kw):
    c = case(n)
    numerics = {k: kw.pop(k) for k in ("t_max", "max_steps") if k in kw}
    pkg = rp.simulate(
        c.projectile,
        c.target,
        v,
        forcing=c.forcing,
        abrasion=abrasion,
        friction=mu,
        scheme="paper",
        numerics=rp.Numerics(dt=dt, nodes=nodes, **numerics),
        **kw,
    )
    base = baseline.simulate(
        c.projectile,
        c.target,
        v,
        forcing=c.forcing,
        abrasion=abrasion,
        friction=mu,
        dt=dt,
        nodes=nodes,
        **numerics,
        **kw,
    )
    return pkg, base


def close(a, b, rel=REL, floor=1e-15):
    return abs(a - b) <= rel * abs(b) + floor


@pytest.mark.parametrize("n,v", [(3, 300.0), (3, 900.0), (5, 500.0), (5, 1400.0)])
@pytest.mark.parametrize("abrasion", [True, False])
@pytest.mark.parametrize("mu", [0.0, 0.1])
@pytest.mark.parametrize("junction", ["printed", "pinned"])
def test_baseline_equals_paper_scheme(n, v, abrasion, mu, junction):
    pkg, base = both(n, v, abrasion, mu, junction=junction)
    assert base.reason == pkg.reason == "stopped"
    assert base.steps == pkg.steps
    assert close(base.depth, pkg.depth)
    assert close(base.mass_loss, pkg.mass_loss, floor=1e-13)
    if abrasion:
        assert pkg.mass_loss > 1e-3  # the comparison is not of two zeros
    # histories and the final contour, not only the end values
    assert np.allclose(base.z, pkg.z, rtol=REL, atol=1e-15)
    assert np.allclose(base.v, pkg.v, rtol=REL, atol=1e-9)
    assert np.allclose(base.m, pkg.m, rtol=REL, atol=0)
    a = c_radius(n)
    assert np.allclose(base.r, pkg.nose.r, rtol=0, atol=REL * a)
    assert np.allclose(base.h, pkg.nose.h, rtol=0, atol=REL * a)


def c_radius(n):
    return case(n).projectile.radius


def test_baseline_equals_paper_scheme_other_constants():
    pkg, base = both(3, 800.0, p=0.03, q=0.7)
    assert close(base.depth, pkg.depth) and close(base.mass_loss, pkg.mass_loss)
    ref, _ = both(3, 800.0)
    assert not close(base.mass_loss, ref.mass_loss, rel=1e-3)  # p, q reached the baseline


@pytest.mark.parametrize(
    "limit,reason", [({"t_max": 2e-4}, "time limit"), ({"max_steps": 40}, "step limit")]
)
def test_baseline_stop_rules(limit, reason):
    pkg, base = both(5, 1000.0, **limit)
    assert base.reason == pkg.reason == reason
    assert base.steps == pkg.steps
    assert close(base.depth, pkg.depth) and close(base.mass_loss, pkg.mass_loss)


def test_baseline_nose_exhausted():
    c = case(3)
    p = c.projectile
    short = rp.Projectile(
        mass=p.mass,
        diameter=p.diameter,
        crh=p.crh,
        length=p.nose_length * (1 + 1e-3),
        density=p.density,
        yield_strength=p.yield_strength,
    )
    pkg = rp.simulate(
        short,
        c.target,
        1200.0,
        forcing=c.forcing,
        scheme="paper",
        numerics=rp.Numerics(dt=DT, nodes=NODES),
    )
    base = baseline.simulate(short, c.target, 1200.0, forcing=c.forcing, dt=DT, nodes=NODES)
    assert base.reason == pkg.reason == "nose exhausted"
    assert base.steps == pkg.steps
    assert close(base.depth, pkg.depth) and close(base.mass_loss, pkg.mass_loss)


def test_baseline_reports_the_same_breakdown():
    """Issue 11's R-B: the contour folds; both stop at the same step with the same reason."""
    proj = rp.Projectile(0.478, 0.0203, 1.0, 0.203, 7810.0, 1481e6)
    targ = rp.Target(2300.0, 20e6, 7.0)
    forcing = rp.Forcing.forrestal(targ)
    pkg = rp.simulate(
        proj, targ, 1599.0, friction=0.1, scheme="paper", numerics=rp.Numerics(dt=DT, nodes=NODES)
    )
    base = baseline.simulate(proj, targ, 1599.0, forcing=forcing, friction=0.1, dt=DT, nodes=NODES)
    assert base.reason == pkg.reason == "folded contour"
    assert base.steps == pkg.steps
    assert close(base.depth, pkg.depth) and close(base.mass_loss, pkg.mass_loss)


def test_tolerance_is_tight_enough_to_fail():
    """A 1 % change of dt moves the depth by far more than the 1e-9 tolerance."""
    pkg, _ = both(3, 900.0)
    _, other = both(3, 900.0, dt=DT * 1.01)
    assert not close(other.depth, pkg.depth)


def test_baseline_independent_checks():
    """Against laws that do not use the node scheme: m0 at t = 0, and the exact rigid-body depth."""
    c = case(3)
    for v in (400.0, 1200.0):
        rigid = baseline.simulate(
            c.projectile, c.target, v, forcing=c.forcing, abrasion=False, dt=DT, nodes=64
        )
        assert math.isclose(rigid.m[0], c.projectile.mass, rel_tol=1e-13)
        assert abs(rigid.mass_loss) < 1e-13
        # a 64-segment polygon nose and first-order steps: within 1 % of the exact depth
        assert math.isclose(rigid.depth, rp.rigid_depth(c.projectile, c.forcing, v), rel_tol=1e-2)
    worn = baseline.simulate(c.projectile, c.target, 1000.0, forcing=c.forcing, dt=DT, nodes=64)
    exact = rp.mass_loss_exact(1000.0, c.projectile, c.target)
    assert math.isclose(worn.mass_loss, exact, rel_tol=0.05)  # Eq. (4), up to the scheme's error
    assert worn.r[0] == 0.0 or worn.r[0] < 1e-12  # the tip stays on the axis
