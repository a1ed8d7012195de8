"""Sensitivity of depth and mass loss to the inputs: elasticities d ln y / d ln x at one velocity.

SI units; mass losses are fractions.
"""

from __future__ import annotations

import dataclasses
import math

import pandas as pd

from replicate.cases import case
from replicate.forcing import Forcing
from replicate.geometry import Projectile
from replicate.laws import P_PAPER, Q_PAPER, hardness_group
from replicate.procedure import Numerics, sweep
from replicate.target import Target

__all__ = ["SENSITIVITY_INPUTS", "base_inputs", "elasticities", "mass_loss_elasticity_exact"]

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


def _evaluate(
    number: int, velocity: float, values: dict, numerics, scheme: str = "godunov"
) -> tuple[float, float]:
    """Depth (m) and mass loss of case ``number`` with the inputs ``values`` (see SENSITIVITY_INPUTS)."""
    c = case(number)
    pr = c.projectile
    proj = Projectile(
        mass=values["m"],
        diameter=values["d"],
        crh=values["CRH"],
        length=pr.length,
        density=pr.density,
        yield_strength=pr.yield_strength,
    )
    targ = Target(density=c.target.density, strength=c.target.strength, mohs=values["Moh"])
    forcing = Forcing(A=values["A"], B=c.forcing.B, C=values["C"])
    res = sweep(
        proj,
        targ,
        [velocity],
        forcing=forcing,
        p=values["p"],
        q=values["q"],
        friction=values["mu"],
        scheme=scheme,
        numerics=numerics,
    )
    return float(res["depth_m"].iloc[0]), float(res["mass_loss"].iloc[0])


def base_inputs(number: int) -> dict:
    """The paper's values of the inputs of :data:`SENSITIVITY_INPUTS` for case ``number`` (mu = 0)."""
    c = case(number)
    return {
        "p": P_PAPER,
        "q": Q_PAPER,
        "Moh": c.target.mohs,
        "A": c.forcing.A,
        "C": c.forcing.C,
        "mu": 0.0,
        "CRH": c.projectile.crh,
        "d": c.projectile.diameter,
        "m": c.projectile.mass,
    }


def mass_loss_elasticity_exact(
    name: str, number: int, velocity: float, values: dict | None = None
) -> float:
    """Analytic d ln(dm/m0) / d ln x of the exact mass loss 1 - exp(-p X^q), X = Moh rho_t Vs^2/(2 Y_p).

    With u = p X^q: E_p = u e^-u / (1 - e^-u), E_Moh = q E_p, E_q = q ln(X) E_p, and 0 for every
    input that does not enter Eq. (4)'s integral (A, C, mu, CRH, d, m).
    """
    c = case(number)
    values = base_inputs(number) if values is None else values
    target = dataclasses.replace(c.target, mohs=values["Moh"])
    x = hardness_group(c.projectile, target) * velocity**2  # Eq. (2)'s group X
    u = values["p"] * x ** values["q"]
    e_p = u / math.expm1(u)
    return {"p": e_p, "Moh": values["q"] * e_p, "q": values["q"] * math.log(x) * e_p}.get(name, 0.0)


def elasticities(
    case_numbers=(3, 5),
    velocity: float = 1000.0,
    steps=(0.01, 0.02),
    friction_base: float = 0.1,
    *,
    schemes=("godunov", "paper"),
    numerics: Numerics | None = None,
) -> pd.DataFrame:
    """Elasticities d ln y / d ln x of depth and mass loss at ``velocity``, by central differences.

    E = [ln y(x (1+h)) - ln y(x (1-h))] / [ln(1+h) - ln(1-h)] for each relative step h in
    ``steps`` (the step-size check). Inputs: :data:`SENSITIVITY_INPUTS`, at the paper's values
    (:func:`base_inputs`, mu = 0), the paper's forcing, for each scheme. mu = 0 has no elasticity
    (x = 0), so the mu row is taken at mu = ``friction_base`` with the other inputs unchanged.
    Changing d, CRH or m keeps the other two and the length fixed (m changes the shank).

    Returns
    -------
    pandas.DataFrame
        Columns ``scheme``, ``case``, ``input``, ``description``, ``base_value``, ``unit``,
        ``step``, ``elasticity_depth``, ``elasticity_mass_loss``, ``elasticity_mass_loss_exact``
        (analytic, :func:`mass_loss_elasticity_exact`), ``depth_base_m``, ``mass_loss_base``.
    """
    rows = []
    for scheme in schemes:
        for number in case_numbers:
            bases = {}
            for name, (desc, unit) in SENSITIVITY_INPUTS.items():
                values = base_inputs(number)
                if name == "mu":
                    values["mu"] = friction_base
                if values["mu"] not in bases:
                    bases[values["mu"]] = _evaluate(number, velocity, values, numerics, scheme)
                d0, ml0 = bases[values["mu"]]
                for h in steps:
                    up, dn = dict(values), dict(values)
                    up[name] *= 1.0 + h
                    dn[name] *= 1.0 - h
                    dp, mp = _evaluate(number, velocity, up, numerics, scheme)
                    dm, mm = _evaluate(number, velocity, dn, numerics, scheme)
                    span = math.log1p(h) - math.log1p(-h)
                    rows.append(
                        {
                            "scheme": scheme,
                            "case": number,
                            "input": name,
                            "description": desc,
                            "base_value": values[name],
                            "unit": unit,
                            "step": h,
                            "elasticity_depth": (math.log(dp) - math.log(dm)) / span,
                            "elasticity_mass_loss": (math.log(mp) - math.log(mm)) / span,
                            "elasticity_mass_loss_exact": mass_loss_elasticity_exact(
                                name, number, velocity, values
                            ),
                            "depth_base_m": d0,
                            "mass_loss_base": ml0,
                        }
                    )
    return pd.DataFrame(rows)
