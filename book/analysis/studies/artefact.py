"""Is the paper's small abrasion effect an artefact of its node scheme?

Four studies on each case's fastest shot (:func:`analysis.headline.fastest_shot`; the paper's
forcing, mu = 0):

* :func:`variant_runs`: the same shot under each scheme, tip rule and local wear law that
  :func:`replicate.simulate` offers (:func:`variants`), at three node counts: depth, mass loss,
  tip recession, validity, the nose factor its own scheme sees, and the final nose.
* :func:`rounded_tip_runs`: continuity in the initial data: both schemes started from noses whose
  tip is rounded with radius 0.1-2 mm (:class:`replicate.Projectile` ``tip_radius``), at three
  node counts.
* :func:`convergence_map`: for which striking velocities each scheme converges (every level
  valid, no erratic sequence, the default numerics within :data:`TOLERANCE` of the reference),
  refining the nodes and the time step with :mod:`replicate.convergence`.
* :func:`verdict`: the sentence that the tables support about "within a few percent".

Tip rules and wear laws are ``replicate.procedure.TIP_RULES`` and ``replicate.procedure.LAWS``.
The abrasion effect is :func:`analysis.headline.abrasion_effect` (positive: shallower).

Everything is SI: m, m/s; mass loss, abrasion effect and errors are fractions.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
from analysis.admissibility import mean_nose_factor, scheme_nose_factor
from analysis.headline import abrasion_effect, fastest_shot

from replicate import procedure
from replicate.cases import case
from replicate.closed_form import rigid_depth
from replicate.convergence import converged, extrapolate, refined_numerics
from replicate.laws import mass_loss_exact
from replicate.procedure import Numerics, simulate, sweep

#: Node counts of the refinement studies (the default, 128, second).
NODES = (64, 128, 256)
#: Node counts of :func:`variant_runs`: one more level, so that the reference is extrapolated
#: from 128, 256 and 512.
VARIANT_NODES = (64, 128, 256, 512)
#: Tip radii of the rounded-tip study, in m.
TIP_RADII = (0.0, 1e-4, 5e-4, 1e-3, 2e-3)
#: Largest relative change between the two finest levels for a velocity to count as converged
#: in :func:`convergence_map` (:func:`replicate.convergence.converged`); a chosen criterion.
TOLERANCE = 0.01
#: A sequence whose values change by less than this (relative) from level to level has
#: converged even if its tiny changes have no trend (extrapolate calls it "erratic"); a chosen
#: noise floor, well below :data:`TOLERANCE`.
NOISE = 1e-4
#: The paper's "within a few percent" (a chosen reading): an abrasion effect on depth of the order
#: of 5 %, read as at most 10 % of the rigid depth, a cut well inside the gap between the two
#: schemes' effects at the fastest test shots, so that the verdict does not hinge on where a reader
#: puts "a few". The landing page's verdict (:mod:`analysis.summary`) uses the same value.
FEW_PERCENT = 0.10


def variants() -> pd.DataFrame:
    """The variants to compare: the Godunov scheme under each wear law, the paper's scheme (its
    printed junction) under each tip rule (Eq. (7)'s law). Columns ``variant`` (a label),
    ``scheme``, ``tip`` (the paper scheme's tip rule; "" for the Godunov scheme), ``law``."""
    rows = [{"scheme": "godunov", "tip": "", "law": law} for law in procedure.LAWS]
    rows += [{"scheme": "paper", "tip": rule, "law": "paper"} for rule in procedure.TIP_RULES]
    for row in rows:
        law = "Eq. (7)" if row["law"] == "paper" else f"{row['law']} law"
        row["variant"] = (
            f"default, {law}" if row["scheme"] == "godunov" else f"paper, {row['tip']} tip"
        )
    return pd.DataFrame(rows, columns=["variant", "scheme", "tip", "law"])


def _row(res, rigid: float) -> dict:
    exact = float(
        mass_loss_exact(
            res.velocity,
            res.inputs["projectile"],
            res.inputs["target"],
            p=res.inputs["p"],
            q=res.inputs["q"],
        )
    )
    return {
        "depth_m": res.depth,
        "tip_depth_m": res.tip_depth,
        "rigid_depth_m": rigid,
        "abrasion_effect": float(abrasion_effect(res.depth, rigid)),
        "mass_loss": res.mass_loss,
        "mass_loss_exact": exact,
        "tip_recession_m": res.tip_recession,
        "nose_factor": scheme_nose_factor(res),
        # the printed junction's static load moves with r_J (not recorded): no mean N
        "mean_nose_factor": np.nan
        if res.abrasion and res.inputs.get("junction") == "printed"
        else mean_nose_factor(res),
        "valid": res.valid,
        "reason": res.reason,
    }


def variant_runs(case_numbers=(3, 5), nodes=VARIANT_NODES) -> dict[str, pd.DataFrame]:
    """Every variant (:func:`variants`) on each case's test shot (:data:`SHOTS`) at each node count.

    Returns
    -------
    dict of pandas.DataFrame
        ``"runs"``: one row per case, variant and node count with ``case``, ``variant``,
        ``scheme``, ``tip``, ``law``, ``nodes``, ``striking_velocity_m_s``, ``depth_m``,
        ``tip_depth_m``, ``rigid_depth_m`` (exact, :func:`replicate.rigid_depth`),
        ``abrasion_effect`` (:func:`analysis.headline.abrasion_effect`), ``mass_loss``, ``mass_loss_exact``
        (Eq. (4)), ``tip_recession_m``, ``nose_factor`` (the scheme's own N of the final nose,
        :func:`analysis.admissibility.scheme_nose_factor`), ``mean_nose_factor`` (depth-weighted
        mean N over the run, :func:`analysis.admissibility.mean_nose_factor`), ``valid``,
        ``reason``.
        ``"noses"``: the final contours, one row per point: ``case``, ``variant``, ``nodes``,
        ``r_m``, ``h_m``.
    """
    rows, noses = [], []
    for n in case_numbers:
        c = case(n)
        v = fastest_shot(n)
        rigid = float(rigid_depth(c.projectile, c.forcing, v))
        for var in variants().itertuples(index=False):
            for count in nodes:
                res = simulate(
                    c.projectile,
                    c.target,
                    v,
                    forcing=c.forcing,
                    scheme=var.scheme,
                    numerics=Numerics(nodes=count),
                    law=var.law,
                    **({"tip": var.tip} if var.scheme == "paper" else {}),
                )
                key = {"case": n, "variant": var.variant, "nodes": count}
                rows.append(
                    {
                        **key,
                        "scheme": var.scheme,
                        "tip": var.tip,
                        "law": var.law,
                        "striking_velocity_m_s": v,
                        **_row(res, rigid),
                    }
                )
                noses.append(pd.DataFrame({**key, "r_m": res.nose.r, "h_m": res.nose.h}))
    return {"runs": pd.DataFrame(rows), "noses": pd.concat(noses, ignore_index=True)}


def sequence_converges(values) -> bool:
    """True if a refinement sequence (coarsest first) converges: it is not erratic
    (:func:`replicate.convergence.extrapolate`), or all its level-to-level changes are below
    :data:`NOISE` (relative)."""
    values = np.asarray(values, dtype=float)
    if extrapolate(values).status != "erratic":
        return True
    return bool(np.all(np.abs(np.diff(values) / values[1:]) <= NOISE))


def refinement_status(values, valid) -> str:
    """ "invalid" if a level is not valid, else "converged" if :func:`sequence_converges`, else
    "erratic"."""
    if not np.all(valid):
        return "invalid"
    return "converged" if sequence_converges(values) else "erratic"


def settled(values, status: str) -> bool:
    """True if a sequence (coarsest first) counts as converged for the verdict: its status
    (:func:`refinement_status`) is "converged", or it is "erratic" but its last change is within
    :data:`TOLERANCE` (relative)."""
    if status == "converged":
        return True
    values = np.asarray(values, dtype=float)
    return bool(status == "erratic" and abs(values[-1] / values[-2] - 1.0) <= TOLERANCE)


def summarize_refinement(runs: pd.DataFrame, keys) -> pd.DataFrame:
    """One row per group of ``keys``: the values at 128 nodes, the refined reference and the status.

    Columns: ``keys``, then ``depth_m``, ``tip_depth_m``, ``abrasion_effect``, ``mass_loss``,
    ``tip_recession_m``, ``nose_factor``, ``mean_nose_factor``, ``valid``, ``rigid_depth_m`` (at
    the default 128 nodes); ``depth_status`` and ``mass_loss_status`` (:func:`refinement_status`
    over the node counts); ``depth_reference_m`` (the depth extrapolated over the node counts,
    :func:`replicate.convergence.extrapolate`, NaN if a run is invalid), ``effect_reference``
    (:func:`analysis.headline.abrasion_effect` of it), ``depth_error`` (|depth(128) / reference - 1|),
    ``last_change`` (|depth(finest) / depth(next coarser) - 1|) and ``converged`` (both
    sequences :func:`settled`).
    """
    out = []
    for key, g in runs.sort_values("nodes", kind="stable").groupby(list(keys), sort=False):
        base = g[g["nodes"] == Numerics().nodes].iloc[0]
        depth = refinement_status(g["depth_m"], g["valid"])
        loss = refinement_status(g["mass_loss"], g["valid"])
        values = g["depth_m"].to_numpy()
        reference = extrapolate(values).value if depth != "invalid" else np.nan
        columns = (
            "depth_m",
            "tip_depth_m",
            "abrasion_effect",
            "mass_loss",
            "tip_recession_m",
            "nose_factor",
            "mean_nose_factor",
            "valid",
            "rigid_depth_m",
        )
        out.append(
            {
                **dict(zip(keys, key if isinstance(key, tuple) else (key,))),
                **{c: base[c] for c in columns},
                "depth_status": depth,
                "mass_loss_status": loss,
                "depth_reference_m": reference,
                "effect_reference": float(abrasion_effect(reference, base["rigid_depth_m"])),
                "depth_error": abs(base["depth_m"] / reference - 1.0),
                "last_change": abs(values[-1] / values[-2] - 1.0),
                "converged": settled(values, depth) and settled(g["mass_loss"], loss),
            }
        )
    return pd.DataFrame(out)


def rounded_tip_runs(case_numbers=(3, 5), radii=TIP_RADII, nodes=NODES) -> pd.DataFrame:
    """Both schemes (today's tip rule, Eq. (7)) from noses rounded with each tip radius.

    One row per case, scheme, tip radius and node count: ``case``, ``scheme``, ``tip_radius_m``,
    ``nodes``, ``striking_velocity_m_s`` and the columns of :func:`variant_runs` (the rigid
    depth is that of the rounded projectile, whose nose factor is larger).
    """
    rows = []
    for n in case_numbers:
        c = case(n)
        v = fastest_shot(n)
        for b in radii:
            p = replace(c.projectile, tip_radius=b)
            rigid = float(rigid_depth(p, c.forcing, v))
            for scheme in procedure.SCHEMES:
                for count in nodes:
                    res = simulate(
                        p,
                        c.target,
                        v,
                        forcing=c.forcing,
                        scheme=scheme,
                        numerics=Numerics(nodes=count),
                    )
                    rows.append(
                        {
                            "case": n,
                            "scheme": scheme,
                            "tip_radius_m": b,
                            "nodes": count,
                            "striking_velocity_m_s": v,
                            **_row(res, rigid),
                        }
                    )
    return pd.DataFrame(rows)


def rounded_tip_noses(
    case_number: int = 3, radii=(0.0, 5e-4, 2e-3), nodes: int = 128
) -> pd.DataFrame:
    """Final noses of both schemes (today's tip rule, Eq. (7)) started from rounded tips.

    One row per contour point: ``case``, ``scheme``, ``tip_radius_m``, ``valid``, ``r_m``,
    ``h_m`` (``h`` from the tip of the rounded nose), for case ``case_number``'s test shot.
    """
    c = case(case_number)
    v = fastest_shot(case_number)
    frames = []
    for b in radii:
        p = replace(c.projectile, tip_radius=b)
        for scheme in procedure.SCHEMES:
            res = simulate(
                p, c.target, v, forcing=c.forcing, scheme=scheme, numerics=Numerics(nodes=nodes)
            )
            frames.append(
                pd.DataFrame(
                    {
                        "case": case_number,
                        "scheme": scheme,
                        "tip_radius_m": b,
                        "valid": res.valid,
                        "r_m": res.nose.r,
                        "h_m": res.nose.h,
                    }
                )
            )
    return pd.concat(frames, ignore_index=True)


def convergence_map(case_numbers=(3, 5), velocities_m_s=None, levels: int = 3) -> pd.DataFrame:
    """For each scheme, case and striking velocity: does the default-numerics result converge?

    The nodes and (separately) the time step are refined by 2 per level from the defaults
    (:func:`replicate.convergence.refined_numerics`, ``levels`` levels each). A velocity counts
    as converged by the book's rule, :func:`replicate.convergence.converged`: every run of both
    refinements is valid, up to the finest level, and the last two levels of the depth and of
    the mass loss agree within :data:`TOLERANCE`. The error of the defaults is their distance
    from the references (:func:`replicate.convergence.extrapolate`). Default velocities:
    200-1000 m/s by 200 m/s, then by 50 m/s to 1500 m/s, where the paper scheme's breakdown
    begins.

    Returns
    -------
    pandas.DataFrame
        ``case``, ``scheme``, ``striking_velocity_m_s``, ``all_valid``, ``depth_error`` and
        ``mass_loss_error`` (largest relative error of the defaults over both parameters; NaN
        where a sequence is erratic or invalid), ``mass_loss_exact_error`` (finest level against
        Eq. (4), relative, signed; the two refinements' largest magnitude), ``converged``.
    """
    if velocities_m_s is None:
        velocities_m_s = np.r_[np.arange(200.0, 1000.0, 200.0), np.arange(1000.0, 1501.0, 50.0)]
    v = np.asarray(velocities_m_s, dtype=float)
    rows = []
    for n in case_numbers:
        c = case(n)
        exact = mass_loss_exact(v, c.projectile, c.target)
        for scheme in procedure.SCHEMES:

            def run(parameter, level, scheme=scheme, c=c):
                numerics, options = refined_numerics(parameter, level, scheme=scheme)
                return sweep(
                    c.projectile,
                    c.target,
                    v,
                    forcing=c.forcing,
                    scheme=scheme,
                    numerics=numerics,
                    **options,
                )

            base = run("nodes", 0)  # level 0 of both
            runs = {
                parameter: [base] + [run(parameter, level) for level in range(1, levels)]
                for parameter in ("nodes", "dt")
            }
            for i, vs in enumerate(v):
                valid = all(bool(r["valid"].iloc[i]) for seq in runs.values() for r in seq)
                errors = {"depth_m": [], "mass_loss": []}
                ok = valid
                for seq in runs.values():
                    flags = [bool(r["valid"].iloc[i]) for r in seq]
                    for quantity, found in errors.items():
                        values = [float(r[quantity].iloc[i]) for r in seq]
                        ok = ok and converged(values, flags, TOLERANCE)
                        found.append(abs(values[0] / extrapolate(values).value - 1.0))
                finest = [
                    float(seq[-1]["mass_loss"].iloc[i]) / exact[i] - 1.0 for seq in runs.values()
                ]
                depth_err, loss_err = max(errors["depth_m"]), max(errors["mass_loss"])
                rows.append(
                    {
                        "case": n,
                        "scheme": scheme,
                        "striking_velocity_m_s": float(vs),
                        "all_valid": valid,
                        "depth_error": depth_err if ok else np.nan,
                        "mass_loss_error": loss_err if ok else np.nan,
                        "mass_loss_exact_error": max(finest, key=abs),
                        "converged": ok,
                    }
                )
    return pd.DataFrame(rows)


def verdict(summary: pd.DataFrame) -> str:
    """The sentence the variant table supports about the paper's "within a few percent".

    ``summary`` is :func:`summarize_refinement` of :func:`variant_runs` by case and variant.
    "A few percent" is read as an abrasion effect (of the refined depth,
    ``effect_reference``) of at most :data:`FEW_PERCENT` in magnitude; only converged variants
    count.
    """
    ok = summary[summary["converged"]]
    small = ok[ok["effect_reference"].abs() <= FEW_PERCENT]
    lines = []
    for n, g in ok.groupby("case", sort=True):
        parts = ", ".join(f"{r.variant} {100 * r.effect_reference:+.1f} %" for r in g.itertuples())
        lines.append(f"case {n}: {parts}")
    not_ok = summary[~summary["converged"]]
    head = (
        f"Converged variants whose depth stays within {100 * FEW_PERCENT:.0f} % of the rigid "
        f"depth: {len(small)} of {len(ok)}"
    )
    if len(small):
        head += " (" + "; ".join(f"case {r.case}, {r.variant}" for r in small.itertuples()) + ")"
    head += ". Converged abrasion effects (refined): " + "; ".join(lines) + "."
    if len(not_ok):
        head += (
            " Not converged under refinement (not counted): "
            + "; ".join(
                f"case {r.case}, {r.variant} ({r.depth_status})" for r in not_ok.itertuples()
            )
            + "."
        )
    return head
