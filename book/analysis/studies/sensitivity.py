"""Sensitivity of depth and mass loss to the inputs: elasticities d ln y / d ln x at one velocity.

SI units; mass losses are fractions.
"""

from __future__ import annotations

import dataclasses
import math

import pandas as pd

from replicate.cases import case
from replicate.laws import P_PAPER, Q_PAPER, mass_loss_eq2
from replicate.procedure import sweep

#: The inputs of :func:`elasticities`: description and unit.
SENSITIVITY_INPUTS = {
    "p": ("Eq. (2) constant p", "1"),
    "q": ("Eq. (2) exponent q", "1"),
    "Moh": ("aggregate Mohs hardness", "1"),
    "A": ("forcing A (static)", "Pa"),
    "C": ("forcing C (inertial)", "kg/m^3"),
    "mu": ("friction coefficient", "1"),
    "CRH": ("nose caliber-radius-head", "1"),
    "d": ("projectile diameter", "m"),
    "m": ("projectile mass", "kg"),
}


def base_inputs(number: int) -> dict:
    """The paper's values of the inputs of :data:`SENSITIVITY_INPUTS` for case ``number`` (mu = 0)."""
    c = case(number)
    pr = c.projectile
    model = {"p": P_PAPER, "q": Q_PAPER, "Moh": c.target.mohs, "A": c.forcing.A, "C": c.forcing.C}
    return model | {"mu": 0.0, "CRH": pr.crh, "d": pr.diameter, "m": pr.mass}


def _evaluate(number: int, velocity: float, x: dict, scheme: str) -> tuple[float, float]:
    """Depth (m) and mass loss of case ``number`` with the inputs ``x`` (:func:`base_inputs`)."""
    c = case(number)
    proj = dataclasses.replace(c.projectile, mass=x["m"], diameter=x["d"], crh=x["CRH"])
    targ = dataclasses.replace(c.target, mohs=x["Moh"])
    forcing = dataclasses.replace(c.forcing, A=x["A"], C=x["C"])
    laws = {"p": x["p"], "q": x["q"], "friction": x["mu"], "scheme": scheme}
    res = sweep(proj, targ, [velocity], forcing=forcing, **laws)
    return float(res["depth_m"].iloc[0]), float(res["mass_loss"].iloc[0])


def mass_loss_elasticity_exact(name: str, number: int, velocity: float, values: dict) -> float:
    """Analytic d ln(dm/m0) / d ln x of the exact mass loss 1 - exp(-u), u = p X^q of Eq. (2).

    E_p = u e^-u / (1 - e^-u), E_Moh = q E_p, E_q = ln(X^q) E_p, and 0 for every input that does
    not enter Eq. (4)'s integral (A, C, mu, CRH, d, m); ``values`` as :func:`base_inputs`.
    """
    c = case(number)
    target = dataclasses.replace(c.target, mohs=values["Moh"])
    u = mass_loss_eq2(velocity, c.projectile, target, p=values["p"], q=values["q"])
    e_p = u / math.expm1(u)
    return {"p": e_p, "Moh": values["q"] * e_p, "q": math.log(u / values["p"]) * e_p}.get(name, 0.0)


def elasticities(
    case_numbers=(3, 5), velocity: float = 1000.0, steps=(0.01, 0.02), schemes=("godunov", "paper")
) -> pd.DataFrame:
    """Elasticities d ln y / d ln x of depth and mass loss at ``velocity``, by central differences.

    E = [ln y(x (1+h)) - ln y(x (1-h))] / [ln(1+h) - ln(1-h)] for each relative step h in
    ``steps`` (the step-size check). Inputs: :data:`SENSITIVITY_INPUTS`, at the paper's values
    (:func:`base_inputs`, mu = 0), the paper's forcing, for each scheme. mu = 0 has no elasticity
    (x = 0), so the mu row is taken at mu = 0.1 with the other inputs unchanged. Changing d, CRH
    or m keeps the other two and the length fixed (m changes the shank). Columns ``scheme``,
    ``case``, ``input``, ``description``, ``base_value``, ``unit``, ``step``, ``elasticity_depth``,
    ``elasticity_mass_loss``, ``elasticity_mass_loss_exact`` (:func:`mass_loss_elasticity_exact`),
    ``depth_base_m``, ``mass_loss_base``.
    """
    rows = []
    for scheme in schemes:
        for number in case_numbers:
            bases = {}
            for name, (desc, unit) in SENSITIVITY_INPUTS.items():
                values = base_inputs(number) | ({"mu": 0.1} if name == "mu" else {})
                if values["mu"] not in bases:
                    bases[values["mu"]] = _evaluate(number, velocity, values, scheme)
                for h in steps:
                    up, dn = (
                        _evaluate(number, velocity, values | {name: values[name] * f}, scheme)
                        for f in (1.0 + h, 1.0 - h)
                    )
                    span = math.log1p(h) - math.log1p(-h)
                    e_depth, e_ml = ((math.log(a) - math.log(b)) / span for a, b in zip(up, dn))
                    row = {"scheme": scheme, "case": number, "input": name, "description": desc}
                    row |= {"base_value": values[name], "unit": unit, "step": h}
                    row |= {"elasticity_depth": e_depth, "elasticity_mass_loss": e_ml}
                    e_exact = mass_loss_elasticity_exact(name, number, velocity, values)
                    row |= {"elasticity_mass_loss_exact": e_exact}
                    d0, ml0 = bases[values["mu"]]
                    rows.append(row | {"depth_base_m": d0, "mass_loss_base": ml0})
    return pd.DataFrame(rows)
