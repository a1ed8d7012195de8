"""The kernels run as plain Python (NUMBA_DISABLE_JIT=1) and give the compiled runs' numbers, so
they can be debugged with a Python debugger (issue 12, item 6)."""

import json
import os
import subprocess
import sys

import pytest

RUNS = """
import json, sys
import replicate as rp
from replicate.cases import case
c = case(3)
out = {}
for scheme, dt in (("godunov", None), ("paper", 2e-6)):
    for friction in (0.0, 0.1):
        res = rp.simulate(c.projectile, c.target, 300.0, forcing=c.forcing, scheme=scheme,
                          friction=friction, numerics=rp.Numerics(dt=dt, nodes=16))
        out[f"{scheme} {friction}"] = [res.depth, res.mass_loss, res.reason, res.steps,
                                       float(res.nose.h.sum()), float(res.nose.r.sum())]
json.dump(out, sys.stdout)
"""


def runs(disable_jit: bool) -> dict:
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1" if disable_jit else "0"}
    done = subprocess.run(
        [sys.executable, "-c", RUNS], env=env, capture_output=True, text=True, check=True
    )
    return json.loads(done.stdout)


def test_plain_python_kernels_give_the_compiled_numbers():
    compiled, plain = runs(False), runs(True)
    assert (
        compiled.keys() == plain.keys() == {"godunov 0.0", "godunov 0.1", "paper 0.0", "paper 0.1"}
    )
    for key, (depth, mass_loss, reason, steps, h, r) in compiled.items():
        p_depth, p_mass_loss, p_reason, p_steps, p_h, p_r = plain[key]
        assert (p_reason, p_steps) == (reason, steps), key
        assert mass_loss > 1e-3, key  # the runs abrade: the comparison is not of two zeros
        for a, b in ((depth, p_depth), (mass_loss, p_mass_loss), (h, p_h), (r, p_r)):
            assert b == pytest.approx(a, rel=1e-12, abs=0), key
