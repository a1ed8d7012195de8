"""The book's headline quantities: one definition each, called by every chapter that quotes one.

:func:`glue_headline` glues them under keys with one meaning each (``h_...``, :data:`UNITS`), so
that two chapters quoting a quantity quote the same number (tests/test_prose_numbers.py checks
it); a variant (another depth, refined numerics) is glued under its own key by its chapter.

The definitions (chosen): a case's *fastest shot* is its highest measured striking velocity, its
*yield strength* the projectile's that the paper gives for it; every headline number uses the
default numerics (:class:`Numerics`); the *abrasion effect on depth* is ``1 - depth / rigid
depth``, the body's displacement (the paper's depth, Eq. (8)) with abrasion over the closed form
(:func:`replicate.rigid_depth`), positive when abrasion makes the penetration shallower, NaN
(shown "n/a") for a run that is not valid. SI (m/s, Pa) and fractions; :func:`glue_headline`
converts for display (m/s, MPa, percent).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from myst_nb import glue as _glue

from replicate.cases import case
from replicate.closed_form import rigid_depth
from replicate.laws import mass_loss_exact
from replicate.procedure import SCHEMES, Numerics, simulate, sweep

#: The schemes' names in the book's prose and tables.
NAMES = {"paper": "the paper's scheme", "godunov": "the Godunov scheme"}
#: Display unit of each headline key, by prefix (for the test that no chapter types one).
UNITS = {
    "h_v_fastest_": "m/s",
    "h_yield_": "MPa",
    "h_effect_": "%",
    "h_converged_to_": "m/s",
    "h_first_failure_": "m/s",
    "h_exact_gap_": "%",
}


def stable(value, digits: int = 6):
    """``value`` rounded to ``digits`` significant digits (integers and non-numbers unchanged), for
    the numbers the book stores: the last bits of a float move with harmless changes of the
    arithmetic, and the stored outputs must not."""
    if isinstance(value, bool) or not isinstance(value, float | np.floating):
        return value
    return float(f"{float(value):.{digits}g}")


def glue(key: str, value) -> None:
    """myst-nb's glue (display=False) of :func:`stable` ``value`` for the prose, numpy scalars as
    Python numbers (so that {glue:text}`key:.2f` can format them)."""
    _glue(key, stable(value.item() if isinstance(value, np.generic) else value), display=False)


def fastest_shot(case_number: int) -> float:
    """The highest measured striking velocity of a case, in m/s."""
    return float(case(case_number).shots()["striking_velocity_m_s"].max())


def abrasion_effect(depth_m, rigid_depth_m):
    """The abrasion effect on depth (a fraction)."""
    return 1.0 - np.asarray(depth_m, dtype=float) / np.asarray(rigid_depth_m, dtype=float)


def valid_tip_depth(runs: pd.DataFrame) -> pd.Series:
    """The tip depth in m of each run of a :func:`replicate.sweep` frame, NaN where not valid."""
    return runs["tip_depth_m"].where(runs["valid"])


def run_at(case_number: int, scheme: str, velocity_m_s: float | None = None):
    """One run at the default numerics and the closed-form rigid depth in m, ``(result, rigid)``,
    at ``velocity_m_s`` (default: the case's :func:`fastest_shot`)."""
    c = case(case_number)
    v = fastest_shot(case_number) if velocity_m_s is None else float(velocity_m_s)
    return simulate(c, v, scheme=scheme), float(rigid_depth(c.projectile, c.forcing, v))


def effect_at(case_number: int, scheme: str) -> float:
    """The abrasion effect on depth of :func:`run_at` (NaN if the run is not valid)."""
    run, rigid = run_at(case_number, scheme)
    return float(abrasion_effect(run.depth, rigid)) if run.valid else float("nan")


def converged_range(cmap: pd.DataFrame) -> pd.DataFrame:
    """Per case and scheme of a convergence map (:func:`analysis.studies.artefact.convergence_map`)
    where the scheme converges: from the map's lowest velocity to ``converged_to_m_s`` (NaN if the
    lowest does not), and ``first_failure_m_s``, the lowest that does not (NaN if none)."""
    out = []
    for (n, scheme), g in cmap.sort_values("striking_velocity_m_s").groupby(["case", "scheme"]):
        v, bad = g["striking_velocity_m_s"].to_numpy(), np.flatnonzero(~g["converged"].to_numpy())
        first = bad[0] if bad.size else v.size
        top = float(v[first - 1]) if first > 0 else np.nan
        failure = float(v[first]) if bad.size else np.nan
        out.append((n, scheme, float(v[0]), top, failure))
    columns = ["case", "scheme", "from_m_s", "converged_to_m_s", "first_failure_m_s"]
    return pd.DataFrame(out, columns=columns)


def exact_gap(case_number: int, scheme: str, cmap: pd.DataFrame) -> float:
    """Largest ``|mass loss / exact integral of Eq. (4) - 1|`` (fraction, default numerics) over
    the velocities of ``cmap`` up to where ``scheme`` converges (:func:`converged_range`)."""
    c = case(case_number)
    top = converged_range(cmap).set_index(["case", "scheme"]).loc[(c.number, scheme)]
    v = np.sort(cmap.loc[cmap["case"] == c.number, "striking_velocity_m_s"].unique())
    v = v[v <= top["converged_to_m_s"]]
    loss = sweep(c, v, scheme=scheme)["mass_loss"].to_numpy()
    return float(np.max(np.abs(loss / mass_loss_exact(v, c.projectile, c.target) - 1)))


def glue_headline(cmap: pd.DataFrame | None = None, runs: bool = True):
    """Glue (:func:`glue`) the headline quantities in display units
    (:data:`UNITS`): the fastest shots, the yield strengths, the default node count; with ``runs``
    the abrasion effects; with ``cmap`` (:func:`analysis.studies.artefact.convergence_map`) each
    scheme's mass loss against the exact law and where it stops converging within the map (no key
    if it does not). A NaN (a run that is not valid) is not glued."""
    values = {"h_nodes_default": Numerics().nodes}
    ranges = None if cmap is None else converged_range(cmap).set_index(["case", "scheme"])
    for n in (3, 5):
        values[f"h_v_fastest_{n}"] = fastest_shot(n)
        values[f"h_yield_{n}"] = case(n).projectile.yield_strength / 1e6
        for s in SCHEMES:
            if runs:
                values[f"h_effect_{s}_{n}"] = 100 * effect_at(n, s)
            if ranges is not None:
                if not np.isnan(ranges.loc[(n, s), "first_failure_m_s"]):
                    values[f"h_converged_to_{s}_{n}"] = ranges.loc[(n, s), "converged_to_m_s"]
                    values[f"h_first_failure_{s}_{n}"] = ranges.loc[(n, s), "first_failure_m_s"]
                values[f"h_exact_gap_{s}_{n}"] = 100 * exact_gap(n, s, cmap)
    for key, value in values.items():
        if not (isinstance(value, float) and np.isnan(value)):
            glue(key, value)
