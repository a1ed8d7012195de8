"""Is the paper's small abrasion effect an artefact of its node scheme?

Studies on each case's fastest shot (:func:`analysis.headline.fastest_shot`; the paper's forcing,
mu = 0): the variants of scheme, tip rule and wear law, noses with a rounded tip (continuity in
the initial data), the convergence map over striking velocities and the verdict on "within a few
percent". Everything is SI: m, m/s; mass loss, abrasion effect (positive: shallower) and errors
are fractions.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
from analysis.admissibility import mean_nose_factor, scheme_nose_factor
from analysis.headline import abrasion_effect, fastest_shot

from replicate.cases import case
from replicate.closed_form import rigid_depth
from replicate.convergence import converged, extrapolate, refined_numerics
from replicate.laws import mass_loss_exact
from replicate.procedure import LAWS, SCHEMES, TIP_RULES, Numerics, simulate, sweep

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
#: The columns of a run that :func:`summarize_refinement` gives at the default node count.
_AT_DEFAULT = ("depth_m", "tip_depth_m", "abrasion_effect", "mass_loss", "tip_recession_m",
               "nose_factor", "mean_nose_factor", "valid", "rigid_depth_m")  # fmt: skip


def variants() -> pd.DataFrame:
    """The Godunov scheme under each wear law, the paper's scheme (its printed junction) under
    each tip rule (Eq. (7)'s law): ``variant`` (a label), ``scheme``, ``tip`` ("" for Godunov),
    ``law``."""
    rows = [(f"default, {'Eq. (7)' if law == 'paper' else law + ' law'}", "godunov", "", law)
            for law in LAWS]  # fmt: skip
    rows += [(f"paper, {rule} tip", "paper", rule, "paper") for rule in TIP_RULES]
    return pd.DataFrame(rows, columns=["variant", "scheme", "tip", "law"])


def _runs(case_numbers, settings, nodes) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Each case's fastest shot under each of ``settings`` (``(keys, info, tip_radius_m, scheme,
    options of simulate)``) at each node count: the runs and the final noses (``r_m``, ``h_m``).
    The rigid depth is the exact one of the projectile as started (:func:`replicate.rigid_depth`);
    the printed junction's mean N is NaN (:func:`analysis.admissibility.mean_nose_factor`)."""
    rows, noses = [], []
    for n in case_numbers:
        c, v = case(n), fastest_shot(n)
        for keys, info, radius, scheme, options in settings:
            cr = replace(c, projectile=replace(c.projectile, tip_radius=radius))
            rigid = float(rigid_depth(cr.projectile, c.forcing, v))
            exact = float(mass_loss_exact(v, cr.projectile, c.target))
            for count in nodes:
                res = simulate(cr, v, scheme=scheme, numerics=Numerics(nodes=count), **options)
                key = {"case": n, **keys, "nodes": count}
                row = key | info | {"striking_velocity_m_s": v, "depth_m": res.depth}
                row |= {"tip_depth_m": res.tip_depth, "rigid_depth_m": rigid}
                row |= {"abrasion_effect": float(abrasion_effect(res.depth, rigid))}
                row |= {"mass_loss": res.mass_loss, "mass_loss_exact": exact}
                row |= {"tip_recession_m": res.tip_recession}
                row |= {"nose_factor": scheme_nose_factor(res)}
                row |= {"mean_nose_factor": mean_nose_factor(res), "valid": res.valid}
                rows.append(row | {"reason": res.reason})
                nose = {"valid": res.valid, "r_m": res.nose.r, "h_m": res.nose.h}
                noses.append(pd.DataFrame(key | nose))
    return pd.DataFrame(rows), pd.concat(noses, ignore_index=True)


def variant_runs(case_numbers=(3, 5), nodes=VARIANT_NODES) -> dict[str, pd.DataFrame]:
    """Every variant (:func:`variants`) on each case's fastest shot at each node count.

    ``"runs"``: one row per case, variant and node count, with the variant's ``scheme``, ``tip``
    and ``law``, the results (depths in m, ``mass_loss_exact`` of Eq. (4), the final nose's
    ``nose_factor`` as its scheme sees it, :func:`analysis.admissibility.scheme_nose_factor`, and
    the run's depth-weighted ``mean_nose_factor``), ``valid`` and ``reason``. ``"noses"``: the
    final contours, ``case``, ``variant``, ``nodes``, ``r_m``, ``h_m``.
    """
    settings = [
        ({"variant": var.variant}, {"scheme": var.scheme, "tip": var.tip, "law": var.law}, 0.0,
         var.scheme, {"law": var.law} | ({"tip": var.tip} if var.tip else {}))
        for var in variants().itertuples(index=False)
    ]  # fmt: skip
    runs, noses = _runs(case_numbers, settings, nodes)
    return {"runs": runs, "noses": noses.drop(columns="valid")}


def _rounded(case_numbers, radii, nodes):
    """:func:`_runs` of both schemes (today's tip rule, Eq. (7)) from noses rounded by each radius."""
    settings = [({"scheme": s, "tip_radius_m": b}, {}, b, s, {}) for b in radii for s in SCHEMES]
    return _runs(case_numbers, settings, nodes)


def rounded_tip_runs(case_numbers=(3, 5), radii=TIP_RADII, nodes=NODES) -> pd.DataFrame:
    """One row per case, scheme, tip radius and node count, columns as :func:`variant_runs`' (the
    rigid depth is that of the rounded projectile, whose nose factor is larger)."""
    return _rounded(case_numbers, radii, nodes)[0]


def rounded_tip_noses(case_number=3, radii=(0.0, 5e-4, 2e-3), nodes=128) -> pd.DataFrame:
    """Final noses of :func:`rounded_tip_runs`' runs of case ``case_number`` at ``nodes``:
    ``case``, ``scheme``, ``tip_radius_m``, ``valid``, ``r_m``, ``h_m`` (from the rounded tip)."""
    return _rounded((case_number,), radii, (nodes,))[1].drop(columns="nodes")


def refinement_status(values, valid) -> str:
    """ "invalid" if a level is not valid, else "converged" if the sequence (coarsest first) is
    not erratic (:func:`replicate.convergence.extrapolate`) or all its level-to-level changes
    are below :data:`NOISE` (relative), else "erratic"."""
    if not np.all(valid):
        return "invalid"
    values = np.asarray(values, dtype=float)
    tiny = np.all(np.abs(np.diff(values) / values[1:]) <= NOISE)
    return "converged" if extrapolate(values).status != "erratic" or tiny else "erratic"


def settled(values, status: str) -> bool:
    """True if a sequence counts as converged for the verdict: its :func:`refinement_status` is
    "converged", or "erratic" with its last change within :data:`TOLERANCE` (relative)."""
    v = np.asarray(values, dtype=float)
    last = abs(v[-1] / v[-2] - 1.0)
    return status == "converged" or bool(status == "erratic" and last <= TOLERANCE)


def summarize_refinement(runs: pd.DataFrame, keys) -> pd.DataFrame:
    """One row per group of ``keys``: the values at 128 nodes, the refined reference and the status.

    Columns: ``keys``, the runs' columns :data:`_AT_DEFAULT` at 128 nodes; ``depth_status`` and
    ``mass_loss_status`` (:func:`refinement_status`); ``depth_reference_m`` (the depth
    extrapolated over the node counts, NaN if a run is invalid) and its ``effect_reference``;
    ``depth_error`` (|depth(128) / reference - 1|), ``last_change`` (|depth(finest) /
    depth(next coarser) - 1|) and ``converged`` (both sequences :func:`settled`).
    """
    out = []
    for key, g in runs.sort_values("nodes", kind="stable").groupby(list(keys), sort=False):
        base = g[g["nodes"] == Numerics().nodes].iloc[0]
        depth, loss = (refinement_status(g[q], g["valid"]) for q in ("depth_m", "mass_loss"))
        values = g["depth_m"].to_numpy()
        reference = extrapolate(values).value if depth != "invalid" else np.nan
        row = dict(zip(keys, key)) | {c: base[c] for c in _AT_DEFAULT}
        row |= {"depth_status": depth, "mass_loss_status": loss, "depth_reference_m": reference}
        row |= {"effect_reference": float(abrasion_effect(reference, base["rigid_depth_m"]))}
        row |= {"depth_error": abs(base["depth_m"] / reference - 1.0)}
        row |= {"last_change": abs(values[-1] / values[-2] - 1.0)}
        out.append(row | {"converged": settled(values, depth) and settled(g["mass_loss"], loss)})
    return pd.DataFrame(out)


def convergence_map(case_numbers=(3, 5), velocities_m_s=None, levels: int = 3) -> pd.DataFrame:
    """For each scheme, case and striking velocity: does the default-numerics result converge?

    The nodes and (separately) the time step are refined by 2 per level from the defaults
    (:func:`replicate.convergence.refined_numerics`, ``levels`` levels each). A velocity
    converges if every run of both refinements is valid and the last two levels of the depth
    and of the mass loss agree within :data:`TOLERANCE`
    (:func:`replicate.convergence.converged`). Default velocities: 200-1000 m/s by 200 m/s, then
    by 50 m/s to 1500 m/s, where the paper scheme's breakdown begins.

    Columns: ``case``, ``scheme``, ``striking_velocity_m_s``, ``all_valid``, ``depth_error`` and
    ``mass_loss_error`` (largest relative error of the defaults against the extrapolated
    references over both parameters; NaN unless converged), ``mass_loss_exact_error`` (finest
    level against Eq. (4), relative, signed; the two refinements' largest magnitude),
    ``converged``.
    """
    if velocities_m_s is None:
        velocities_m_s = np.r_[np.arange(200.0, 1000.0, 200.0), np.arange(1000.0, 1501.0, 50.0)]
    v = np.asarray(velocities_m_s, dtype=float)
    rows = []
    for n in case_numbers:
        c = case(n)
        exact = mass_loss_exact(v, c.projectile, c.target)
        for scheme in SCHEMES:

            def run(parameter, level, scheme=scheme, c=c):
                numerics, options = refined_numerics(parameter, level, scheme=scheme)
                return sweep(c, v, scheme=scheme, numerics=numerics, **options)

            base = run("nodes", 0)  # level 0 of both
            runs = [[base] + [run(p, level) for level in range(1, levels)] for p in ("nodes", "dt")]
            for i, vs in enumerate(v):
                flags = [[bool(r["valid"].iloc[i]) for r in seq] for seq in runs]
                valid = ok = all(map(all, flags))
                errors = {"depth_m": [], "mass_loss": []}
                for seq, flag in zip(runs, flags):
                    for quantity, found in errors.items():
                        values = [float(r[quantity].iloc[i]) for r in seq]
                        ok = ok and converged(values, flag, TOLERANCE)
                        found.append(abs(values[0] / extrapolate(values).value - 1.0))
                finest = [float(seq[-1]["mass_loss"].iloc[i]) / exact[i] - 1.0 for seq in runs]
                row = {"case": n, "scheme": scheme, "striking_velocity_m_s": float(vs)}
                row |= {"all_valid": valid, "depth_error": max(errors["depth_m"]) if ok else np.nan}
                row |= {"mass_loss_error": max(errors["mass_loss"]) if ok else np.nan}
                rows.append(row | {"mass_loss_exact_error": max(finest, key=abs), "converged": ok})
    return pd.DataFrame(rows)


def verdict(summary: pd.DataFrame) -> str:
    """The sentence the variant table supports about the paper's "within a few percent".

    ``summary`` is :func:`summarize_refinement` of :func:`variant_runs` by case and variant.
    "A few percent": an abrasion effect of the refined depth (``effect_reference``) of at most
    :data:`FEW_PERCENT` in magnitude; only converged variants count.
    """
    ok, not_ok = summary[summary["converged"]], summary[~summary["converged"]]
    small = ok[ok["effect_reference"].abs() <= FEW_PERCENT]
    lines = []
    for n, g in ok.groupby("case", sort=True):
        parts = ", ".join(f"{r.variant} {100 * r.effect_reference:+.1f} %" for r in g.itertuples())
        lines.append(f"case {n}: {parts}")
    head = f"Converged variants whose depth stays within {100 * FEW_PERCENT:.0f} % of the rigid "
    head += f"depth: {len(small)} of {len(ok)}"
    if len(small):
        head += " (" + "; ".join(f"case {r.case}, {r.variant}" for r in small.itertuples()) + ")"
    head += ". Converged abrasion effects (refined): " + "; ".join(lines) + "."
    if len(not_ok):
        parts = (f"case {r.case}, {r.variant} ({r.depth_status})" for r in not_ok.itertuples())
        head += " Not converged under refinement (not counted): " + "; ".join(parts) + "."
    return head
